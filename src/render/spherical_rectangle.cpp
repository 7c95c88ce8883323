// Spherical rectangle sampling (Urena et al. 2013, algorithm 1; the clamps of their reference code keep
// float round-off from leaving the rectangle).
#include "render/spherical_rectangle.h"

#include "common/fast_math.h"
#include "common/math.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

namespace {

// The corner angles' pairwise sums g0 + g1 (corners (x1, y0), (x1, y1)) and g2 + g3 ((x0, y1), (x0, y0)) as
// complex numbers (cos, sin) up to positive factors; d: the corners' distances (x0, y0), (x1, y0), (x1, y1), (x0, y1).
// The angles do not depend on scale, so outside 1e-3..1e3 scene units the products (of degree 8 in the coordinates)
// are formed from coordinates divided by the largest: no overflow or underflow at any scene scale.
struct CornerSums {
  float ar, ai, br, bi;
};
[[gnu::always_inline]] inline CornerSums corner_sums(float x0, float x1, float y0, float y1, float z0, float d[4]) {
  float m = std::max(std::max(std::max(std::abs(x0), std::abs(x1)), std::max(std::abs(y0), std::abs(y1))),
                     std::abs(z0));
  if (m > 1e-3f && m < 1e3f) {
    m = 1.0f;  // products of degree 8 stay within float range: no rescaling needed
  } else {
    const float inv = 1.0f / m;
    x0 *= inv, x1 *= inv, y0 *= inv, y1 *= inv, z0 *= inv;
  }
  const float az = std::abs(z0), z2 = z0 * z0;
  const float d0 = std::sqrt(x0 * x0 + y0 * y0 + z2), d1 = std::sqrt(x1 * x1 + y0 * y0 + z2);
  const float d2 = std::sqrt(x1 * x1 + y1 * y1 + z2), d3 = std::sqrt(x0 * x0 + y1 * y1 + z2);
  d[0] = d0 * m, d[1] = d1 * m, d[2] = d2 * m, d[3] = d3 * m;
  const float c0 = x1 * y0, s0 = az * d1;   // the corner (x1, y0)
  const float c1 = -x1 * y1, s1 = az * d2;  // (x1, y1)
  const float c2 = x0 * y1, s2 = az * d3;   // (x0, y1)
  const float c3 = -x0 * y0, s3 = az * d0;  // (x0, y0)
  return {c0 * c1 - s0 * s1, c0 * s1 + c1 * s0, c2 * c3 - s2 * s3, c2 * s3 + c3 * s2};
}
// g0 + g1 + g2 + g3 = 2 pi + S with S in (0, 2 pi): the argument of the product of the two sums, which keeps
// full float precision when S is small (no 2 pi cancels). It is S - 2 pi when S > pi, but round-off can also
// make a tiny S slightly negative; the sum of the two pairs' arguments less pi each (no wrap, in (-2 pi, 2 pi),
// error ~1e-6 absolute) tells the two apart. A tiny S comes out 0: the light is then sampled by area.
float solid_angle_of(const CornerSums& c) {
  const float sa = atan2_fast(c.ar * c.bi + c.ai * c.br, c.ar * c.br - c.ai * c.bi);  // rel. error < 2e-7
  if (sa >= 0.0f) return sa;
  const float unwrapped = std::atan2(-c.ai, -c.ar) + std::atan2(-c.bi, -c.br);
  return unwrapped > 1.0f ? sa + 2 * kPiF : 0.0f;
}

// The height coordinates h = y / sqrt(x^2 + y^2 + z0^2) of the column at x, at its ends y0 and y1: uniform in h is
// uniform in solid angle along the column.
void column_heights(const SphericalRectangle& r, float x, float& dd2, float& h0, float& h1) {
  dd2 = x * x + r.z0 * r.z0;
  h0 = r.y0 / std::sqrt(dd2 + r.y0 * r.y0);
  h1 = r.y1 / std::sqrt(dd2 + r.y1 * r.y1);
}

}  // namespace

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
  // product of the four (cos g, sin g) as complex numbers, one atan2 (solid_angle_of). That has no cross product,
  // normalisation or acos (whose round-off near 0 and pi gave 22% error at 1 mm from the light's plane) and no
  // cancellation of 2 pi against the sum (2e-3 error at 30x the light's size): relative error within 3e-5 from
  // 1 mm to 30 m of a 0.4 m light, and within 1e-3 wherever usable.
  const float az = std::abs(r.z0), z2 = r.z0 * r.z0;
  const CornerSums cs = corner_sums(r.x0, r.x1, r.y0, r.y1, r.z0, r.dist);
  r.solid_angle = solid_angle_of(cs);
  const float br = cs.br, bi = cs.bi;
  const float bl = std::sqrt(br * br + bi * bi);  // k = 2 pi - (g2 + g3)
  r.cos_k = br / bl;
  r.sin_k = -bi / bl;
  const float ly0 = r.y0 * r.y0 + z2;
  r.b0 = -r.y0 / std::sqrt(ly0);
  r.b1 = r.y1 / std::sqrt(r.y1 * r.y1 + z2);
  r.q = z2 / ly0;
  // Seen nearly edge-on from outside its footprint, the parametrisation's x step loses float precision (chi-square
  // 200+ at 0.3% of the distance from the plane, the inverse off by 0.015 in u at 1.1%): there the light is
  // sampled by area, which is exact and, at a cosine near 0 on the light, as quiet.
  const bool outside = r.x0 > 0.0f || r.x1 < 0.0f || r.y0 > 0.0f || r.y1 < 0.0f;
  const float nearest = std::min(std::min(r.dist[0], r.dist[1]), std::min(r.dist[2], r.dist[3]));
  const bool edge_on = outside && az < kEdgeOnSphericalRectangle * nearest;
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
  const float x_inf = std::copysign(std::numeric_limits<float>::infinity(), num);
  const float xu = std::clamp(den > 0.0f ? num / std::sqrt(den) : x_inf, r.x0, r.x1);
  // 2. Along that column, uniform in the solid angle's height coordinate.
  float dd2, h0, h1;
  column_heights(r, xu, dd2, h0, h1);
  const float hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const float yv = hv2 < 1.0f - 1e-6f ? std::clamp(hv * std::sqrt(dd2 / (1.0f - hv2)), r.y0, r.y1) : r.y1;
  return r.o + r.x * xu + r.y * yv + r.z * r.z0;
}

Imath::V2f invert_spherical_rectangle(const SphericalRectangle& r, const Imath::V3f& q) {
  const Imath::V3f d = q - r.o;
  const float xq = std::clamp(d.dot(r.x), r.x0, r.x1), yq = std::clamp(d.dot(r.y), r.y0, r.y1);
  // u.x: the share of the solid angle of the columns x0..xq.
  float dist[4];
  const float sub = xq > r.x0 ? solid_angle_of(corner_sums(r.x0, xq, r.y0, r.y1, r.z0, dist)) : 0.0f;
  // u.y: where yq's height coordinate lies between the column's ends.
  float dd2, h0, h1;
  column_heights(r, xq, dd2, h0, h1);
  const float hq = yq / std::sqrt(dd2 + yq * yq);
  return {std::clamp(sub / r.solid_angle, 0.0f, 1.0f), h1 > h0 ? std::clamp((hq - h0) / (h1 - h0), 0.0f, 1.0f) : 0.5f};
}

}  // namespace gt::render
