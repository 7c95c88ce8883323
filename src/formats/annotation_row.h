// One rendered frame's ground truth (docs/training-data.md): what pipeline/annotations computes and
// formats/annotation_sidecar stores per frame and merges into the folder's COCO JSON and wide keypoint CSV.
// Pixel coordinates are continuous, top-left pixel centre at (0.5, 0.5) (COCO); camera space is the
// computer-vision one (x right, y down, z forward), metres; world space is the scene's (+Y up), metres.
#pragma once

#include "hand/joints.h"

#include <Imath/ImathVec.h>

#include <array>
#include <optional>
#include <string>

namespace gt::formats {

enum class KeypointVisibility { kOutside, kOccluded, kVisible };
const char* visibility_name(KeypointVisibility v);  // "outside", "occluded", "visible"

struct Keypoint {
  double u = 0, v = 0;  // pixels (0, 0 when behind the camera)
  KeypointVisibility visibility = KeypointVisibility::kOutside;
  Imath::V3d camera{0, 0, 0}, world{0, 0, 0};
  bool operator==(const Keypoint&) const = default;
};

struct BoxPx {
  double x = 0, y = 0, w = 0, h = 0;  // COCO [x, y, w, h] in continuous pixel coordinates
  bool operator==(const BoxPx&) const = default;
};

struct AnnotationRow {
  int frame = 0;
  std::string file;  // frame file name relative to the folder
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;     // K, pixels
  double world_to_camera[3][4] = {};         // [R | t], column vectors: X_cam = R X_world + t
  std::array<Keypoint, kJointCount> joints;  // WebXR order (the 21 landmarks are landmark_joint(i))
  std::optional<BoxPx> mask_box;             // pixels whose bone id is a hand joint; none if no pixel
  int mask_pixels = 0;
  std::optional<BoxPx> keypoint_box;  // keypoints inside the image (visible or occluded)
  std::string handedness;             // the subject's own hand from the posed geometry: "left" / "right"
  std::string from, to;               // gesture names (equal while held)
  double progress = 1;                // through the transition, 0..1 (1 while held)
  bool held = true;
  std::string decoded_label;
  bool operator==(const AnnotationRow&) const;
};

}  // namespace gt::formats
