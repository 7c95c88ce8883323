// The specular lobe's selection table (render/lobe_selection.h): the compiled copy is its computation bit for
// bit, its corners are the obvious answers, and the probability it gives lowers the variance of the BSDF's
// own estimate of its albedo against the albedo rule, for rough, glossy and grazing lobes alike.
#include "render/lobe_selection.h"

#include "render/bsdf.h"
#include "render/microfacet.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace gt::render {
namespace {

TEST(LobeSelection, CompiledTableEqualsItsComputation) {
  const LobeTable computed = compute_lobe_table();
  if (std::memcmp(computed.a.data(), lobe_table().a.data(), sizeof computed.a) != 0) {
    const std::string path = std::string(GT_BINARY_DIR) + "/lobe_selection_data.inc";
    std::ofstream(path) << lobe_table_source(computed);
    ADD_FAILURE() << "src/render/lobe_selection_data.inc is stale: copy the regenerated " << path << " over it";
  }
  const LobeTable& t = lobe_table();
  for (float mu : {0.05f, 0.5f, 1.0f})
    for (float r : {0.1f, 0.5f, 0.9f})
      EXPECT_EQ(specular_selection(t, mu, r, 0.0f), 0.0f) << mu << " " << r;  // no specular: never sampled
  // A rough lobe seen head-on is sampled better by the cosine lobe (even a rough metal's: its visible-normal
  // samples below the horizon are lost); a near-mirror one keeps the albedo rule, and a rough one seen at a
  // grazing angle, where it is a narrow forward lobe, is sampled more than the rule says.
  EXPECT_LT(specular_selection(t, 1.0f, 0.9f, 0.2f), 0.05f);
  EXPECT_LT(specular_selection(t, 1.0f, 0.9f, 1.0f), 0.05f);
  EXPECT_NEAR(specular_selection(t, 1.0f, 0.1f, 0.5f), 0.5f, 0.05f);
  EXPECT_GT(specular_selection(t, 0.02f, 0.7f, 0.25f), 0.4f);
}

// The BSDF's estimate of its own albedo, f cos / pdf over its samples: the variance with the table's lobe
// probability is below the albedo rule's for the materials of the shipped scenes (rough grey backdrop,
// bone, glossy plastic, rough metal) at every view angle, and the mean is the same (both are unbiased).
TEST(LobeSelection, TheTablesProbabilityLowersTheVarianceOfTheAlbedoEstimate) {
  struct Case {
    float base, roughness, metallic;
  };
  for (const Case c :
       {Case{0.22f, 0.9f, 0}, Case{0.8f, 0.5f, 0}, Case{0.5f, 0.3f, 0}, Case{0.5f, 0.1f, 0}, Case{0.9f, 0.8f, 1}})
    for (float mu : {1.0f, 0.6f, 0.3f, 0.12f, 0.03f, 0.005f}) {  // 0.005: the Bsdf bends its normal to 0.01
      SurfaceSample s;
      s.base_color = Imath::V3f(c.base);
      s.roughness = c.roughness;
      s.metallic = c.metallic;
      s.shading_normal = s.geometric_normal = Imath::V3f(0, 0, 1);
      const Imath::V3f wo(std::sqrt(1 - mu * mu), 0, mu);
      const Bsdf b(s, wo);
      float ws, wc;
      b.lobe_weights(ws, wc);
      const float rule = ws / (ws + wc), chosen = b.specular_probability();
      // The same one-sample mixture estimator f cos / (a p_ggx + (1 - a) p_cos) at the two probabilities,
      // from the same stratified points (u.x picks the lobe).
      const float alpha = std::max(ggx::kMinAlpha, c.roughness * c.roughness);
      double m[2] = {0, 0}, m2[2] = {0, 0};
      constexpr int kN = 1 << 16;
      for (int pass = 0; pass < 2; ++pass) {
        const float a = pass == 0 ? rule : chosen;
        for (int i = 0; i < kN; ++i) {
          const float u0 = (i + 0.5f) / kN, u1 = std::fmod(0.5f + i * 0.6180339887f, 1.0f);
          Imath::V3f l;
          if (u0 < a) {
            const Imath::V3f h = ggx::sample_visible_normal(wo, alpha, u0 / a, u1);
            l = 2.0f * wo.dot(h) * h - wo;
          } else {
            l = cosine_local(Imath::V2f((u0 - a) / (1 - a), u1));
          }
          if (!(l.z > 0.0f)) continue;
          l.normalize();
          const double p = a * ggx::reflected_pdf(wo, l, alpha) + (1 - a) * l.z / kPiF;
          const Imath::V3f f = b.eval(l);
          const double w = (f.x + f.y + f.z) / 3 / p;
          m[pass] += w, m2[pass] += w * w;
        }
        m[pass] /= kN, m2[pass] = m2[pass] / kN - m[pass] * m[pass];
      }
      std::printf("base %.2f roughness %.1f metallic %.0f mu %.2f: a %.3f (rule %.3f), variance %.5f -> %.5f\n", c.base,
                  c.roughness, c.metallic, mu, chosen, rule, m2[0], m2[1]);
      EXPECT_NEAR(m[1], m[0], 0.01 * m[0]) << c.base << " " << c.roughness << " mu " << mu;
      EXPECT_LE(m2[1], m2[0] * 1.02 + 1e-7) << c.base << " " << c.roughness << " mu " << mu << ": a " << chosen
                                            << " against the rule's " << rule;
    }
}

}  // namespace
}  // namespace gt::render
