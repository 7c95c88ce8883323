// Per-frame ground truth (pipeline/annotations.h).
#include "pipeline/annotations.h"

#include "pipeline/scene_frames.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::pipeline {

bool touches_joint(int joint, int hit_joint) {
  if (hit_joint < 0) return false;
  if (hit_joint == joint || hit_joint == joint_parent(joint)) return true;
  return joint == kWrist && joint_parent(hit_joint) == kWrist;  // the metacarpals start at the wrist
}

formats::KeypointVisibility joint_visibility(const render::Renderer& renderer, const Imath::V3d& camera_position,
                                             int joint, const Imath::V3d& world, const render::Projection& p, int width,
                                             int height) {
  using V = formats::KeypointVisibility;
  if (!p.in_front || !(p.u >= 0 && p.u <= width && p.v >= 0 && p.v <= height)) return V::kOutside;
  const Imath::V3d to = world - camera_position;
  const double dist = to.length();
  const Imath::V3d dir = to / dist;
  const auto hit =
      renderer.first_hit(Imath::V3f(camera_position), Imath::V3f(dir), std::numeric_limits<float>::infinity());
  if (!hit || hit->t >= dist) return V::kVisible;  // nothing in front of the joint centre
  if (!touches_joint(joint, hit->joint)) return V::kOccluded;
  const Imath::V3d at = camera_position + dir * static_cast<double>(hit->t);
  return (at - world).length() <= kJointSurfaceRadiusM ? V::kVisible : V::kOccluded;
}

std::string handedness(const BonePose& pose) {
  const Imath::V3d radial = pose.position[landmark_joint(5)] - pose.position[landmark_joint(17)];
  const Imath::V3d distal = pose.position[landmark_joint(9)] - pose.position[kWrist];
  const Imath::M44d& w = pose.world[kWrist];
  const Imath::V3d palmar(-w[1][0], -w[1][1], -w[1][2]);  // row vectors: row 1 is the local +Y in world
  return radial.cross(distal).dot(palmar) > 0 ? "right" : "left";
}

formats::AnnotationRow annotate_frame(const Scene& scene, const render::Renderer& renderer, int frame,
                                      const std::string& file, const FrameLabel& label,
                                      const render::FrameBuffers& fb) {
  formats::AnnotationRow row;
  row.frame = frame;
  row.file = file;
  row.width = fb.width;
  row.height = fb.height;
  const render::Camera& cam = renderer.camera();
  const render::Intrinsics k = render::intrinsics(cam, fb.width, fb.height);
  const Imath::M44d w2c = render::world_to_cv_camera(cam);
  row.fx = k.fx;
  row.fy = k.fy;
  row.cx = k.cx;
  row.cy = k.cy;
  for (int i = 0; i < 3; ++i) {  // row-vector M: X_cam[i] = sum_j X_world[j] M[j][i] + M[3][i]
    for (int j = 0; j < 3; ++j) row.world_to_camera[i][j] = w2c[j][i];
    row.world_to_camera[i][3] = w2c[3][i];
  }
  const BonePose pose = scene_bones(scene, frame);
  const Imath::V3d eye(cam.position());
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (int j = 0; j < kJointCount; ++j) {
    formats::Keypoint& kp = row.joints[j];
    kp.world = pose.position[j];
    const render::Projection p = render::project(k, w2c, kp.world);
    kp.camera = p.camera;
    if (p.in_front) {
      kp.u = p.u;
      kp.v = p.v;
    }
    kp.visibility = joint_visibility(renderer, eye, j, kp.world, p, fb.width, fb.height);
    if (kp.visibility != formats::KeypointVisibility::kOutside) {
      u0 = std::min(u0, kp.u);
      v0 = std::min(v0, kp.v);
      u1 = std::max(u1, kp.u);
      v1 = std::max(v1, kp.v);
    }
  }
  if (u1 >= u0) row.keypoint_box = formats::BoxPx{u0, v0, u1 - u0, v1 - v0};

  int x0 = fb.width, y0 = fb.height, x1 = -1, y1 = -1;
  for (int y = 0; y < fb.height; ++y)
    for (int x = 0; x < fb.width; ++x)
      if (fb.bone_id[static_cast<size_t>(y) * fb.width + x] != 0) {
        ++row.mask_pixels;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
  if (x1 >= 0) row.mask_box = formats::BoxPx{double(x0), double(y0), double(x1 - x0 + 1), double(y1 - y0 + 1)};

  row.handedness = handedness(pose);
  const FrameGesture st = scene_gesture(scene, frame);
  const auto& g = scene.library.gestures();
  row.from = g[st.from].name;
  row.to = g[st.to].name;
  row.held = st.held;
  row.progress = st.progress;
  row.decoded_label = label.label;
  return row;
}

}  // namespace gt::pipeline
