// The specular lobe's variance-minimising selection probability (render/lobe_selection.h): its
// computation from the BSDF itself, and the compiled-in copy.
#include "render/lobe_selection.h"

#include "render/bsdf.h"
#include "render/environment.h"  // luminance
#include "render/microfacet.h"
#include "render/sampler.h"

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace gt::render {

namespace {

using Imath::V3f;

constexpr int kSamples = 2048;  // per (mu_o, r): even indices from the GGX lobe, odd from the cosine lobe
constexpr int kSteps = 64;      // the grid of a

float radical_inverse2(uint32_t i) { return static_cast<float>(reverse_bits_inline(i)) * 2.3283064365386963e-10f; }

SurfaceSample unit_material(float base, float roughness) {
  SurfaceSample s;
  s.base_color = V3f(base);
  s.metallic = 0.0f;
  s.roughness = roughness;
  s.specular = 1.0f;
  s.shading_normal = s.geometric_normal = V3f(0, 0, 1);
  return s;
}

}  // namespace

LobeTable compute_lobe_table() {
  LobeTable t;
  std::vector<double> fs(kSamples), fd(kSamples), ps(kSamples), pd(kSamples);
  for (int mi = 0; mi < kLobeMuRes; ++mi) {
    const float x = static_cast<float>(mi) / (kLobeMuRes - 1);
    // Not below 0.0101: under mu_o = 0.01 the Bsdf bends its shading normal toward wo (bsdf.cpp), so it sees
    // mu_o ~ 0.01 in a frame the samples below would not be drawn in. Rows 0 and 1 (mu 0.001, 0.0044 before)
    // had come out of that mismatch: 0.7 instead of the rule's 0.5 for a glossy lobe at grazing angles.
    const float mu = std::max(0.0101f, x * x);
    const V3f wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
    for (int ri = 0; ri < kLobeRRes; ++ri) {
      const float r = static_cast<float>(ri) / (kLobeRRes - 1);
      // The two lobes of the BSDF itself: the specular (base 0: GGX and its multiple scattering) and the
      // diffuse layer (base 1 less base 0), each over the albedo rule's weight for it.
      const Bsdf spec(unit_material(0.0f, r), wo), both(unit_material(1.0f, r), wo);
      float ws, wc0, wc1, unused;
      spec.lobe_weights(ws, wc0);
      both.lobe_weights(unused, wc1);
      const float wd = wc1 - wc0;
      const float alpha = std::max(ggx::kMinAlpha, r * r);
      const V3f wo_local(wo.x, wo.y, std::max(1.0e-4f, wo.z));
      for (int k = 0; k < kSamples; ++k) {
        const int j = k / 2;
        const float u1 = (j + 0.5f) / (kSamples / 2), u2 = radical_inverse2(static_cast<uint32_t>(j));
        V3f l;
        if (k % 2 == 0) {
          const V3f m = ggx::sample_visible_normal(wo_local, alpha, u1, u2);
          l = 2.0f * wo_local.dot(m) * m - wo_local;
        } else {
          l = cosine_local(Imath::V2f(u1, u2));
        }
        fs[k] = fd[k] = ps[k] = pd[k] = 0.0;
        if (!(l.z > 0.0f)) continue;
        l.normalize();
        const float s = luminance(spec.eval(l));
        fs[k] = ws > 0.0f ? s / ws : 0.0;
        fd[k] = wd > 0.0f ? (luminance(both.eval(l)) - s) / wd : 0.0;
        ps[k] = ggx::reflected_pdf(wo_local, l, alpha);
        pd[k] = l.z / kPiF;
      }
      for (int wi = 0; wi < kLobeWRes; ++wi) {
        const double w = static_cast<double>(wi) / (kLobeWRes - 1);
        float best_a = static_cast<float>(w);
        double best = -1.0;
        for (int ai = 0; ai <= kSteps; ++ai) {
          const double a = static_cast<double>(ai) / kSteps;
          double m = 0.0;
          bool finite = true;
          for (int k = 0; k < kSamples && finite; ++k) {
            const double f = w * fs[k] + (1.0 - w) * fd[k];
            if (!(f > 0.0)) continue;
            const double q = 0.5 * ps[k] + 0.5 * pd[k], p = a * ps[k] + (1.0 - a) * pd[k];
            if (!(p > 0.0)) finite = false;  // a direction the mixture cannot sample: biased, never chosen
            else m += f * f / (p * q);
          }
          if (finite && (best < 0.0 || m < best)) best = m, best_a = static_cast<float>(a);
        }
        t.a[(mi * kLobeRRes + ri) * kLobeWRes + wi] = best_a;
      }
    }
  }
  return t;
}

constexpr float kCompiled[] = {
#include "render/lobe_selection_data.inc"
};
static_assert(sizeof(kCompiled) / sizeof(float) == kLobeMuRes * kLobeRRes * kLobeWRes, "lobe_selection_data.inc size");

const LobeTable& lobe_table() {
  static const LobeTable t = [] {
    LobeTable l;
    std::copy(std::begin(kCompiled), std::end(kCompiled), l.a.begin());
    return l;
  }();
  return t;
}

std::string lobe_table_source(const LobeTable& t) {
  std::string s =
      "// Generated: render/lobe_selection.h (compute_lobe_table, checked by LobeSelection.*). a[mu][r][w].\n";
  char buf[32];
  for (size_t i = 0; i < t.a.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%a,%s", static_cast<double>(t.a[i]), (i % kLobeWRes == kLobeWRes - 1) ? "\n" : " ");
    s += buf;
  }
  return s;
}

float specular_selection(const LobeTable& t, float mu_o, float r, float w) {
  const float x = std::sqrt(std::clamp(mu_o, 0.0f, 1.0f)) * (kLobeMuRes - 1);
  const float y = std::clamp(r, 0.0f, 1.0f) * (kLobeRRes - 1);
  const float z = std::clamp(w, 0.0f, 1.0f) * (kLobeWRes - 1);
  const int x0 = std::min(static_cast<int>(x), kLobeMuRes - 2), y0 = std::min(static_cast<int>(y), kLobeRRes - 2);
  const int z0 = std::min(static_cast<int>(z), kLobeWRes - 2);
  const float fx = x - x0, fy = y - y0, fz = z - z0;
  const auto at = [&](int i, int j, int k) { return t.a[((x0 + i) * kLobeRRes + (y0 + j)) * kLobeWRes + (z0 + k)]; };
  const auto lerp = [](float a, float b, float f) { return a + f * (b - a); };
  const float c00 = lerp(at(0, 0, 0), at(0, 0, 1), fz), c01 = lerp(at(0, 1, 0), at(0, 1, 1), fz);
  const float c10 = lerp(at(1, 0, 0), at(1, 0, 1), fz), c11 = lerp(at(1, 1, 0), at(1, 1, 1), fz);
  return std::clamp(lerp(lerp(c00, c01, fy), lerp(c10, c11, fy), fx), 0.0f, 1.0f);
}

}  // namespace gt::render
