// Solid-angle sampling of triangles (render/spherical_triangle.h) and its use for emissive triangles in
// LightSet: the solid angle against the closed form in double precision and an exact octant, every
// sample inside the triangle, uniform density over the solid angle (chi-square over a 16-way
// subdivision), and the light sample's pdf equal to what pdf_emitter() reports for the same point (the
// MIS weights depend on it).
#include "render/embree_device.h"
#include "render/embree_scene.h"
#include "render/environment.h"
#include "render/lights.h"
#include "render/spherical_triangle.h"
#include "render/studio_rig.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace gt::render {
namespace {

using Imath::V3f;

double oosterom_solid_angle(const V3f& p, const V3f& v0, const V3f& v1, const V3f& v2) {
  const Imath::V3d a = Imath::V3d(v0 - p).normalized(), b = Imath::V3d(v1 - p).normalized(),
                   c = Imath::V3d(v2 - p).normalized();
  return 2.0 * std::atan2(std::abs(a.dot(b.cross(c))), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
}

// Barycentrics of the point where the ray p + t w meets the triangle's plane (t may be negative).
V3f plane_barycentrics(const V3f& p, const V3f& w, const V3f& v0, const V3f& v1, const V3f& v2, float& t) {
  const V3f e1 = v1 - v0, e2 = v2 - v0, pv = w.cross(e2);
  const float det = e1.dot(pv);
  const V3f tv = p - v0, qv = tv.cross(e1);
  const float b1 = tv.dot(pv) / det, b2 = w.dot(qv) / det;
  t = e2.dot(qv) / det;
  return {1.0f - b1 - b2, b1, b2};
}

struct Case {
  V3f p, v0, v1, v2;
};

std::vector<Case> random_cases(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Case> cases;
  while (static_cast<int>(cases.size()) < n) {
    Case c{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
    if (spherical_triangle(c.p, c.v0, c.v1, c.v2).usable) cases.push_back(c);
  }
  return cases;
}

TEST(SphericalTriangle, SolidAngleMatchesClosedForm) {
  for (const Case& c : random_cases(500, 7u)) {
    const SphericalTriangle t = spherical_triangle(c.p, c.v0, c.v1, c.v2);
    const double ref = oosterom_solid_angle(c.p, c.v0, c.v1, c.v2);
    EXPECT_NEAR(t.solid_angle, ref, 2e-3 * ref + 2e-5);
  }
  // An octant: the triangle through the three unit axis points spans exactly 4 pi / 8 from the origin.
  EXPECT_NEAR(spherical_triangle(V3f(0), V3f(1, 0, 0), V3f(0, 1, 0), V3f(0, 0, 1)).solid_angle, M_PI / 2, 1e-5);
  // Degenerate and tiny triangles are not usable (the light falls back to area sampling).
  EXPECT_FALSE(spherical_triangle(V3f(0), V3f(1, 0, 0), V3f(2, 0, 0), V3f(0, 0, 1)).usable);
  EXPECT_FALSE(spherical_triangle(V3f(0), V3f(100, 0, 0), V3f(100, 0.1f, 0), V3f(100, 0, 0.1f)).usable);
}

TEST(SphericalTriangle, EverySampleLiesInsideTheTriangle) {
  for (const Case& c : random_cases(100, 11u)) {
    const SphericalTriangle t = spherical_triangle(c.p, c.v0, c.v1, c.v2);
    for (int i = 0; i < 32; ++i)
      for (int j = 0; j < 32; ++j) {
        const V3f w = sample_spherical_triangle(t, Imath::V2f((i + 0.5f) / 32, (j + 0.5f) / 32));
        ASSERT_NEAR(w.length(), 1.0f, 1e-5f);
        float dist;
        const V3f b = plane_barycentrics(c.p, w, c.v0, c.v1, c.v2, dist);
        ASSERT_GT(dist, 0.0f);
        EXPECT_GE(std::min({b.x, b.y, b.z}), -2e-3f) << "u " << i << "," << j;
      }
  }
}

// Counts over the 16 sub-triangles of two midpoint subdivisions must follow their solid angles.
TEST(SphericalTriangle, DensityIsUniformOverTheSolidAngle) {
  std::mt19937 rng(99u);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  int case_index = 0;
  for (const Case& c : random_cases(8, 5u)) {
    std::vector<std::array<V3f, 3>> tris{{c.v0, c.v1, c.v2}};
    for (int level = 0; level < 2; ++level) {
      std::vector<std::array<V3f, 3>> next;
      for (const auto& t : tris) {
        const V3f m01 = 0.5f * (t[0] + t[1]), m12 = 0.5f * (t[1] + t[2]), m20 = 0.5f * (t[2] + t[0]);
        next.push_back({t[0], m01, m20});
        next.push_back({m01, t[1], m12});
        next.push_back({m20, m12, t[2]});
        next.push_back({m01, m12, m20});
      }
      tris = next;
    }
    const SphericalTriangle st = spherical_triangle(c.p, c.v0, c.v1, c.v2);
    constexpr int kSamples = 200000;
    std::vector<int> count(tris.size(), 0);
    // Which sub-triangle a direction hits, by barycentric coordinates in the big triangle.
    for (int s = 0; s < kSamples; ++s) {
      const V3f w = sample_spherical_triangle(st, Imath::V2f(u01(rng), u01(rng)));
      float dist;
      const V3f b = plane_barycentrics(c.p, w, c.v0, c.v1, c.v2, dist);
      const V3f x = c.v0 * b.x + c.v1 * b.y + c.v2 * b.z;
      int best = 0;
      float best_min = -1e30f;
      for (size_t k = 0; k < tris.size(); ++k) {
        float tk;
        const V3f bk = plane_barycentrics(c.p, (x - c.p).normalized(), tris[k][0], tris[k][1], tris[k][2], tk);
        const float m = std::min({bk.x, bk.y, bk.z});
        if (m > best_min) best_min = m, best = static_cast<int>(k);
      }
      ++count[best];
    }
    double chi2 = 0, total = 0;
    for (size_t k = 0; k < tris.size(); ++k) total += oosterom_solid_angle(c.p, tris[k][0], tris[k][1], tris[k][2]);
    EXPECT_NEAR(total, st.solid_angle, 2e-3 * st.solid_angle);
    for (size_t k = 0; k < tris.size(); ++k) {
      const double expected = kSamples * oosterom_solid_angle(c.p, tris[k][0], tris[k][1], tris[k][2]) / total;
      chi2 += (count[k] - expected) * (count[k] - expected) / expected;
    }
    // 15 degrees of freedom: P(chi2 > 40.8) = 0.0003 per case; a biased map gives thousands.
    EXPECT_LT(chi2, 40.8) << "case " << case_index;
    ++case_index;
  }
}

// LightSet: for a quad light near a point (solid-angle sampling) and far away (area sampling), the pdf a
// light sample carries equals pdf_emitter() at the sampled point, and the mean of radiance / pdf over
// samples gives the quad's irradiance-free integral: the solid angle times the radiance.
TEST(SphericalTriangle, LightSamplePdfMatchesPdfEmitter) {
  SceneGeometry g;
  AreaLightDesc quad = testing::area_light({0, 0, 0}, {0, 0, 1}, {0.4f, 0.4f}, 3.0f);
  quad.two_sided = true;
  const int inst = append_area_light(g, quad);
  EmbreeDevice device;
  TracingScene scene(device, g);
  scene.set_instance_transforms({{g.instances[inst].offset}});
  Environment black;
  LightSet lights(scene, {}, black);
  for (const V3f& from : {V3f(0.1f, 0.05f, 0.3f), V3f(0.5f, -0.2f, 40.0f)}) {
    std::mt19937 rng(3u);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    double sum = 0;
    int misses = 0;
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) {
      const std::optional<LightSample> sample = lights.sample(from, Imath::V2f(u01(rng), u01(rng)), 0.5f);
      ASSERT_TRUE(sample);
      const LightSample& ls = *sample;
      // Find the hit on the quad the way the integrator would (a BSDF ray along ls.wi).
      const std::optional<Hit> hit = scene.intersect(Ray{from, ls.wi, 0.0f, 1e30f, 0.5f});
      sum += ls.radiance.x / ls.pdf;
      // A sample on the quad's rim (u near 0 maps to an edge) may graze past it: rare.
      if (!hit) {
        ++misses;
        continue;
      }
      const SurfacePoint sp = scene.surface_point(hit->instance, hit->prim, hit->u, hit->v, 0.5f);
      // On the shared diagonal the ray may report the other triangle, whose pdf differs: rare too.
      if (std::abs(lights.pdf_emitter(hit->instance, hit->prim, from, sp, 0.5f) - ls.pdf) > 2e-3f * ls.pdf) ++misses;
    }
    EXPECT_LT(misses, kN / 1000) << "from z " << from.z;
    const V3f c[4] = {{-0.2f, -0.2f, 0}, {0.2f, -0.2f, 0}, {0.2f, 0.2f, 0}, {-0.2f, 0.2f, 0}};
    const double omega = oosterom_solid_angle(from, c[0], c[1], c[2]) + oosterom_solid_angle(from, c[0], c[2], c[3]);
    EXPECT_NEAR(sum / kN, 3.0 * omega, 0.01 * 3.0 * omega) << "from z " << from.z;
  }
}

}  // namespace
}  // namespace gt::render
