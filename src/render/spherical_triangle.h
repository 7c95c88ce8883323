// Uniform solid-angle sampling of a triangle seen from a point (Arvo, "Stratified Sampling of Spherical
// Triangles", SIGGRAPH 1995). Area sampling has density d^2 / (A cos theta_l), which varies strongly over a
// light that is near or seen edge-on; sampling the solid angle makes the light's pdf constant (1 / Omega),
// which is what Cycles does for large, near mesh-light triangles. Used by LightSet for emissive triangles.
#pragma once

#include <Imath/ImathVec.h>

namespace gt::render {

// Solid angles outside this range fall back to area sampling: below, the spherical construction loses
// float precision (the triangle is tiny or far); above, the point is almost on the triangle's plane
// inside it (pbrt-v4 uses the same bounds).
inline constexpr float kMinSphericalTriangle = 3.0e-4f;
inline constexpr float kMaxSphericalTriangle = 6.22f;

struct SphericalTriangle {
  Imath::V3f a, b, c;                  // unit directions from the point to the vertices
  float cos_alpha = 1, sin_alpha = 0;  // interior angle alpha at a
  float solid_angle = 0;               // area on the unit sphere (steradians)
  bool usable = false;                 // solid angle inside [kMinSphericalTriangle, kMaxSphericalTriangle]
};

// The spherical triangle of (v0, v1, v2) seen from p.
SphericalTriangle spherical_triangle(const Imath::V3f& p, const Imath::V3f& v0, const Imath::V3f& v1,
                                     const Imath::V3f& v2);

// A direction uniformly distributed over the triangle's solid angle, u in [0, 1)^2 (Arvo's map: u.x
// selects the sub-triangle area, u.y the point along the arc). Requires t.usable.
Imath::V3f sample_spherical_triangle(const SphericalTriangle& t, const Imath::V2f& u);

}  // namespace gt::render
