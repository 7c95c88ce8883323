// Spherical rectangle sampling (Urena et al. 2013): the solid angle equals its two triangles', samples lie
// on the rectangle and are uniform in solid angle (each sub-rectangle gets its share of samples), and the
// rectangle light's sample pdf equals the pdf the integrator computes for a BSDF ray hitting the quad.
#include "render/spherical_rectangle.h"

#include "render/embree_device.h"
#include "render/lights.h"
#include "render/spherical_triangle.h"
#include "render/studio_rig.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <random>

namespace gt::render {
namespace {

using Imath::V3f;

const V3f kCorner(-0.2f, -0.1f, 0.0f), kEx(0.4f, 0.0f, 0.0f), kEy(0.0f, 0.3f, 0.0f);

TEST(SphericalRectangle, SolidAngleIsTheTwoTrianglesSum) {
  for (const V3f& p :
       {V3f(0.05f, 0.02f, 0.3f), V3f(1.0f, -0.5f, 0.2f), V3f(0.0f, 0.0f, -2.0f), V3f(0.3f, 0.2f, 0.01f)}) {
    const SphericalRectangle r = spherical_rectangle(p, kCorner, kEx, kEy);
    ASSERT_TRUE(r.usable) << p;
    const V3f a = kCorner, b = kCorner + kEx, c = kCorner + kEx + kEy, d = kCorner + kEy;
    const float two = spherical_triangle(p, a, b, c).solid_angle + spherical_triangle(p, a, c, d).solid_angle;
    EXPECT_NEAR(r.solid_angle, two, 1e-4f * two + 1e-6f) << p;
  }
  EXPECT_FALSE(spherical_rectangle(V3f(0, 0, 0), kCorner, kEx, kEy).usable);    // in the plane
  EXPECT_FALSE(spherical_rectangle(V3f(0, 0, 500), kCorner, kEx, kEy).usable);  // too far: area sampling
}

TEST(SphericalRectangle, SamplesAreUniformInSolidAngle) {
  for (const V3f& p : {V3f(0.05f, 0.02f, 0.3f), V3f(0.9f, -0.4f, 0.15f)}) {
    const SphericalRectangle r = spherical_rectangle(p, kCorner, kEx, kEy);
    ASSERT_TRUE(r.usable);
    // Count samples in a 4x3 grid of sub-rectangles; each cell should get its solid angle's share.
    constexpr int kNx = 4, kNy = 3, kN = 200000;
    int count[kNx][kNy] = {};
    std::mt19937 rng(11u);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int i = 0; i < kN; ++i) {
      const V3f q = sample_spherical_rectangle(r, Imath::V2f(u01(rng), u01(rng)));
      const V3f local = q - kCorner;
      ASSERT_NEAR(local.z, 0.0f, 1e-5f);
      const float s = local.x / kEx.x, t = local.y / kEy.y;
      ASSERT_GE(s, -1e-5f);
      ASSERT_LE(s, 1 + 1e-5f);
      ASSERT_GE(t, -1e-5f);
      ASSERT_LE(t, 1 + 1e-5f);
      ++count[std::min(kNx - 1, int(s * kNx))][std::min(kNy - 1, int(t * kNy))];
    }
    double chi2 = 0;
    for (int ix = 0; ix < kNx; ++ix)
      for (int iy = 0; iy < kNy; ++iy) {
        const V3f c0 = kCorner + kEx * (float(ix) / kNx) + kEy * (float(iy) / kNy);
        const SphericalRectangle cell = spherical_rectangle(p, c0, kEx / kNx, kEy / kNy);
        const double expected = kN * double(cell.solid_angle) / r.solid_angle;
        chi2 += (count[ix][iy] - expected) * (count[ix][iy] - expected) / expected;
      }
    // 11 degrees of freedom: 31.3 is the 0.001 quantile.
    EXPECT_LT(chi2, 31.3) << "from " << p;
  }
}

TEST(SphericalRectangle, RectangleLightPdfMatchesPdfEmitter) {
  SceneGeometry g;
  AreaLightDesc quad = testing::area_light({0, 0, 0}, {0, 0, 1}, {0.4f, 0.3f}, 2.0f);
  const int inst = append_area_light(g, quad);
  ASSERT_TRUE(RectangleLight::is_rectangle(g.meshes[g.instances[inst].mesh]));
  EmbreeDevice device;
  TracingScene scene(device, g);
  scene.set_instance_transforms({{g.instances[inst].offset}});
  Environment black;
  LightSet lights(scene, {}, black);
  for (const V3f& from : {V3f(0.1f, 0.05f, 0.3f), V3f(0.5f, -0.2f, 60.0f)}) {  // near: solid angle; far: area
    std::mt19937 rng(5u);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    double sum = 0;
    int misses = 0;
    constexpr int kN = 50000;
    for (int i = 0; i < kN; ++i) {
      const std::optional<LightSample> ls = lights.sample(from, Imath::V2f(u01(rng), u01(rng)), 0.5f);
      ASSERT_TRUE(ls);
      sum += ls->radiance.x / ls->pdf;
      const std::optional<Hit> hit = scene.intersect(Ray{from, ls->wi, 0.0f, 1e30f, 0.5f});
      if (!hit) {
        ++misses;  // a sample on the rim may graze past it: rare
        continue;
      }
      const SurfacePoint sp = scene.surface_point(hit->instance, hit->prim, hit->u, hit->v, 0.5f);
      EXPECT_NEAR(lights.pdf_emitter(hit->instance, hit->prim, from, sp, 0.5f), ls->pdf, 2e-3f * ls->pdf);
    }
    EXPECT_LT(misses, kN / 1000);
    // The irradiance-like estimate of radiance times solid angle.
    const SphericalRectangle r = spherical_rectangle(from, V3f(-0.2f, -0.15f, 0), V3f(0.4f, 0, 0), V3f(0, 0.3f, 0));
    const double omega = r.usable ? r.solid_angle : 0.12 * from.z / std::pow(from.length(), 3);
    EXPECT_NEAR(sum / kN, 2.0 * omega, 0.01 * 2.0 * omega) << "from z " << from.z;
  }
}

}  // namespace
}  // namespace gt::render
