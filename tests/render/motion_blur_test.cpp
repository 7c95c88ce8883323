// Instance motion blur: a box moving across the shutter smears into partial coverage along its path;
// a static box does not change when it is given several identical motion steps.
#include "render/renderer.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

namespace gt::render {
namespace {

using namespace testing;

Imath::M44d at(double x) {
  Imath::M44d m;
  m.setTranslation(Imath::V3d(x, 0, 0));
  return m;
}

RenderParts parts() {
  RenderParts p = basic_parts(64, 16, 64);
  set_constant_environment(p, 0.2f);
  p.settings.transparent = true;
  p.settings.shutter = 1.0;
  p.settings.max_depth = 1;
  p.camera.position = {0, 0, 2};
  p.camera.look_at = {0, 0, 0};
  p.camera.fov_deg = 10;  // 0.35 m tall, 1.4 m wide view at the box
  return p;
}

float alpha_at(const FrameBuffers& fb, int x, int y) { return fb.rgba[4 * (y * fb.width + x) + 3]; }

TEST(MotionBlur, MovingInstanceSmears) {
  SceneGeometry g;
  add_object(g, make_box(0.05f), diffuse(0.8f));
  Renderer r(g, parts());
  r.set_instance_transforms({{at(-0.3), at(0.3)}});
  FrameBuffers fb;
  r.render(0, fb);
  // Pixels between x = -0.25 and 0.25 m see the 0.1 m box for about 1/6 of the shutter.
  int partial = 0;
  for (int x = 20; x < 44; ++x) {
    const float a = alpha_at(fb, x, 8);
    EXPECT_GT(a, 0.05f) << x;
    EXPECT_LT(a, 0.4f) << x;
    partial += a > 0.05f && a < 0.4f;
  }
  EXPECT_EQ(partial, 24);

  // Without motion the same box covers only the centre pixels fully.
  Renderer still(g, parts());
  still.set_instance_transforms({{at(0.0)}});
  still.render(0, fb);
  EXPECT_FLOAT_EQ(alpha_at(fb, 32, 8), 1.0f);
  EXPECT_FLOAT_EQ(alpha_at(fb, 22, 8), 0.0f);
}

TEST(MotionBlur, StaticInstanceIgnoresStepCount) {
  SceneGeometry g;
  add_object(g, make_box(0.05f), diffuse(0.8f));
  Renderer one(g, parts()), many(g, parts());
  one.set_instance_transforms({{at(0.02)}});
  many.set_instance_transforms({{at(0.02), at(0.02), at(0.02), at(0.02), at(0.02)}});
  FrameBuffers a, b;
  one.render(0, a);
  many.render(0, b);
  double max_diff = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) max_diff = std::max(max_diff, double(std::abs(a.rgba[i] - b.rgba[i])));
  EXPECT_LT(max_diff, 1e-4);
}

}  // namespace
}  // namespace gt::render
