// `gesturetrace motion SCENE --csv FILE [--angles]`: the motion model's joint stream (paper
// section 3), one row per minor frame per WebXR joint, world-space metres: the positions the
// decoder reads (paper section 5, "the only hook").
#include "app/commands.h"
#include "common/input_error.h"
#include "io/atomic_file.h"
#include "io/scene_file.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace gt::app {
namespace {

struct MotionOptions {
  std::string scene;
  std::string csv = "-";
  bool angles = false;
};

// Which angle a joint row carries with --angles: the joint's own flexion and, at a finger's first
// flex joint, the finger's spread. Other joints (wrist, finger metacarpals, tips) report 0.
void joint_angles(const HandPose& pose, int joint, double& flex_deg, double& spread_deg) {
  flex_deg = spread_deg = 0;
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < kFlexJointsPerFinger; ++k)
      if (flex_joint(f, k) == joint) {
        flex_deg = pose.fingers[f].flex_rad[k] * 180.0 / std::numbers::pi;
        if (k == 0) spread_deg = pose.fingers[f].spread_rad * 180.0 / std::numbers::pi;
      }
}

void write_motion(const io::Scene& scene, bool angles, std::ostream& out) {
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

}  // namespace

void add_motion_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MotionOptions>();
  CLI::App* cmd = app.add_subcommand("motion", "Write the motion model's joint positions, one row per minor frame per joint");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("--csv", opt->csv, "output CSV ('-' for stdout)")->required();
  cmd->add_flag("--angles", opt->angles, "add each joint's flexion and spread (degrees)");
  cmd->callback([opt, &exit_code]() {
    const auto scene = io::load_scene(opt->scene);
    std::ostringstream text;
    write_motion(*scene, opt->angles, text);
    if (opt->csv == "-") {
      if (std::fwrite(text.str().data(), 1, text.str().size(), stdout) != text.str().size() || std::fflush(stdout) != 0)
        throw InputError("", "--csv", "cannot write to standard output");
    } else {
      try {
        io::write_text_atomically(opt->csv, text.str());
      } catch (const std::runtime_error& e) {  // unwritable path or full disk: a usage error, one line
        throw InputError("", "--csv", e.what());
      }
    }
    exit_code = kExitOk;
  });
}

}  // namespace gt::app
