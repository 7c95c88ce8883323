// Joint frames from joint positions (hand/joint_frames.h).
#include "hand/joint_frames.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gt {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The joint whose direction from j defines j's bone: the next joint of the finger, the middle finger's
// metacarpal for the wrist (its proximal phalanx if the metacarpal sits on the wrist), -1 for tips.
int bone_child(int j, const std::array<Imath::V3d, kJointCount>& p) {
  if (j == kWrist) {
    const int mc = finger_first_joint(2);
    return (p[mc] - p[kWrist]).length() > 1e-6 ? mc : mc + 1;
  }
  for (int f = 0; f < kFingerCount; ++f) {
    const int first = finger_first_joint(f), last = first + finger_joint_count(f) - 1;
    if (j >= first && j < last) return j + 1;
  }
  return -1;
}

Imath::M44d rows(const Imath::V3d& x, const Imath::V3d& y, const Imath::V3d& z) {
  return Imath::M44d(x.x, x.y, x.z, 0, y.x, y.y, y.z, 0, z.x, z.y, z.z, 0, 0, 0, 0, 1);
}

}  // namespace

JointFrames derive_joint_frames(const std::array<Imath::V3d, kJointCount>& p, HandSide hint) {
  JointFrames out;
  const int index_mcp = flex_joint(1, 0), pinky_mcp = flex_joint(4, 0), middle_mcp = flex_joint(2, 0);
  const int thumb_mcp = flex_joint(0, 1);
  Imath::V3d n0 = (p[index_mcp] - p[kWrist]).cross(p[pinky_mcp] - p[kWrist]);
  if (n0.length() < 1e-12)
    throw std::invalid_argument("the wrist and the index and pinky knuckles are collinear; no palm plane");
  n0.normalize();
  const double size = (p[middle_mcp] - p[kWrist]).length();
  const double thumb = (p[thumb_mcp] - p[kWrist]).dot(n0);
  // For a right hand n0 is palmar; the thumb sits palmar of the knuckle plane.
  if (thumb > 0.02 * size) {
    out.dorsal = -n0;
  } else if (thumb < -0.02 * size) {
    out.dorsal = n0;
  } else {
    out.dorsal = hint == HandSide::Left ? n0 : -n0;
  }
  // Handedness: for a right hand, (radial x distal) points palmar.
  const Imath::V3d radial = p[index_mcp] - p[pinky_mcp], distal = p[middle_mcp] - p[kWrist];
  out.side = radial.cross(distal).dot(out.dorsal) < 0 ? HandSide::Right : HandSide::Left;

  std::array<Imath::V3d, kJointCount> along;
  for (int j = 0; j < kJointCount; ++j) {
    const int c = bone_child(j, p);
    if (c < 0) {
      along[j] = along[joint_parent(j)];
      continue;
    }
    const Imath::V3d d = p[c] - p[j];
    if (d.length() < 1e-7)
      throw std::invalid_argument("joint '" + std::string(kJointNames[c]) + "' coincides with joint '" +
                                  std::string(kJointNames[j]) + "' (a bone of zero length)");
    along[j] = d.normalized();
  }
  std::array<Imath::V3d, kJointCount> y;
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::V3d& d = along[j];
    Imath::V3d yy = out.dorsal - d * out.dorsal.dot(d);
    if (yy.length() < 1e-6) yy = j == kWrist ? radial.cross(d) : y[joint_parent(j)] - d * y[joint_parent(j)].dot(d);
    yy.normalize();
    if (j >= 1 && j <= 4) {  // thumb: pronated toward radial about its bone
      const double a = (j == 1 ? kThumbCmcPronationDeg : kThumbPhalanxPronationDeg) * kDeg;
      Imath::V3d r = radial - d * radial.dot(d) - yy * radial.dot(yy);
      if (r.length() > 1e-9) yy = (yy * std::cos(a) + r.normalized() * std::sin(a)).normalized();
    }
    y[j] = yy;
    const Imath::V3d z = -d;
    out.rotation[j] = rows(yy.cross(z), yy, z);
  }
  return out;
}

bool frames_follow_webxr(const std::array<Imath::M44d, kJointCount>& rotation,
                         const std::array<Imath::V3d, kJointCount>& p, const Imath::V3d& dorsal, double tolerance_deg) {
  const double cos_tol = std::cos(tolerance_deg * kDeg);
  for (int j = 0; j < kJointCount; ++j) {
    const Imath::M44d& m = rotation[j];
    const Imath::V3d minus_z(-m[2][0], -m[2][1], -m[2][2]), y(m[1][0], m[1][1], m[1][2]);
    if (y.dot(dorsal) <= 0.0) return false;
    const int c = bone_child(j, p);
    if (c < 0) continue;
    const Imath::V3d d = p[c] - p[j];
    if (d.length() < 1e-12 || minus_z.dot(d.normalized()) < cos_tol) return false;
  }
  return true;
}

}  // namespace gt
