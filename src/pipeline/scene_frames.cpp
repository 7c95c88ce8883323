// Frame poses, gestures and cameras of sequences and data sets (pipeline/scene_frames.h).
#include "pipeline/scene_frames.h"

#include "render/camera_projection.h"

#include <algorithm>
#include <limits>

namespace gt::pipeline {

int randomize_frame(const Scene& scene, int frame) {
  return scene.randomize && !scene.randomize->per_frame ? 0 : frame;
}

namespace {

HandPose frame_pose(const Scene& scene, int frame, double dt) {
  HandPose pose;
  if (scene.dataset) {
    const DatasetFrame d = dataset_frame(*scene.dataset, frame);
    const auto& g = scene.library.gestures();
    // A moving frame's shutter covers dt / minor_frames of its transition; a held frame holds still.
    const double p = d.held ? 1.0 : std::clamp(d.progress + dt / scene.dataset->minor_frames, 0.0, 1.0);
    pose = motion::interpolate(g[d.from].pose, g[d.to].pose, p);
  } else {
    pose = scene.sequence.pose(frame + dt);
  }
  return pose;
}

// The joints with the frame's segment lengths ("randomize.proportions"): the skeleton solved with scaled rest
// translations, and each joint frame scaled by its bone's factor about the joint, so the rigid bone mesh
// hung under it spans exactly to its (moved) child joint.
BonePose proportioned_bones(const Scene& scene, int frame, double dt) {
  if (!scene.randomize || !scene.randomize->proportions) return scene.hand.skeleton.solve(frame_pose(scene, frame, dt));
  const std::array<double, kJointCount> f = segment_factors(*scene.randomize, randomize_frame(scene, frame));
  const Skeleton skeleton(scaled_rest(scene.hand.skeleton.rest(), f));
  BonePose bones = skeleton.solve(frame_pose(scene, frame, dt));
  for (int j = 0; j < kJointCount; ++j) {
    const double k = bone_mesh_factor(f, j);
    Imath::M44d s;
    s.setScale(Imath::V3d(k, k, k));
    bones.world[j] = s * bones.world[j];
  }
  return bones;
}

}  // namespace

BonePose scene_bones(const Scene& scene, int frame, double dt) {
  BonePose bones = proportioned_bones(scene, frame, dt);
  if (scene.randomize && (scene.randomize->hand_scale || scene.randomize->wrist_deg)) {
    // About the wrist of the unrandomised pose at the frame time, so the shutter's steps share one pivot.
    const Imath::V3d wrist =
        dt == 0 ? bones.position[kWrist] : scene.hand.skeleton.solve(frame_pose(scene, frame, 0)).position[kWrist];
    const Imath::M44d t = randomized_hand(*scene.randomize, wrist, randomize_frame(scene, frame));
    for (int j = 0; j < kJointCount; ++j) {
      bones.world[j] = bones.world[j] * t;
      bones.position[j] = bones.position[j] * t;
    }
  }
  return bones;
}

FrameGesture scene_gesture(const Scene& scene, int frame) {
  FrameGesture g;
  if (scene.dataset) {
    const DatasetFrame d = dataset_frame(*scene.dataset, frame);
    g.from = d.from;
    g.to = d.to;
    g.progress = d.progress;
    g.held = d.held;
    return g;
  }
  const motion::FrameState st = scene.sequence.state(frame);
  g.from = st.from_gesture;
  g.to = st.to_gesture;
  g.held = st.holding() || st.from_gesture == st.to_gesture;
  g.progress = st.holding() ? 1.0 : static_cast<double>(st.k) / st.s;
  return g;
}

render::CameraDesc scene_camera(const Scene& scene, int frame) {
  if (!camera_varies(scene)) return scene.render.camera;
  return randomized_camera(*scene.randomize, scene.render.camera, randomize_frame(scene, frame));
}

bool camera_varies(const Scene& scene) { return scene.randomize && scene.randomize->camera; }

render::FilmWindow crop_window(const Scene& scene, int frame, const render::CameraDesc& camera, int width, int height) {
  const render::Camera cam(camera, width, height);
  const render::Intrinsics k = render::intrinsics(cam, width, height);
  const Imath::M44d w2c = render::world_to_cv_camera(cam);
  const BonePose pose = scene_bones(scene, frame);
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (int j = 0; j < kJointCount; ++j) {
    const render::Projection p = render::project(k, w2c, pose.position[j]);
    if (!p.in_front) continue;
    u0 = std::min(u0, p.u);
    v0 = std::min(v0, p.v);
    u1 = std::max(u1, p.u);
    v1 = std::max(v1, p.v);
  }
  render::FilmWindow w;
  w.full_width = width;
  w.full_height = height;
  if (!(u1 >= u0)) {
    w.size = std::min(width, height);
    w.x0 = 0.5 * (width - w.size);
    w.y0 = 0.5 * (height - w.size);
    return w;
  }
  w.size = std::max(8.0, std::max(u1 - u0, v1 - v0) * (1 + 2 * scene.output.crop.margin));
  w.x0 = 0.5 * (u0 + u1) - 0.5 * w.size;
  w.y0 = 0.5 * (v0 + v1) - 0.5 * w.size;
  return w;
}

}  // namespace gt::pipeline
