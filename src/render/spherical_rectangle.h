// Uniform solid-angle sampling of a rectangle seen from a point (Urena, Fajardo, King, "An Area-Preserving
// Parametrization for Spherical Rectangles", EGSR 2013): one set-up for the whole quad light, where
// sampling its two triangles by solid angle needs two set-ups and a choice between them whose
// probability (by area) is not proportional to what each triangle subtends, a source of noise.
#pragma once

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>

namespace gt::render {

// Below this solid angle the construction loses float precision (a far or tiny light): sample by area.
inline constexpr float kMinSphericalRectangle = 3.0e-4f;
// A point outside the rectangle's footprint closer to its plane than this fraction of its distance to the nearest
// corner is also sampled by area: the construction's x step is ill-conditioned there, and the inverse map (the
// MIS weight's pdf) recovers u only to 0.015 at 1.1% and 0.002 at 3%.
inline constexpr float kEdgeOnSphericalRectangle = 0.03f;

struct SphericalRectangle {
  Imath::V3f o, x, y, z;  // the point, and the local frame: x, y along the edges, z toward the point's side
  float x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0;  // the rectangle in that frame (z0 < 0)
  float b0 = 0, b1 = 0;   // the z components of the normals of the edge planes y = y0 and y = y1
  float q = 0;            // 1 - b0^2
  float cos_k = 1, sin_k = 0;  // k = 2 pi - (the angles at the corners x0): the sub-rectangle at u.x = 0
  float solid_angle = 0;
  float dist[4] = {0, 0, 0, 0};  // the point's distances to corner, corner + ex, corner + ex + ey, corner + ey
  bool usable = false;  // solid angle >= kMinSphericalRectangle, the point not in the plane and not edge-on
};

// The rectangle corner + [0, 1] ex + [0, 1] ey (ex perpendicular to ey) seen from p.
SphericalRectangle spherical_rectangle(const Imath::V3f& p, const Imath::V3f& corner, const Imath::V3f& ex,
                                       const Imath::V3f& ey);

// The point of the rectangle seen along a direction uniformly distributed over its solid angle, u in
// [0, 1)^2. Requires r.usable. u = (0, 0), (1, 0), (0, 1), (1, 1) map to corner, corner + ex, corner + ey,
// corner + ex + ey.
Imath::V3f sample_spherical_rectangle(const SphericalRectangle& r, const Imath::V2f& u);

// The u with sample_spherical_rectangle(r, u) = q, for q on the rectangle (the map's inverse; clamped to
// [0, 1]^2). Requires r.usable.
Imath::V2f invert_spherical_rectangle(const SphericalRectangle& r, const Imath::V3f& q);

// The bilinear density on [0, 1]^2 with corner values w = {w(0, 0), w(1, 0), w(0, 1), w(1, 1)}, all > 0,
// and its inversion-method sample: y from its marginal, then x given y (pbrt-v4's SampleBilinear and
// BilinearPDF, Hart et al. 2020). Monotone in each coordinate, so stratified u stay stratified.
inline float sample_linear(float u, float a, float b) {  // x in [0, 1) with density proportional to (1 - x) a + x b
  if (u == 0.0f && a == 0.0f) return 0.0f;
  const float x = u * (a + b) / (a + std::sqrt(a * a + u * (b * b - a * a)));
  return std::min(x, 0.99999994f);
}
inline Imath::V2f sample_bilinear(const Imath::V2f& u, const float w[4]) {
  const float y = sample_linear(u.y, w[0] + w[1], w[2] + w[3]);
  const float x = sample_linear(u.x, w[0] + (w[2] - w[0]) * y, w[1] + (w[3] - w[1]) * y);
  return {x, y};
}
inline float bilinear_pdf(const Imath::V2f& p, const float w[4]) {
  const float sum = w[0] + w[1] + w[2] + w[3];
  if (!(sum > 0.0f)) return 1.0f;
  return 4.0f *
         ((1 - p.x) * (1 - p.y) * w[0] + p.x * (1 - p.y) * w[1] + (1 - p.x) * p.y * w[2] + p.x * p.y * w[3]) / sum;
}

}  // namespace gt::render
