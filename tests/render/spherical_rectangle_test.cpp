// Spherical rectangle sampling (Urena et al. 2013): the solid angle equals its two triangles' and a double-precision
// reference near the plane and far away, samples lie on the rectangle and are uniform in solid angle (each
// sub-rectangle gets its share of samples), the inverse map recovers u, the bilinear warp follows its density, the
// rectangle light's sample pdf equals the pdf the integrator computes for a BSDF ray hitting the quad, and with
// the receiver's normal the warped estimate gives the irradiance with less variance.
#include "render/spherical_rectangle.h"

#include "render/bsdf.h"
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
  EXPECT_FALSE(spherical_rectangle(V3f(0.5f, 0.05f, 0.001f), kCorner, kEx, kEy).usable);  // edge-on: area sampling
}

// The solid angle of corner + [0, w] x [0, h] (in the plane z = corner.z) from p, in double precision:
// two triangles by Van Oosterom and Strackee's formula.
double reference_solid_angle(const V3f& p, const V3f& corner, double w, double h) {
  const auto tri = [&](const Imath::V3d& a, const Imath::V3d& b, const Imath::V3d& c) {
    const double la = a.length(), lb = b.length(), lc = c.length();
    return 2 * std::atan2(std::abs(a.dot(b.cross(c))), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  };
  const Imath::V3d o = Imath::V3d(corner) - Imath::V3d(p);
  const Imath::V3d a = o, b = o + Imath::V3d(w, 0, 0), c = o + Imath::V3d(w, h, 0), d = o + Imath::V3d(0, h, 0);
  return tri(a, b, c) + tri(a, c, d);
}

TEST(SphericalRectangle, SolidAngleKeepsFloatPrecisionNearThePlaneAndFarAway) {
  // Points from 0.5 mm to 15 m from a 0.4 m x 0.3 m light, over and beside it. The acos-of-normals construction
  // this replaced was 22% off at 1 mm from the plane and 2e-3 off at 10-30 m.
  std::mt19937 rng(3u);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int usable = 0;
  for (const float scale : {1e-3f, 1e-2f, 0.1f, 1.0f, 10.0f, 30.0f}) {
    double worst = 0;
    for (int i = 0; i < 4000; ++i) {
      const V3f p(0.6f * u(rng), 0.5f * u(rng), scale * (0.5f + 0.5f * std::abs(u(rng))));
      const SphericalRectangle r = spherical_rectangle(p, kCorner, kEx, kEy);
      if (!r.usable) continue;
      ++usable;
      const double ref = reference_solid_angle(p, kCorner, kEx.x, kEy.y);
      worst = std::max(worst, std::abs(r.solid_angle - ref) / ref);
    }
    EXPECT_LT(worst, 1e-4) << "points about " << scale << " m from the plane";
  }
  EXPECT_GT(usable, 3 * 4000);  // most of the near and middle points, part of the far ones
}

TEST(SphericalRectangle, FarOrTinyLightsAreNeverGivenAWrongSolidAngle) {
  // Far from the light (and a light 1 cm wide seen from 10 m), the true solid angle falls through the usable
  // threshold. Round-off once made the product's argument slightly negative there, and the wrap to [0, 2 pi)
  // gave 2 pi: usable, and a million times too bright. Whatever is usable must be right, and huge coordinates
  // (a light 10 km from the origin) must not overflow the degree-8 products.
  std::mt19937 rng(17u);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  struct Light {
    V3f corner, ex, ey;
  };
  for (const Light& l : {Light{kCorner, kEx, kEy}, Light{V3f(0, 0, 0), V3f(0.01f, 0, 0), V3f(0, 0.01f, 0)},
                         Light{V3f(1e4f, 2e4f, 0), V3f(0.4f, 0, 0), V3f(0, 0.3f, 0)}}) {
    int usable = 0;
    for (const float scale : {3.0f, 10.0f, 30.0f, 200.0f, 500.0f, 1e4f}) {
      for (int i = 0; i < 20000; ++i) {
        const V3f p = l.corner + V3f(scale * u(rng), scale * u(rng), scale * (0.05f + std::abs(u(rng))));
        const SphericalRectangle r = spherical_rectangle(p, l.corner, l.ex, l.ey);
        if (!r.usable) continue;
        ++usable;
        const double ref = reference_solid_angle(p, l.corner, l.ex.x, l.ey.y);
        ASSERT_NEAR(r.solid_angle, ref, 1e-3 * ref) << "light at " << l.corner << " size " << l.ex.x << ", from " << p;
      }
    }
    EXPECT_GT(usable, 0) << "light at " << l.corner << " size " << l.ex.x;
  }
}

TEST(SphericalRectangle, SamplesAreUniformInSolidAngle) {
  // Over the light, beside it, beside it nearly edge-on (3.6% of the distance to the nearest corner from
  // the plane) and 1 mm over it.
  for (const V3f& p : {V3f(0.05f, 0.02f, 0.3f), V3f(0.9f, -0.4f, 0.15f), V3f(0.5f, 0.05f, 0.012f),
                       V3f(0.0f, 0.5f, 0.013f), V3f(0.05f, 0.02f, 0.001f)}) {
    const SphericalRectangle r = spherical_rectangle(p, kCorner, kEx, kEy);
    ASSERT_TRUE(r.usable) << p;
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

TEST(SphericalRectangle, InverseRecoversTheSamplePoint) {
  std::mt19937 rng(9u);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  // Over, beside, just inside the edge-on limit (3.6%), far; u.x from 0 up (a wrapped sub-rectangle angle
  // once sent u.x near 0 to 1).
  for (const V3f& p : {V3f(0.05f, 0.02f, 0.3f), V3f(0.9f, -0.4f, 0.15f), V3f(0.0f, 0.5f, 0.013f), V3f(0.1f, 0, 3.0f)}) {
    const SphericalRectangle r = spherical_rectangle(p, kCorner, kEx, kEy);
    ASSERT_TRUE(r.usable) << p;
    for (int i = 0; i < 2000; ++i) {
      const Imath::V2f u(i < 100 ? 1e-5f * i : u01(rng), u01(rng));
      const Imath::V2f back = invert_spherical_rectangle(r, sample_spherical_rectangle(r, u));
      ASSERT_NEAR(back.x, u.x, 2e-3f) << p << " u " << u;
      ASSERT_NEAR(back.y, u.y, 2e-3f) << p << " u " << u;
    }
  }
}

TEST(SphericalRectangle, BilinearSamplesFollowTheirDensity) {
  const float w[4] = {0.05f, 1.0f, 0.4f, 2.0f};
  constexpr int kCells = 8, kN = 400000;
  int count[kCells][kCells] = {};
  std::mt19937 rng(4u);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int i = 0; i < kN; ++i) {
    const Imath::V2f x = sample_bilinear(Imath::V2f(u01(rng), u01(rng)), w);
    ASSERT_GE(x.x, 0.0f);
    ASSERT_LT(x.x, 1.0f);
    ASSERT_GE(x.y, 0.0f);
    ASSERT_LT(x.y, 1.0f);
    ++count[int(x.x * kCells)][int(x.y * kCells)];
  }
  double chi2 = 0, total = 0;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      // The bilinear density is exact at a cell's centre for its mean (it is linear in each coordinate).
      const double expected =
          kN * bilinear_pdf(Imath::V2f((i + 0.5f) / kCells, (j + 0.5f) / kCells), w) / (kCells * kCells);
      total += expected;
      chi2 += (count[i][j] - expected) * (count[i][j] - expected) / expected;
    }
  EXPECT_NEAR(total, kN, 1e-3 * kN);  // the pdf integrates to 1
  EXPECT_LT(chi2, 103.4);            // 63 degrees of freedom: the 0.001 quantile
}

// Irradiance at p (normal n, the cosine clamped at 0) from the parallelogram corner + [0,1] ex + [0,1] ey of unit
// radiance, emitting toward +-its normal: a 600 x 600 midpoint rule in double.
double reference_irradiance(const V3f& p, const V3f& n, const V3f& corner, const V3f& ex, const V3f& ey) {
  const Imath::V3d c(corner), a(ex), b(ey), pd(p), nd(n);
  const Imath::V3d ng = a.cross(b).normalized();
  const double cell = a.cross(b).length() / (600.0 * 600.0);
  double e = 0;
  for (int i = 0; i < 600; ++i)
    for (int j = 0; j < 600; ++j) {
      const Imath::V3d q = c + a * ((i + 0.5) / 600) + b * ((j + 0.5) / 600), d = q - pd;
      const double r2 = d.length2(), r = std::sqrt(r2);
      e += std::max(0.0, nd.dot(d) / r) * std::abs(ng.dot(d) / r) / r2 * cell;
    }
  return e;
}

// A 0.4 m x 0.3 m light of unit radiance in the z = 0 plane facing +z, alone in a scene, with its corner and edges
// as RectangleLight reads them (triangles (a, b, c), (a, c, d)).
struct QuadLightScene {
  SceneGeometry g;
  int inst = append_area_light(g, testing::area_light({0, 0, 0}, {0, 0, 1}, {0.4f, 0.3f}, 1.0f));
  EmbreeDevice device;
  TracingScene scene{device, g};
  Environment black;
  LightSet lights{placed(scene, g, inst), {}, black};
  V3f corner, ex, ey;
  QuadLightScene() {
    V3f t0[3], t1[3];
    scene.triangle_vertices(inst, 0, 0.5f, t0);
    scene.triangle_vertices(inst, 1, 0.5f, t1);
    corner = t0[0], ex = t0[1] - t0[0], ey = t1[2] - t0[0];
  }
  static TracingScene& placed(TracingScene& s, const SceneGeometry& g, int inst) {
    s.set_instance_transforms({{g.instances[inst].offset}});
    return s;
  }
};

TEST(SphericalRectangle, CosineWarpGivesTheIrradianceWithLessVariance) {
  // A 0.4 m x 0.3 m light in the z = 0 plane facing +z; receivers over it, beside it and tilted, and one that
  // sees it half below its horizon. With the receiver's normal the sample is warped by the corners' cosines: the
  // mean of L cos / pdf is the irradiance either way, and with the warp its variance is lower.
  QuadLightScene q;
  const LightSet& lights = q.lights;
  const TracingScene& scene = q.scene;
  struct Case {
    V3f p, n;
    double max_variance_ratio;
  };
  // Measured variance ratios: 0.36, 0.83, 0.25.
  for (const Case& c : {Case{V3f(0.3f, 0.1f, 0.15f), V3f(-1, 0, -1).normalized(), 0.5},     // beside it, tilted
                        Case{V3f(0.05f, 0.0f, 0.2f), V3f(0, 0, -1), 0.92},                   // over it
                        Case{V3f(0.0f, 0.0f, 0.25f), V3f(1, 0, -0.2f).normalized(), 0.4}}) {  // half below
    const double e_ref = reference_irradiance(c.p, c.n, q.corner, q.ex, q.ey);
    double mean[2], var[2];
    for (int warp = 0; warp < 2; ++warp) {
      std::mt19937 rng(21u);
      std::uniform_real_distribution<float> u01(0.0f, 1.0f);
      constexpr int kN = 200000;
      double sum = 0, sum2 = 0;
      for (int i = 0; i < kN; ++i) {
        const std::optional<LightSample> ls =
            lights.sample(c.p, Imath::V2f(u01(rng), u01(rng)), 0.5f, warp ? c.n : V3f(0.0f));
        if (!ls) continue;
        const double x = ls->radiance.x * std::max(0.0f, ls->wi.dot(c.n)) / ls->pdf;
        sum += x;
        sum2 += x * x;
        if (warp && i % 50 == 0) {  // the pdf a BSDF ray hitting that point gets for its MIS weight
          const std::optional<Hit> hit = scene.intersect(Ray{c.p, ls->wi, 0.0f, 1e30f, 0.5f});
          if (!hit) continue;
          const SurfacePoint sp = scene.surface_point(hit->instance, hit->prim, hit->u, hit->v, 0.5f);
          const float pdf_hit = lights.pdf_emitter(hit->instance, hit->prim, c.p, sp, 0.5f, false, c.n);
          EXPECT_NEAR(pdf_hit, ls->pdf, 5e-3f * ls->pdf);
        }
      }
      mean[warp] = sum / kN;
      var[warp] = sum2 / kN - mean[warp] * mean[warp];
      EXPECT_NEAR(mean[warp], e_ref, 0.005 * e_ref) << "warp " << warp << " at " << c.p;
    }
    EXPECT_LT(var[1], c.max_variance_ratio * var[0]) << "at " << c.p;
  }
  // Seen wholly below the tangent plane: no sample, and pdf 0.
  EXPECT_FALSE(lights.sample(V3f(0.0f, 0.0f, 0.3f), Imath::V2f(0.5f, 0.5f), 0.5f, V3f(0, 0, 1)));
  {
    SurfacePoint on_light;
    on_light.p = V3f(0.05f, 0.02f, 0.0f);
    on_light.ng = V3f(0, 0, 1);
    EXPECT_EQ(lights.pdf_emitter(q.inst, 0, V3f(0.0f, 0.0f, 0.3f), on_light, 0.5f, false, V3f(0, 0, 1)), 0.0f);
    EXPECT_GT(lights.pdf_emitter(q.inst, 0, V3f(0.0f, 0.0f, 0.3f), on_light, 0.5f, false, V3f(0, 0, -1)), 0.0f);
  }
  EXPECT_TRUE(lights.sample(V3f(0.0f, 0.0f, 0.3f), Imath::V2f(0.5f, 0.5f), 0.5f, V3f(0, 0, -1)));
}

double power_heuristic(double a, double b) { return a * a / (a * a + b * b); }

TEST(SphericalRectangle, WarpedLightSamplesAndBsdfHitsSumToTheIrradianceUnderMis) {
  // Next-event estimation with the warp and cosine-sampled rays that hit the light, weighted by the power
  // heuristic, must sum to the irradiance: the BSDF hit's weight needs the light pdf of the same warp (the
  // receiver's normal in pdf_emitter). With a zero normal there the sum is off by several percent.
  QuadLightScene q;
  const LightSet& lights = q.lights;
  const TracingScene& scene = q.scene;
  for (const auto& [p, n] : {std::pair{V3f(0.3f, 0.1f, 0.15f), V3f(-1, 0, -1).normalized()},
                             std::pair{V3f(0.0f, 0.0f, 0.25f), V3f(1, 0, -0.2f).normalized()}}) {
    const double e_ref = reference_irradiance(p, n, q.corner, q.ex, q.ey);
    V3f t, b;
    orthonormal_basis(n, t, b);
    std::mt19937 rng(8u);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    constexpr int kN = 400000;
    double sum = 0;
    for (int i = 0; i < kN; ++i) {
      if (const std::optional<LightSample> ls = lights.sample(p, Imath::V2f(u01(rng), u01(rng)), 0.5f, n)) {
        const float c = std::max(0.0f, ls->wi.dot(n)), pdf_b = c / kPiF;
        sum += ls->radiance.x * c / ls->pdf * power_heuristic(ls->pdf, pdf_b);
      }
      const V3f l = cosine_local(Imath::V2f(u01(rng), u01(rng)));
      const V3f wi = (l.x * t + l.y * b + l.z * n).normalized();
      const std::optional<Hit> hit = scene.intersect(Ray{p, wi, 0.0f, 1e30f, 0.5f});
      if (!hit) continue;
      const SurfacePoint sp = scene.surface_point(hit->instance, hit->prim, hit->u, hit->v, 0.5f);
      const float pdf_b = std::max(0.0f, wi.dot(n)) / kPiF;
      const float pdf_l = lights.pdf_emitter(hit->instance, hit->prim, p, sp, 0.5f, false, n);
      sum += lights.emitted(hit->instance, sp, -wi).x * kPi * power_heuristic(pdf_b, pdf_l);  // L cos / pdf_b
    }
    EXPECT_NEAR(sum / kN, e_ref, 0.004 * e_ref) << "at " << p;
  }
}

}  // namespace
}  // namespace gt::render
