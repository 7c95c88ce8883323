// Forward kinematics of the hand (paper section 3): each bone is rigid and rotates about an axis
// through its parent joint; "the motion of each subsequent bone and joint is dependent on the motion
// and position of the preceding joint", so world transforms are composed down the joint tree.
#include "hand/skeleton.h"

#include <Imath/ImathMatrixAlgo.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace gt {
namespace {

Imath::M44d rotation_about(const Imath::V3d& axis, double angle_rad) {
  Imath::M44d m;
  m.setAxisAngle(axis, angle_rad);
  return m;
}

Imath::M44d rest_matrix(const JointRest& r) {
  Imath::M44d m = r.rotation.toMatrix44();
  m[3][0] = r.translation.x;
  m[3][1] = r.translation.y;
  m[3][2] = r.translation.z;
  return m;
}

// Which finger and which of its three flex joints (0..2) a WebXR joint is, or finger -1.
struct FlexSlot {
  int finger = -1;
  int k = -1;
};

FlexSlot flex_slot(int joint) {
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < kFlexJointsPerFinger; ++k)
      if (flex_joint(f, k) == joint) return {f, k};
  return {};
}

// Row vectors: flex about the joint's own X first, then the finger's spread about the rest frame's
// Y (the finger's axis of rotation, paper section 3); identity for joints a gesture does not drive.
Imath::M44d articulation(int joint, const HandPose& pose, double radial_sign) {
  const FlexSlot slot = flex_slot(joint);
  if (slot.finger < 0) return Imath::M44d();
  const FingerPose& fp = pose.fingers[slot.finger];
  Imath::M44d m = rotation_about({-1, 0, 0}, fp.flex_rad[slot.k]);
  if (slot.k == 0) m = m * rotation_about({0, 1, 0}, radial_sign * fp.spread_rad);
  return m;
}

}  // namespace

Skeleton::Skeleton(const std::array<JointRest, kJointCount>& rest) : rest_(rest) {
  for (int j = 0; j < kJointCount; ++j) {
    const auto& t = rest_[j].translation;
    if (!std::isfinite(t.x) || !std::isfinite(t.y) || !std::isfinite(t.z))
      throw std::invalid_argument("joint '" + std::string(kJointNames[j]) + "' has a non-finite rest translation");
    const auto& q = rest_[j].rotation;
    const double qn = q.length();
    if (!std::isfinite(qn) || qn < 1e-12)
      throw std::invalid_argument("joint '" + std::string(kJointNames[j]) + "' has an invalid rest rotation");
    rest_[j].rotation = q / qn;
    if (j != kWrist && t.length() < 1e-7)
      throw std::invalid_argument("joint '" + std::string(kJointNames[j]) +
                                  "' has zero length (coincides with its parent '" +
                                  std::string(kJointNames[joint_parent(j)]) + "')");
  }
  // A positive rotation about a joint's +Y turns its -Z axis toward its -X axis. Spread is positive
  // toward the thumb, so the sign follows the side of the middle finger's MCP frame the thumb is on.
  radial_sign_ = 1.0;
  const BonePose restp = solve(HandPose{});
  const int mcp = spread_joint(static_cast<int>(Finger::Middle));
  const Imath::M44d& w = restp.world[mcp];
  const Imath::V3d x_axis(w[0][0], w[0][1], w[0][2]);
  const Imath::V3d to_thumb = restp.position[flex_joint(0, 1)] - restp.position[mcp];
  radial_sign_ = (to_thumb.dot(x_axis) < 0.0) ? 1.0 : -1.0;
}

Imath::Quatd Skeleton::local_rotation(int joint, const HandPose& pose) const {
  return Imath::extractQuat(articulation(joint, pose, radial_sign_) * rest_[joint].rotation.toMatrix44());
}

BonePose Skeleton::solve(const HandPose& pose) const {
  BonePose out;
  for (int j = 0; j < kJointCount; ++j) {  // parents precede children in WebXR order
    const Imath::M44d local = articulation(j, pose, radial_sign_) * rest_matrix(rest_[j]);
    const int parent = joint_parent(j);
    out.world[j] = parent < 0 ? local : local * out.world[parent];
    out.position[j] = Imath::V3d(out.world[j][3][0], out.world[j][3][1], out.world[j][3][2]);
  }
  return out;
}

}  // namespace gt
