// GGX (Trowbridge-Reitz) microfacet helpers in a local shading frame (z = normal): distribution D,
// Smith Lambda/G1 and height-correlated G2 (Heitz 2014, "Understanding the masking-shadowing function"),
// visible-normal sampling and its density (Heitz 2018, "Sampling the GGX distribution of visible normals").
#pragma once

#include "common/math.h"

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>

namespace gt::render::ggx {

inline constexpr float kMinAlpha = 1.0e-3f;  // below this D overflows float; still a near-mirror

// Isotropic GGX normal distribution, m in the local frame.
inline float D(const Imath::V3f& m, float alpha) {
  if (m.z <= 0.0f) return 0.0f;
  const float a2 = alpha * alpha;
  const float c2 = m.z * m.z;
  const float t = c2 * (a2 - 1.0f) + 1.0f;
  return a2 / (kPiF * t * t);
}

// Smith Lambda for direction w (local frame).
inline float lambda(const Imath::V3f& w, float alpha) {
  const float c2 = w.z * w.z;
  if (c2 <= 0.0f) return 1.0e30f;
  const float s2 = std::max(0.0f, 1.0f - c2);
  const float tan2 = s2 / c2;
  return 0.5f * (-1.0f + std::sqrt(1.0f + alpha * alpha * tan2));
}

inline float G1(const Imath::V3f& w, float alpha) { return 1.0f / (1.0f + lambda(w, alpha)); }

// Height-correlated masking-shadowing.
inline float G2(const Imath::V3f& wo, const Imath::V3f& wi, float alpha) {
  return 1.0f / (1.0f + lambda(wo, alpha) + lambda(wi, alpha));
}

// Samples a visible normal for wo (wo.z > 0), u in [0,1)^2 (Heitz 2018, listing 1).
inline Imath::V3f sample_visible_normal(const Imath::V3f& wo, float alpha, float u1, float u2) {
  const Imath::V3f vh = Imath::V3f(alpha * wo.x, alpha * wo.y, wo.z).normalized();
  const float lensq = vh.x * vh.x + vh.y * vh.y;
  const Imath::V3f t1 = lensq > 0.0f ? Imath::V3f(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : Imath::V3f(1, 0, 0);
  const Imath::V3f t2 = vh.cross(t1);
  const float r = std::sqrt(u1);
  const float phi = 2.0f * kPiF * u2;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
  const Imath::V3f nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  return Imath::V3f(alpha * nh.x, alpha * nh.y, std::max(1.0e-7f, nh.z)).normalized();
}

// Solid-angle density of the reflected direction wi = reflect(wo, m) when m ~ visible normals of wo:
// D_wo(m) / (4 |wo.m|) = G1(wo) D(m) / (4 wo.z).
inline float reflected_pdf(const Imath::V3f& wo, const Imath::V3f& wi, float alpha) {
  if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
  Imath::V3f m = wo + wi;
  const float len = m.length();
  if (len <= 0.0f) return 0.0f;
  m /= len;
  return G1(wo, alpha) * D(m, alpha) / (4.0f * wo.z);
}

}  // namespace gt::render::ggx
