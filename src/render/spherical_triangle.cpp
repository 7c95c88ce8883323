// Arvo (1995) section 4. The solid angle comes from the Van Oosterom-Strackee formula (one atan2) and
// the angle at a only as its cosine and sine (from the great-circle normals), so a light sample costs one
// atan2 and one sincos instead of three asin and two sincos.
#include "render/spherical_triangle.h"

#include "common/fast_math.h"

#include <algorithm>
#include <cmath>

namespace gt::render {

namespace {
using Imath::V3f;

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
  // Great-circle normals of the sides at a; the angle between them is alpha.
  V3f n_ab = t.a.cross(t.b), n_ac = t.a.cross(t.c);
  const float lab = n_ab.length(), lac = n_ac.length();
  if (!(lab > 0) || !(lac > 0)) return t;  // two directions coincide: degenerate
  n_ab /= lab;
  n_ac /= lac;
  t.cos_alpha = std::clamp(n_ab.dot(n_ac), -1.0f, 1.0f);
  t.sin_alpha = std::min(1.0f, n_ab.cross(n_ac).length());
  const float triple = std::abs(t.a.dot(t.b.cross(t.c)));
  t.solid_angle = 2.0f * atan2_fast(triple, 1.0f + t.a.dot(t.b) + t.b.dot(t.c) + t.c.dot(t.a));  // rel. < 2e-7
  t.usable = t.solid_angle >= kMinSphericalTriangle && t.solid_angle <= kMaxSphericalTriangle && t.sin_alpha > 0;
  return t;
}

V3f sample_spherical_triangle(const SphericalTriangle& t, const Imath::V2f& u) {
  // Area of the sub-triangle (a, b, c') to hit, then the vertex c' on the arc a-c that gives it.
  const float area = u.x * t.solid_angle;
  const float cos_alpha = t.cos_alpha, sin_alpha = t.sin_alpha;
  const float sa = std::sin(area), ca = std::cos(area);
  const float s = sa * cos_alpha - ca * sin_alpha, c = ca * cos_alpha + sa * sin_alpha;  // of area - alpha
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
