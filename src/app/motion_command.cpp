// `gesturetrace motion SCENE --csv FILE [--angles]`: argument parsing for the joint-stream CSV
// (pipeline/motion_table.h; paper sections 3 and 5), written atomically or to standard output.
#include "app/commands.h"
#include "app/safety_options.h"
#include "common/input_error.h"
#include "formats/atomic_file.h"
#include "pipeline/motion_table.h"
#include "pipeline/scene_file.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace gt::app {
namespace {

struct MotionOptions {
  std::string scene;
  std::string csv = "-";
  bool angles = false;
  SafetyOptions safety;
};

}  // namespace

void add_motion_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MotionOptions>();
  CLI::App* cmd =
      app.add_subcommand("motion", "Write the motion model's joint positions, one row per minor frame per joint");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("--csv", opt->csv, "output CSV ('-' for stdout)")->required();
  cmd->add_flag("--angles", opt->angles, "add each joint's flexion and spread (degrees)");
  add_safety_options(cmd, opt->safety);
  cmd->callback([opt, &exit_code]() {
    install_input_policy(opt->safety, {opt->scene});
    const auto scene = pipeline::load_scene(opt->scene);
    std::ostringstream text;
    pipeline::write_motion_csv(*scene, opt->angles, text);
    if (opt->csv == "-") {
      if (std::fwrite(text.str().data(), 1, text.str().size(), stdout) != text.str().size() || std::fflush(stdout) != 0)
        throw InputError("", "--csv", "cannot write to standard output");
    } else {
      try {
        formats::write_text_atomically(opt->csv, text.str());
      } catch (const std::runtime_error& e) {  // unwritable path or full disk: a usage error, one line
        throw InputError("", "--csv", e.what());
      }
    }
    exit_code = kExitOk;
  });
}

}  // namespace gt::app
