// Motion-vector AOV (issue 14): the screen-space motion of the surface point seen through a pixel, to
// the previous and next frame, exact from the skeleton and the camera. Checked on the counting scene
// while the hand moves: following a pixel's "next" vector lands on the same bone in the next frame, and
// that pixel's "previous" vector leads back to where it came from (within 0.5 px).
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "pipeline/skin_pose.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace gt::pipeline {
namespace {

render::FrameBuffers render_with_motion(const Scene& scene, const render::SceneGeometry& geometry, int frame, int w,
                                        int h, const SkinnedHand* skinned = nullptr) {
  render::RenderParts parts = scene.render;
  parts.settings.width = w;
  parts.settings.height = h;
  parts.settings.spp = 4;  // the bone-id AOV comes from the sample nearest the pixel centre
  parts.settings.motion_vectors = true;
  render::Renderer r(geometry, parts);
  if (skinned)
    for (const SkinnedHand::Deformed& d : skinned->pose(scene, parts.settings, frame))
      r.set_deformed_vertices(d.instance, d.positions, d.normals);
  r.set_instance_transforms(instance_transforms(scene, geometry, parts.settings, frame));
  if (skinned) skinned->set_neighbour_vertices(r, scene, parts.settings, frame, scene.sequence.frame_count());
  render::RenderSettings still = parts.settings;
  still.shutter = 0;
  const auto at = [&](int g) {
    std::vector<Imath::M44d> one;
    for (const auto& steps : instance_transforms(scene, geometry, still, g)) one.push_back(steps[0]);
    return one;
  };
  r.set_neighbour_transforms(at(frame - 1), at(frame), at(frame + 1));
  render::FrameBuffers fb;
  r.render(frame, fb);
  return fb;
}

// Follows each moving hand pixel's "next" vector into frame + 1 and back by that pixel's "previous" one.
void check_round_trip(const Scene& scene, const render::SceneGeometry& geometry, int kFrame,
                      const SkinnedHand* skinned) {
  constexpr int kW = 640, kH = 360;
  const render::FrameBuffers a = render_with_motion(scene, geometry, kFrame, kW, kH, skinned);
  const render::FrameBuffers b = render_with_motion(scene, geometry, kFrame + 1, kW, kH, skinned);
  ASSERT_EQ(a.motion.size(), 4u * kW * kH);
  int hand = 0, moving = 0, smooth_moving = 0, same_bone = 0, round_trip_ok = 0, background_nonzero = 0;
  double max_motion = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const size_t p = static_cast<size_t>(y) * kW + x;
      const float* m = &a.motion[4 * p];
      if (a.bone_id[p] == 0) {
        // Background and the static backdrop do not move (away from the hand's outline, where the
        // bone-id AOV's sample and the pixel-centre ray may see different things).
        bool interior = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = std::clamp(x + dx, 0, kW - 1), yy = std::clamp(y + dy, 0, kH - 1);
            interior &= a.bone_id[static_cast<size_t>(yy) * kW + xx] == 0;
          }
        if (interior) background_nonzero += m[0] != 0 || m[1] != 0 || m[2] != 0 || m[3] != 0;
        continue;
      }
      ++hand;
      const double len = std::hypot(m[2], m[3]);
      max_motion = std::max(max_motion, len);
      if (len < 0.5) continue;
      ++moving;
      // Where the finger turns toward the camera (fist -> one) the motion field changes by pixels per
      // pixel and the next frame sees another point of the bone: compare only where the field is
      // locally smooth (the 4 neighbours' next vectors within 0.25 px of this one's).
      bool smooth = x > 0 && y > 0 && x < kW - 1 && y < kH - 1;
      for (const auto& [dx, dy] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        if (!smooth) break;
        const float* n = &a.motion[4 * ((y + dy) * kW + (x + dx))];
        smooth = std::hypot(n[2] - m[2], n[3] - m[3]) <= 0.25;
      }
      if (!smooth) continue;
      ++smooth_moving;
      const double qx = x + 0.5 + m[2], qy = y + 0.5 + m[3];
      const int ix = static_cast<int>(std::floor(qx)), iy = static_cast<int>(std::floor(qy));
      if (ix < 0 || iy < 0 || ix >= kW || iy >= kH) continue;
      const size_t q = static_cast<size_t>(iy) * kW + ix;
      if (b.bone_id[q] != a.bone_id[p]) continue;  // occluded in the next frame, or an edge pixel
      ++same_bone;
      // Back from the pixel centre we landed in, corrected by where in that pixel q fell.
      const double bx = ix + 0.5 + b.motion[4 * q + 0] - (ix + 0.5 - qx);
      const double by = iy + 0.5 + b.motion[4 * q + 1] - (iy + 0.5 - qy);
      const double err = std::hypot(bx - (x + 0.5), by - (y + 0.5));
      round_trip_ok += err <= 0.5;
    }
  std::printf("hand pixels %d, moving %d (max %.2f px), smooth %d, same bone next frame %d, round trip <= 0.5 px %d\n",
              hand, moving, max_motion, smooth_moving, same_bone, round_trip_ok);
  EXPECT_EQ(background_nonzero, 0);
  ASSERT_GT(moving, 100);  // the finger really moves at this frame
  EXPECT_GT(max_motion, 1.0);
  ASSERT_GT(smooth_moving, 30);
  // Not all land on the same bone id: the id AOV is one of 4 jittered samples' and fingers occlude
  // each other as they move (measured 124 of 156).
  EXPECT_GE(same_bone, 0.7 * smooth_moving);
  EXPECT_GE(round_trip_ok, 0.95 * same_bone);
}

TEST(MotionVectors, FollowTheSurfaceToTheNextFrameAndBack) {
  const auto scene = load_scene(std::string(GT_SOURCE_DIR) + "/scenes/counting.json");
  const render::SceneGeometry geometry = scene_geometry(*scene);
  check_round_trip(*scene, geometry, 10, nullptr);  // frames 5-16: fist -> one, the index finger rises
}

// A skinned hand (issue 13): the vectors come from the skinned vertices of the neighbouring frames, not
// from the (identity) instance transform of the deforming mesh, which would give zero everywhere.
TEST(MotionVectors, SkinnedHandFollowsItsSkinnedVertices) {
  const auto scene = load_scene(std::string(GT_SOURCE_DIR) + "/scenes/skin-counting.json");
  const render::SceneGeometry geometry = scene_geometry(*scene);
  const SkinnedHand skinned(*scene, geometry);
  ASSERT_FALSE(skinned.empty());
  check_round_trip(*scene, geometry, 10, &skinned);
}

TEST(MotionVectors, OffByDefault) {
  const auto scene = load_scene(std::string(GT_SOURCE_DIR) + "/scenes/counting.json");
  const render::SceneGeometry geometry = scene_geometry(*scene);
  render::RenderParts parts = scene->render;
  parts.settings.width = 32;
  parts.settings.height = 18;
  parts.settings.spp = 1;
  render::Renderer r(geometry, parts);
  r.set_instance_transforms(instance_transforms(*scene, geometry, parts.settings, 10));
  render::FrameBuffers fb;
  r.render(10, fb);
  EXPECT_TRUE(fb.motion.empty());
  EXPECT_FALSE(fb.has_halves());
}

}  // namespace
}  // namespace gt::pipeline
