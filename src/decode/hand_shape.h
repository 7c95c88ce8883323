// Angles from positions only (paper sections 2 and 4): from 21 landmarks, each finger's three flexion
// angles (paper joints A, B, C) and its spread (paper R), plus the whole-finger features real trackers need
// (docs/reference/hand-kinematics.md section 9): curl sums, spread between neighbouring fingers, thumb-index pinch.
// Everything is measured in a palm frame built from the wrist and knuckles, so it does not depend on the
// hand's position, rotation, size or side (left hands are mirrored into right hands first).
#pragma once

#include "decode/finger_states.h"
#include "decode/landmarks.h"
#include "decode/landmark_order.h"

#include <Imath/ImathVec.h>

#include <array>
#include <optional>

namespace gt::decode {

// The palm frame: origin the wrist, +y towards the middle knuckle, +x radial (towards the index knuckle),
// +z palmar; unit = the mean wrist-to-knuckle distance of the four fingers.
struct PalmFrame {
  Imath::V3d origin{0, 0, 0};
  Imath::V3d radial{1, 0, 0}, distal{0, 1, 0}, palmar{0, 0, 1};
  double size = 1.0;      // same units as the landmarks
  bool mirrored = false;  // the landmarks were a left hand (or a mirrored right hand)
  bool valid = false;     // false when the knuckles are degenerate (coincident or collinear)
};

// Landmarks -> palm frame. Handedness: a right hand's thumb and curled fingers lie on the palmar side of
// radial x distal; when they lie on the other side the hand is mirrored (PalmFrame::mirrored).
PalmFrame palm_frame(const Landmarks& points);

// Landmarks expressed in the palm frame (palm units, mirrored to a right hand when needed).
Landmarks to_palm_frame(const Landmarks& points, const PalmFrame& frame);

struct FingerShape {
  std::array<double, 3> flex{0, 0, 0};  // radians, + towards the palm: finger MCP/PIP/DIP, thumb CMC/MCP/IP
  double spread = 0;                    // radians, + radial, at the base joint (paper R)
  double curl = 0;                      // radians: fingers A+B+C; thumb B+C (its CMC reads unreliably)
};

struct HandShape {
  std::array<FingerShape, kFingers> fingers;
  // gap[f]: angle in the palm plane from finger f+1's proximal phalanx to finger f's, + when finger f is
  // radial of f+1 (index-middle, middle-ring, ring-pinky); gap[0] is the thumb (MCP -> tip) against the
  // index metacarpal ray (wrist -> index knuckle); gap[4] is unused (0).
  std::array<double, kFingers> gap{0, 0, 0, 0, 0};
  double pinch = 0;  // thumb tip to index tip distance, palm units
  PalmFrame frame;
  // Whole-finger and thumb states (finger_states.h). planar: the input had no depth (every z exactly 0, e.g.
  // 2-D keypoints); the 3-D angles above are then meaningless and only the states are read.
  StateReading states;
  bool planar = false;
  bool angles = false;  // the per-joint angles, curl and gap were read (ShapeDetail Full or Angles)
  // Each digit's pointing direction (base knuckle -> tip; thumb MCP -> tip) in input coordinates, unit, and
  // the input's up direction if known (for orientation conditions; none = orientation-free).
  std::array<Imath::V3d, kFingers> direction{};
  std::optional<Imath::V3d> up;
  bool valid = false;
};

// True when the landmarks have no depth: every z is exactly 0 (2-D keypoint files, or 63 columns with z = 0).
bool is_planar(const Landmarks& points);

// How much of a HandShape to read. Full: everything. Angles: the per-joint angles, curl, gap and pinch, no
// states (the completion detector follows angles only). States: the states, pinch and directions, no angle
// (flexions, spread, curl and gap stay 0, `angles` is false): enough for a library whose conditions are all
// states, pointing and pinch (best_fit.h shape_detail_for). Every value a level reads is the same as Full's.
enum class ShapeDetail { Full, Angles, States };

// `up`: the input's up direction (unit), when known; orientation conditions never fit without it.
HandShape hand_shape(const Landmarks& points, const std::optional<Imath::V3d>& up = std::nullopt,
                     ShapeDetail detail = ShapeDetail::Full);

}  // namespace gt::decode
