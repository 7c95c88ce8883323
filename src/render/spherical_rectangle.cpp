// Spherical rectangle sampling (Urena et al. 2013, algorithm 1; the clamps of their reference code keep
// float round-off from leaving the rectangle).
#include "render/spherical_rectangle.h"

#include "common/math.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

SphericalRectangle spherical_rectangle(const Imath::V3f& p, const Imath::V3f& corner, const Imath::V3f& ex,
                                       const Imath::V3f& ey) {
  SphericalRectangle r;
  const float exl = ex.length(), eyl = ey.length();
  if (!(exl > 0) || !(eyl > 0)) return r;
  r.o = p;
  r.x = ex / exl;
  r.y = ey / eyl;
  r.z = r.x.cross(r.y);
  const Imath::V3f d = corner - p;
  r.z0 = d.dot(r.z);
  if (r.z0 > 0) {  // flip so the point lies on the +z side
    r.z = -r.z;
    r.z0 = -r.z0;
  }
  if (!(r.z0 < 0)) return r;  // the point is in the rectangle's plane
  r.x0 = d.dot(r.x);
  r.y0 = d.dot(r.y);
  r.x1 = r.x0 + exl;
  r.y1 = r.y0 + eyl;
  // The four edge planes' normals through the point have two non-zero components each, so each corner angle
  // g comes in closed form: cos g from the corner's x and y, sin g = |z0| times the corner's distance, both
  // over the same positive factor. The solid angle is the sum of the four less 2 pi: the argument of the
  // product of the four (cos g, sin g) as complex numbers, one atan2. That has no cross product, normalisation
  // or acos (whose round-off near 0 and pi gave 22% error at 1 mm from the light's plane) and no cancellation
  // of 2 pi against the sum (2e-3 error at 30x the light's size): float error below 3e-4 everywhere usable.
  const float az = std::abs(r.z0), z2 = r.z0 * r.z0;
  const float d00 = std::sqrt(r.x0 * r.x0 + r.y0 * r.y0 + z2), d10 = std::sqrt(r.x1 * r.x1 + r.y0 * r.y0 + z2);
  const float d11 = std::sqrt(r.x1 * r.x1 + r.y1 * r.y1 + z2), d01 = std::sqrt(r.x0 * r.x0 + r.y1 * r.y1 + z2);
  const float c0 = r.x1 * r.y0, s0 = az * d10;   // the corner (x1, y0)
  const float c1 = -r.x1 * r.y1, s1 = az * d11;  // (x1, y1)
  const float c2 = r.x0 * r.y1, s2 = az * d01;   // (x0, y1)
  const float c3 = -r.x0 * r.y0, s3 = az * d00;  // (x0, y0)
  const float ar = c0 * c1 - s0 * s1, ai = c0 * s1 + c1 * s0;  // g0 + g1
  const float br = c2 * c3 - s2 * s3, bi = c2 * s3 + c3 * s2;  // g2 + g3
  // g0 + g1 + g2 + g3 = 2 pi + S with S in (0, 2 pi): the argument, taken in [0, 2 pi).
  const float sa = std::atan2(ar * bi + ai * br, ar * br - ai * bi);
  r.solid_angle = sa < 0.0f ? sa + 2 * kPiF : sa;
  const float bl = std::sqrt(br * br + bi * bi);  // k = 2 pi - (g2 + g3)
  r.cos_k = br / bl;
  r.sin_k = -bi / bl;
  const float ly0 = r.y0 * r.y0 + z2;
  r.b0 = -r.y0 / std::sqrt(ly0);
  r.b1 = r.y1 / std::sqrt(r.y1 * r.y1 + z2);
  r.q = z2 / ly0;
  // Seen nearly edge-on from outside its footprint, the parametrisation's x step loses float precision (chi-square
  // 200+ at 0.3% of the distance from the plane): there the light is sampled by area, which is exact and, at a
  // cosine near 0 on the light, as quiet.
  const bool outside = r.x0 > 0.0f || r.x1 < 0.0f || r.y0 > 0.0f || r.y1 < 0.0f;
  const bool edge_on = outside && az < kEdgeOnSphericalRectangle * std::min(std::min(d00, d01), std::min(d10, d11));
  r.usable = r.solid_angle >= kMinSphericalRectangle && std::isfinite(r.solid_angle) && bl > 0.0f && !edge_on;
  return r;
}

Imath::V3f sample_spherical_rectangle(const SphericalRectangle& r, const Imath::V2f& u) {
  // 1. A sub-rectangle of solid angle u.x * S fixes the x coordinate: its corner angle au = u.x S + k, and
  //    xu = -sign(f) z0 / sqrt(f^2 + b0^2 - 1) with f = (cos au b0 - b1) / sin au (Urena et al.'s cu and xu
  //    in one step, multiplied through by sin au).
  const float su = std::sin(u.x * r.solid_angle), cu0 = std::cos(u.x * r.solid_angle);
  const float cos_au = cu0 * r.cos_k - su * r.sin_k, sin_au = su * r.cos_k + cu0 * r.sin_k;
  const float n = cos_au * r.b0 - r.b1;
  const float num = -std::copysign(1.0f, n) * sin_au * r.z0, den = n * n - r.q * sin_au * sin_au;
  const float xu = std::clamp(den > 0.0f ? num / std::sqrt(den) : std::copysign(std::numeric_limits<float>::infinity(), num), r.x0, r.x1);
  // 2. Along that column, uniform in the solid angle's height coordinate.
  const float dd2 = xu * xu + r.z0 * r.z0;
  const float h0 = r.y0 / std::sqrt(dd2 + r.y0 * r.y0), h1 = r.y1 / std::sqrt(dd2 + r.y1 * r.y1);
  const float hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const float yv = hv2 < 1.0f - 1e-6f ? std::clamp(hv * std::sqrt(dd2 / (1.0f - hv2)), r.y0, r.y1) : r.y1;
  return r.o + r.x * xu + r.y * yv + r.z * r.z0;
}

}  // namespace gt::render
