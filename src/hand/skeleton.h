// The hand skeleton and forward kinematics (paper section 3): a 25-joint WebXR tree with a rest pose,
// a HandPose of per-finger flexions and spread, and the rigid world transform of every bone.
// Bones are rigid: a joint's offset from its parent only ever rotates. Any bone lengths work
// (paper section 6: "any arbitrarily sized skeleton").
#pragma once

#include "hand/joints.h"

#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>
#include <Imath/ImathVec.h>

#include <array>

namespace gt {

// Angles of one finger, radians, relative to the rest pose: flexion of joints A, B, C (positive
// curls toward the palm, about the joint's local -X) and spread (positive toward the thumb side,
// about the first flex joint's local Y axis, applied before flexion).
struct FingerPose {
  std::array<double, kFlexJointsPerFinger> flex_rad{};
  double spread_rad = 0.0;
};

struct HandPose {
  std::array<FingerPose, kFingerCount> fingers{};
};

// Rest transform of a joint relative to its parent joint (for the wrist: relative to world).
struct JointRest {
  Imath::V3d translation{0, 0, 0};
  Imath::Quatd rotation{};  // identity
};

// World transforms, Imath row-vector convention: p_world = p_local * world[j].
struct BonePose {
  std::array<Imath::M44d, kJointCount> world;
  std::array<Imath::V3d, kJointCount> position;  // joint origins, world space, metres
};

class Skeleton {
 public:
  Skeleton() = default;
  // Throws std::invalid_argument naming the joint if any non-wrist joint has zero length.
  explicit Skeleton(const std::array<JointRest, kJointCount>& rest);

  const std::array<JointRest, kJointCount>& rest() const { return rest_; }
  // +1 if spreading a finger toward the thumb is a positive rotation about its local Y, else -1
  // (mirror images of the same model differ; found from where the thumb sits).
  double radial_sign() const { return radial_sign_; }
  double bone_length(int joint) const { return rest_[joint].translation.length(); }

  BonePose solve(const HandPose& pose) const;
  BonePose rest_pose() const { return solve(HandPose{}); }

  // Local rotation of joint j under a pose (rest rotation, then spread, then flexion).
  Imath::Quatd local_rotation(int joint, const HandPose& pose) const;

 private:
  std::array<JointRest, kJointCount> rest_{};
  double radial_sign_ = 1.0;
};

}  // namespace gt
