// GGX albedo tables (render/albedo_tables.h): their computation, and the compiled-in copy.
#include "render/albedo_tables.h"

#include "render/microfacet.h"

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace gt::render {

namespace {

using Imath::V3f;

constexpr int kTableSamples = 1024;

float radical_inverse2(uint32_t i) {
  i = (i << 16u) | (i >> 16u);
  i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
  i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
  i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
  i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
  return static_cast<float>(i) * 2.3283064365386963e-10f;
}

float node_alpha(int ri) {
  const float r = static_cast<float>(ri) / (kRRes - 1);
  return std::max(ggx::kMinAlpha, r * r);
}

float lookup_column(const float* e, float mu) {
  const float x = std::sqrt(std::clamp(mu, 0.0f, 1.0f)) * (kMuRes - 1);
  const int x0 = std::min(static_cast<int>(x), kMuRes - 2);
  const float fx = x - x0;
  return (1 - fx) * e[x0] + fx * e[x0 + 1];
}

// 2 * integral of e(mu) mu over [0, 1] for the interpolated column, by fine midpoint quadrature, so the
// compensation lobes integrate to what the lookups promise (error ~1e-6).
float cosine_average(const float* e) {
  constexpr int kSteps = 4096;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const float mu = (i + 0.5f) / kSteps;
    sum += lookup_column(e, mu) * mu;
  }
  return static_cast<float>(2.0 * sum / kSteps);
}

}  // namespace

AlbedoTables compute_albedo_tables() {
  AlbedoTables t;
  for (int ri = 0; ri < kRRes; ++ri) {
    const float alpha = node_alpha(ri);
    std::array<float, kMuRes> col_a{}, col_b{};
    for (int mi = 0; mi < kMuRes; ++mi) {
      const float x = static_cast<float>(mi) / (kMuRes - 1);
      const float mu = std::max(1.0e-3f, x * x);
      const V3f wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
      const float g1o = ggx::G1(wo, alpha);
      double sa = 0.0, sb = 0.0;
      for (int k = 0; k < kTableSamples; ++k) {
        const float u1 = (k + 0.5f) / kTableSamples, u2 = radical_inverse2(static_cast<uint32_t>(k));
        const V3f m = ggx::sample_visible_normal(wo, alpha, u1, u2);
        const float om = wo.dot(m);
        const V3f wi = 2.0f * om * m - wo;
        if (wi.z <= 0.0f || om <= 0.0f) continue;
        // VNDF estimator of the albedo: f cos / pdf = F G2 / G1(wo).
        const float w = ggx::G2(wo, wi, alpha) / g1o;
        const float q = 1.0f - om, q2 = q * q;
        const float s = q2 * q2 * q;
        sa += w;
        sb += w * s;
      }
      col_a[mi] = static_cast<float>(sa / kTableSamples);
      col_b[mi] = static_cast<float>(sb / kTableSamples);
      t.ea[mi * kRRes + ri] = col_a[mi];
      t.eb[mi * kRRes + ri] = col_b[mi];
    }
    t.ea_avg[ri] = cosine_average(col_a.data());
    t.eb_avg[ri] = cosine_average(col_b.data());
  }
  return t;
}




// ea, eb, ea_avg, eb_avg in that order.
constexpr float kCompiled[] = {
#include "render/albedo_tables_data.inc"
};
static_assert(sizeof(kCompiled) / sizeof(float) == 2 * kMuRes * kRRes + 2 * kRRes, "albedo_tables_data.inc size");

const AlbedoTables& albedo_tables() {
  static const AlbedoTables t = [] {
    AlbedoTables a;
    const float* v = kCompiled;
    std::copy(v, v + kMuRes * kRRes, a.ea.begin());
    v += kMuRes * kRRes;
    std::copy(v, v + kMuRes * kRRes, a.eb.begin());
    v += kMuRes * kRRes;
    std::copy(v, v + kRRes, a.ea_avg.begin());
    v += kRRes;
    std::copy(v, v + kRRes, a.eb_avg.begin());
    return a;
  }();
  return t;
}

std::string albedo_tables_source(const AlbedoTables& t) {
  std::string s;
  char buf[32];
  auto put = [&](const char* name, const float* v, int n) {
    s += std::string("// ") + name + "\n";
    for (int i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, "%a,%s", static_cast<double>(v[i]), (i % 8 == 7 || i == n - 1) ? "\n" : " ");
      s += buf;
    }
  };
  s += "// Generated: render/albedo_tables.h (compute_albedo_tables, checked by AlbedoTables.*). ea, eb, ea_avg, eb_avg.\n";
  put("ea", t.ea.data(), kMuRes * kRRes);
  put("eb", t.eb.data(), kMuRes * kRRes);
  put("ea_avg", t.ea_avg.data(), kRRes);
  put("eb_avg", t.eb_avg.data(), kRRes);
  return s;
}

}  // namespace gt::render
