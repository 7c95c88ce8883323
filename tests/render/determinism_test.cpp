// Output depends only on (seed, frame, pixel, sample, dimension): bit-identical FrameBuffers for 1 vs 2
// threads and for a frame rendered alone vs after other frames (docs/architecture.md, determinism).
#include "render/renderer.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

namespace gt::render {
namespace {

using namespace testing;

Imath::M44d moved(double x) {
  Imath::M44d m;
  m.setTranslation(Imath::V3d(x, 0.09, 0));
  return m;
}

SceneGeometry scene() {
  SceneGeometry g;
  add_object(g, make_sphere(0.05f, 16, 32), diffuse(0.7f, 0.3f), moved(0), 5);
  add_object(g, make_box(0.03f), diffuse(0.5f, 0.8f), moved(0.06), -1);
  return g;
}

RenderParts parts(int threads) {
  RenderParts p = basic_parts(40, 24, 8);
  p.lights.use_studio_rig = true;
  p.settings.threads = threads;
  p.settings.shutter = 0.5;
  p.settings.tile_size = 8;
  p.camera.f_stop = 2.8;
  return p;
}

std::vector<std::vector<Imath::M44d>> frame_transforms(int frame) {
  return {{moved(-0.01 * frame), moved(-0.01 * frame + 0.02)}, {moved(0.06)}};
}

void expect_identical(const FrameBuffers& a, const FrameBuffers& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(0, std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(a.albedo.data(), b.albedo.data(), a.albedo.size() * sizeof(float)));
  EXPECT_EQ(a.bone_id, b.bone_id);
}

TEST(Determinism, ThreadCountDoesNotChangeOutput) {
  const SceneGeometry g = scene();
  FrameBuffers fb1, fb2;
  Renderer r1(g, parts(1)), r2(g, parts(2));
  r1.set_instance_transforms(frame_transforms(1));
  r2.set_instance_transforms(frame_transforms(1));
  r1.render(1, fb1);
  r2.render(1, fb2);
  expect_identical(fb1, fb2);
  // The image is not trivially constant, and the bone id AOV names joint 5 (id 6) somewhere.
  float lo = 1e9f, hi = -1e9f;
  for (size_t i = 0; i < fb1.rgba.size(); i += 4) lo = std::min(lo, fb1.rgba[i]), hi = std::max(hi, fb1.rgba[i]);
  EXPECT_LT(lo + 0.01f, hi);
  EXPECT_NE(std::find(fb1.bone_id.begin(), fb1.bone_id.end(), 6u), fb1.bone_id.end());
}

TEST(Determinism, FrameRenderedAloneMatchesSequence) {
  const SceneGeometry g = scene();
  Renderer seq(g, parts(2));
  FrameBuffers fb_seq, fb_alone, fb_prev;
  for (int f = 1; f <= 3; ++f) {
    seq.set_instance_transforms(frame_transforms(f));
    if (f == 2)
      seq.render(f, fb_prev);
    else
      seq.render(f, fb_seq);
  }
  Renderer alone(g, parts(2));
  alone.set_instance_transforms(frame_transforms(3));
  alone.render(3, fb_alone);
  expect_identical(fb_seq, fb_alone);
  // Different frames differ (the seed includes the frame number, the object moved).
  EXPECT_NE(0, std::memcmp(fb_prev.rgba.data(), fb_seq.rgba.data(), fb_seq.rgba.size() * sizeof(float)));
}

}  // namespace
}  // namespace gt::render
