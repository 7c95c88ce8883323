// Articulation frames of a hand from its joint positions alone (issue 13): whatever axes a file's joint
// nodes carry (WebXR: local -Z along the bone, +Y dorsal; Blender/Godot: +Y along the bone, any roll),
// the skeleton flexes and spreads every hand about axes derived from where its joints are and where its
// palm faces, so the same gesture library poses every hand alike.
//
// Frame of joint j (WebXR convention, so Skeleton's "flex about local -X, spread about local Y" holds):
// -Z along the bone from j to its child (tips: the parent's bone; wrist: toward the middle finger),
// +Y the dorsal palm normal made orthogonal to the bone, X = Y x Z. Thumb frames are pronated about
// the bone toward the radial side (CMC 35 deg, MCP and IP 55 deg, as tools/hand_model_layout.h does), so
// thumb flexion sweeps across the palm. The dorsal side is the one away from the thumb (the thumb sits
// palmar of the knuckle plane in every hand); a flat thumb falls back to `hint` (default right hand).
#pragma once

#include "hand/joint_names.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <array>

namespace gt {

inline constexpr double kThumbCmcPronationDeg = 35.0;
inline constexpr double kThumbPhalanxPronationDeg = 55.0;

struct JointFrames {
  std::array<Imath::M44d, kJointCount> rotation;  // row vectors: world direction = local * rotation
  Imath::V3d dorsal{0, 1, 0};                     // unit palm normal, back of the hand
  HandSide side = HandSide::Right;                // from the geometry (or the hint when flat)
};

// Throws std::invalid_argument naming a joint when a bone has zero length.
JointFrames derive_joint_frames(const std::array<Imath::V3d, kJointCount>& position, HandSide hint = HandSide::Unknown);

// True if `rotation` (row-vector world frames) already follows the WebXR convention for these joint
// positions: every bone's local -Z points at its child within `tolerance_deg` and every local +Y is on
// the dorsal side of the palm.
bool frames_follow_webxr(const std::array<Imath::M44d, kJointCount>& rotation,
                         const std::array<Imath::V3d, kJointCount>& position, const Imath::V3d& dorsal,
                         double tolerance_deg = 1.0);

}  // namespace gt
