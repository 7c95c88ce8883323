// The Embree instance level reproduces the transforms it is given (quaternion decomposition round trip)
// and surface points come back in world space with transformed normals.
#include "render/embree_scene.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <Imath/ImathEuler.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

namespace gt::render {
namespace {

Imath::M44d sample_transform(double angle, double scale) {
  Imath::M44d m;
  m.setEulerAngles(Imath::V3d(0.3 + angle, -1.1, 2.0 - angle));
  Imath::M44d s;
  s.setScale(Imath::V3d(scale, scale, scale));
  Imath::M44d t;
  t.setTranslation(Imath::V3d(0.1, -0.2, 0.3));
  return s * m * t;  // row vectors: scale, then rotate, then translate
}

TEST(EmbreeScene, DecompositionRoundTripsThroughEmbree) {
  EmbreeDevice device;
  SceneGeometry g;
  testing::add_object(g, testing::make_box(1.0f), testing::diffuse(0.5f));
  TracingScene scene(device, g);
  for (double angle : {0.0, 0.7, 2.9}) {
    const Imath::M44d M = sample_transform(angle, 0.5 + angle);
    scene.set_instance_transforms({{M}});
    const Affine3f a = scene.instance_transform(0, 0.5f);
    const Affine3f expect = Affine3f::from_row_vector(M);
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(a.m[k], expect.m[k], 2e-5f * (1 + std::abs(expect.m[k]))) << k;
  }
  // Two steps: the ends are reproduced and the middle is a rotation (lengths kept).
  const Imath::M44d A = sample_transform(0.0, 1.0), B = sample_transform(1.5, 1.0);
  scene.set_instance_transforms({{A, B}});
  const Affine3f a0 = scene.instance_transform(0, 0.0f), a1 = scene.instance_transform(0, 1.0f);
  const Affine3f e0 = Affine3f::from_row_vector(A), e1 = Affine3f::from_row_vector(B);
  for (int k = 0; k < 12; ++k) {
    EXPECT_NEAR(a0.m[k], e0.m[k], 1e-5f);
    EXPECT_NEAR(a1.m[k], e1.m[k], 1e-5f);
  }
  const Affine3f mid = scene.instance_transform(0, 0.5f);
  EXPECT_NEAR(mid.vector({1, 0, 0}).length(), 1.0f, 1e-5f);
}

TEST(EmbreeScene, SurfacePointIsWorldSpace) {
  EmbreeDevice device;
  SceneGeometry g;
  testing::add_object(g, testing::make_floor(1.0f), testing::diffuse(0.5f));
  TracingScene scene(device, g);
  Imath::M44d rot;
  rot.setAxisAngle(Imath::V3d(1, 0, 0), M_PI / 2);  // +y normal -> +z
  Imath::M44d t;
  t.setTranslation(Imath::V3d(0, 0, -2));
  Imath::M44d s;
  s.setScale(Imath::V3d(2, 1, 1));
  scene.set_instance_transforms({{s * rot * t}});
  const SurfacePoint sp = scene.surface_point(0, 0, 0.25f, 0.25f, 0.5f);
  EXPECT_NEAR(sp.p.z, -2.0f, 1e-5f);
  EXPECT_NEAR(sp.ng.z, 1.0f, 1e-5f);
  EXPECT_NEAR(sp.n.z, 1.0f, 1e-5f);
  EXPECT_NEAR(sp.area_scale, 2.0f, 1e-5f);

  // A ray down -z hits it, and the hit's instance id is the instance index.
  RTCRayHit rh{};
  rh.ray.org_x = 0.1f;
  rh.ray.org_y = 0.1f;
  rh.ray.org_z = 0;
  rh.ray.dir_z = -1;
  rh.ray.tfar = 10;
  rh.ray.mask = ~0u;
  rh.ray.time = 0.5f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(scene.top(), &ctx, &rh);
  ASSERT_NE(rh.hit.geomID, RTC_INVALID_GEOMETRY_ID);
  EXPECT_EQ(TracingScene::hit_instance(rh.hit), 0);
  EXPECT_NEAR(rh.ray.tfar, 2.0f, 1e-5f);
}

TEST(EmbreeScene, RejectsWrongInstanceCount) {
  EmbreeDevice device;
  SceneGeometry g;
  testing::add_object(g, testing::make_box(1.0f), testing::diffuse(0.5f));
  TracingScene scene(device, g);
  EXPECT_THROW(scene.set_instance_transforms({}), std::invalid_argument);
  EXPECT_THROW(scene.set_instance_transforms({{}}), std::invalid_argument);
}

// occluded_many (Embree's packets of every width the machine traces natively, and single rays) answers as
// occluded() ray by ray, for any count (a partial last packet too), finite and infinite tfar, and times over the
// shutter of a moving instance: rays from points over a floor toward a sphere that moves across them, about half of
// them blocked.
TEST(EmbreeScene, OccludedManyAnswersAsOccludedRayByRay) {
  EmbreeDevice device;
  SceneGeometry g;
  testing::add_object(g, testing::make_floor(4.0f), testing::diffuse(0.5f));
  testing::add_object(g, testing::make_sphere(0.45f), testing::diffuse(0.5f));
  TracingScene scene(device, g);
  scene.set_instance_transforms({{Imath::M44d()}, {testing::translate(-0.3, 0.6, 0), testing::translate(0.3, 0.6, 0)}});
  const int native = scene.packet_width();
  std::printf("native packet width %d\n", native);
  EXPECT_THROW(scene.set_packet_width(4), std::invalid_argument);
  for (int width : {1, 8, 16}) {
    if (width > native) continue;
    scene.set_packet_width(width);
    uint32_t state = 12345u;
    const auto uniform = [&state] {
      state = state * 1664525u + 1013904223u;
      return static_cast<float>(state >> 8) / 16777216.0f;
    };
    int blocked_count = 0, total = 0;
    for (int n : {1, 2, 7, 8, 9, 15, 16, 17, 37}) {
      std::vector<Ray> rays(static_cast<size_t>(n));
      const float ox = uniform() - 0.5f, oz = uniform() - 0.5f;
      for (Ray& r : rays) {
        r.org = Imath::V3f(ox, 0.01f, oz);
        const float dx = 1.6f * uniform() - 0.8f, dy = 0.4f + uniform(), dz = 1.6f * uniform() - 0.8f;
        r.dir = Imath::V3f(dx, dy, dz).normalized();
        const bool finite = uniform() < 0.3f;
        r.tfar = finite ? 0.2f + uniform() : std::numeric_limits<float>::infinity();
        r.time = uniform();
      }
      std::unique_ptr<bool[]> many(new bool[static_cast<size_t>(n)]);
      scene.occluded_many(rays.data(), n, many.get());
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(many[i], scene.occluded(rays[static_cast<size_t>(i)]))
            << "width " << width << " n " << n << " ray " << i;
        blocked_count += many[i];
        ++total;
      }
    }
    EXPECT_GT(blocked_count, total / 5) << "width " << width;
    EXPECT_LT(blocked_count, total * 4 / 5) << "width " << width;
  }
}

}  // namespace
}  // namespace gt::render
