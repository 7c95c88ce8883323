// Spherical rectangle sampling (Urena et al. 2013, algorithm 1; the clamps of their reference code keep
// float round-off from leaving the rectangle).
#include "render/spherical_rectangle.h"

#include "common/math.h"

#include <algorithm>
#include <cmath>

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
  const Imath::V3f v00(r.x0, r.y0, r.z0), v01(r.x0, r.y1, r.z0), v10(r.x1, r.y0, r.z0), v11(r.x1, r.y1, r.z0);
  const Imath::V3f n0 = v00.cross(v10).normalized(), n1 = v10.cross(v11).normalized();
  const Imath::V3f n2 = v11.cross(v01).normalized(), n3 = v01.cross(v00).normalized();
  const auto angle = [](const Imath::V3f& a, const Imath::V3f& b) {
    return std::acos(std::clamp(-a.dot(b), -1.0f, 1.0f));
  };
  const float g0 = angle(n0, n1), g1 = angle(n1, n2), g2 = angle(n2, n3), g3 = angle(n3, n0);
  r.b0 = n0.z;
  r.b1 = n2.z;
  r.k = 2 * kPiF - g2 - g3;
  r.solid_angle = g0 + g1 - r.k;
  r.usable = r.solid_angle >= kMinSphericalRectangle && std::isfinite(r.solid_angle);
  return r;
}

Imath::V3f sample_spherical_rectangle(const SphericalRectangle& r, const Imath::V2f& u) {
  // 1. A sub-rectangle of solid angle u.x * S fixes the x coordinate.
  const float au = u.x * r.solid_angle + r.k;
  const float fu = (std::cos(au) * r.b0 - r.b1) / std::sin(au);
  float cu = std::copysign(1.0f, fu) / std::sqrt(fu * fu + r.b0 * r.b0);
  cu = std::clamp(cu, -1.0f, 1.0f);
  float xu = -(cu * r.z0) / std::max(std::sqrt(1.0f - cu * cu), 1e-9f);
  xu = std::clamp(xu, r.x0, r.x1);
  // 2. Along that column, uniform in the solid angle's height coordinate.
  const float dd = std::sqrt(xu * xu + r.z0 * r.z0);
  const float h0 = r.y0 / std::sqrt(dd * dd + r.y0 * r.y0), h1 = r.y1 / std::sqrt(dd * dd + r.y1 * r.y1);
  const float hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
  const float yv = hv2 < 1.0f - 1e-6f ? std::clamp(hv * dd / std::sqrt(1.0f - hv2), r.y0, r.y1) : r.y1;
  return r.o + r.x * xu + r.y * yv + r.z * r.z0;
}

}  // namespace gt::render
