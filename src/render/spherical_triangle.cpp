// Arvo (1995) section 4, with the interior angles from the great-circle normals computed by a
// cancellation-free formula.
#include "render/spherical_triangle.h"

#include <algorithm>
#include <cmath>

namespace gt::render {

namespace {
using Imath::V3f;
constexpr float kPi = 3.14159265358979323846f;

// Angle between two unit vectors, accurate near 0 and pi (unlike acos of the dot product).
float angle_between(const V3f& x, const V3f& y) {
  if (x.dot(y) < 0) return kPi - 2.0f * std::asin(std::min(1.0f, (x + y).length() * 0.5f));
  return 2.0f * std::asin(std::min(1.0f, (y - x).length() * 0.5f));
}

// Unit component of v orthogonal to unit w (zero if v is parallel to w).
V3f orthogonal_unit(const V3f& v, const V3f& w) {
  const V3f o = v - w * v.dot(w);
  const float len = o.length();
  return len > 0 ? o / len : V3f(0, 0, 0);
}
}  // namespace

SphericalTriangle spherical_triangle(const V3f& p, const V3f& v0, const V3f& v1, const V3f& v2) {
  SphericalTriangle t;
  const V3f d0 = v0 - p, d1 = v1 - p, d2 = v2 - p;
  const float l0 = d0.length(), l1 = d1.length(), l2 = d2.length();
  if (!(l0 > 0) || !(l1 > 0) || !(l2 > 0)) return t;
  t.a = d0 / l0;
  t.b = d1 / l1;
  t.c = d2 / l2;
  V3f n_ab = t.a.cross(t.b), n_bc = t.b.cross(t.c), n_ca = t.c.cross(t.a);
  const float la = n_ab.length(), lb = n_bc.length(), lc = n_ca.length();
  if (!(la > 0) || !(lb > 0) || !(lc > 0)) return t;  // two directions coincide: degenerate
  n_ab /= la;
  n_bc /= lb;
  n_ca /= lc;
  // Interior angle at each vertex: between the planes of its two sides.
  t.alpha = angle_between(n_ab, -n_ca);
  const float beta = angle_between(n_bc, -n_ab);
  const float gamma = angle_between(n_ca, -n_bc);
  t.solid_angle = std::max(0.0f, t.alpha + beta + gamma - kPi);
  t.usable = t.solid_angle >= kMinSphericalTriangle && t.solid_angle <= kMaxSphericalTriangle;
  return t;
}

V3f sample_spherical_triangle(const SphericalTriangle& t, const Imath::V2f& u) {
  // Area of the sub-triangle (a, b, c') to hit, then the vertex c' on the arc a-c that gives it.
  const float area = u.x * t.solid_angle;
  const float s = std::sin(area - t.alpha), c = std::cos(area - t.alpha);
  const float cos_alpha = std::cos(t.alpha), sin_alpha = std::sin(t.alpha);
  const float uu = c - cos_alpha;
  const float vv = s + sin_alpha * t.a.dot(t.b);  // a.b = cos of the side opposite c
  const float denom = (vv * s + uu * c) * sin_alpha;
  float q = denom != 0 ? ((vv * c - uu * s) * cos_alpha - vv) / denom : 1.0f;
  q = std::clamp(q, -1.0f, 1.0f);
  const V3f c_prime = q * t.a + std::sqrt(std::max(0.0f, 1.0f - q * q)) * orthogonal_unit(t.c, t.a);
  // Then a point on the arc b-c' with the density that makes the whole map uniform.
  const float z = 1.0f - u.y * (1.0f - c_prime.dot(t.b));
  const V3f w = z * t.b + std::sqrt(std::max(0.0f, 1.0f - z * z)) * orthogonal_unit(c_prime, t.b);
  return w.normalized();
}

}  // namespace gt::render
