// Writing the motion model's joint stream (pipeline/motion_table.h).
#include "pipeline/motion_table.h"

#include "common/math.h"

#include <cstdio>
#include <string>

namespace gt::pipeline {

namespace {

// Which angle a joint row carries with --angles: the joint's own flexion and, at a finger's first
// flex joint, the finger's spread. Other joints (wrist, finger metacarpals, tips) report 0.
void joint_angles(const HandPose& pose, int joint, double& flex_deg, double& spread_deg) {
  flex_deg = spread_deg = 0;
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < kFlexJointsPerFinger; ++k)
      if (flex_joint(f, k) == joint) {
        flex_deg = pose.fingers[f].flex_rad[k] * 180.0 / kPi;
        if (k == 0) spread_deg = pose.fingers[f].spread_rad * 180.0 / kPi;
      }
}

}  // namespace

void write_motion_csv(const Scene& scene, bool angles, std::ostream& out) {
  out << "frame,from_gesture,to_gesture,joint,x,y,z";
  if (angles) out << ",flex_deg,spread_deg";
  out << "\n";
  const auto& g = scene.library.gestures();
  char buf[256];
  for (int f = 1; f <= scene.sequence.frame_count(); ++f) {
    const motion::FrameState st = scene.sequence.state(f);
    const HandPose pose = scene.sequence.pose(f);
    const BonePose bones = scene.hand.skeleton.solve(pose);
    for (int j = 0; j < kJointCount; ++j) {
      const auto& p = bones.position[j];
      std::snprintf(buf, sizeof buf, "%d,%s,%s,%s,%.9g,%.9g,%.9g", f, g[st.from_gesture].name.c_str(),
                    g[st.to_gesture].name.c_str(), std::string(kJointNames[j]).c_str(), p.x, p.y, p.z);
      out << buf;
      if (angles) {
        double fl, sp;
        joint_angles(pose, j, fl, sp);
        std::snprintf(buf, sizeof buf, ",%.9g,%.9g", fl, sp);
        out << buf;
      }
      out << "\n";
    }
  }
}

}  // namespace gt::pipeline
