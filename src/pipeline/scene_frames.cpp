// Frame poses, gestures and cameras of sequences and data sets (pipeline/scene_frames.h).
#include "pipeline/scene_frames.h"

#include <algorithm>

namespace gt::pipeline {

namespace {
int draw_frame(const Scene& scene, int frame) { return scene.randomize && !scene.randomize->per_frame ? 0 : frame; }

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

}  // namespace

BonePose scene_bones(const Scene& scene, int frame, double dt) {
  BonePose bones = scene.hand.skeleton.solve(frame_pose(scene, frame, dt));
  if (scene.randomize && (scene.randomize->hand_scale || scene.randomize->wrist_deg)) {
    // About the wrist of the unrandomised pose at the frame time, so the shutter's steps share one pivot.
    const Imath::V3d wrist =
        dt == 0 ? bones.position[kWrist] : scene.hand.skeleton.solve(frame_pose(scene, frame, 0)).position[kWrist];
    const Imath::M44d t = randomized_hand(*scene.randomize, wrist, draw_frame(scene, frame));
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
  return randomized_camera(*scene.randomize, scene.render.camera, draw_frame(scene, frame));
}

bool camera_varies(const Scene& scene) { return scene.randomize && scene.randomize->camera; }

}  // namespace gt::pipeline
