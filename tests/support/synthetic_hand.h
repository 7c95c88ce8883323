// A test-only skeleton built directly from the reference tables (docs/reference/hand-kinematics.md sections 1-2):
// wrist at the origin, fingers up (+Y), palm toward +Z, right hand (thumb toward -X). Lets motion
// tests run without a glTF file; the shipped model is tested separately.
#pragma once

#include "hand/skeleton.h"

#include <Imath/ImathMatrixAlgo.h>

namespace gt::test {

// Rotation whose local -Z points along `dir` and local +Y as close to `dorsal` as possible.
inline Imath::Quatd frame_along(Imath::V3d dir, Imath::V3d dorsal) {
  const Imath::V3d z = -dir.normalized();
  const Imath::V3d y = (dorsal - z * dorsal.dot(z)).normalized();
  const Imath::V3d x = y.cross(z);
  const Imath::M44d m(x.x, x.y, x.z, 0, y.x, y.y, y.z, 0, z.x, z.y, z.z, 0, 0, 0, 0, 1);
  return Imath::extractQuat(m);
}

inline Skeleton synthetic_skeleton(double scale = 1.0) {
  using V = Imath::V3d;
  const double mm = 0.001 * scale;
  std::array<V, kJointCount> p{};  // world positions of the rest pose
  p[0] = V(0, 0, 0);
  // thumb CMC, MCP, IP (MANO, mirrored into this frame), tip along the IP direction
  p[1] = V(-26.7, 23.4, 15.2) * mm;
  p[2] = V(-51.0, 42.2, 14.0) * mm;
  p[3] = V(-66.3, 63.9, 19.1) * mm;
  p[4] = p[3] + (p[3] - p[2]).normalized() * (30.0 * mm);
  const double cmc_x[4] = {-10.7, 0, 11.0, 19.0};
  const V mcp[4] = {V(-21.3, 84.9, 3.8), V(0, 84.7, 0), V(17.5, 77.7, 2.7), V(34.2, 69.9, 8.8)};
  const double len[4][3] = {{46.5, 27.2, 18.4}, {50.5, 32.3, 20.5}, {46.4, 31.4, 20.3}, {38.8, 22.2, 17.7}};
  for (int f = 0; f < 4; ++f) {
    const int b = finger_first_joint(f + 1);
    p[b] = V(cmc_x[f], 13.9, 0) * mm;
    p[b + 1] = mcp[f] * mm;
    const V dir = (p[b + 1] - p[b]).normalized();
    for (int k = 0; k < 3; ++k) p[b + 2 + k] = p[b + 1 + k] + dir * (len[f][k] * mm);
  }
  // Frames: -Z toward the child joint, +Y dorsal (world -Z; for the thumb, radial-dorsal).
  std::array<Imath::Quatd, kJointCount> q{};
  q[0] = frame_along(V(0, 1, 0), V(0, 0, -1));
  for (int j = 1; j < kJointCount; ++j) {
    const bool tip = (j == 4) || (j >= 5 && (j - 5) % 5 == 4);
    const int child = tip ? j : j + 1;
    const V dir = tip ? (p[j] - p[j - 1]) : (p[child] - p[j]);
    const V dorsal = j <= 4 ? V(-1, 0, -1) : V(0, 0, -1);
    q[j] = frame_along(dir, dorsal);
  }
  std::array<JointRest, kJointCount> rest{};
  for (int j = 0; j < kJointCount; ++j) {
    const int parent = joint_parent(j);
    if (parent < 0) {
      rest[j] = {p[j], q[j]};
      continue;
    }
    const Imath::M44d pr = q[parent].toMatrix44();
    const Imath::M44d pinv = pr.transposed();
    rest[j].translation = (p[j] - p[parent]) * pinv;
    rest[j].rotation = Imath::extractQuat(q[j].toMatrix44() * pinv);
  }
  return Skeleton(rest);
}

}  // namespace gt::test
