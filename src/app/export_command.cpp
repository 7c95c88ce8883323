// `gesturetrace export SCENE -o FILE.glb`: argument parsing for the animated glTF export
// (pipeline/animation_export.h; issue 5): hand model, props, camera, lights and one rotation channel per
// joint, a key per minor frame (paper section 3), so Blender or any glTF viewer replays the same motion.
#include "app/commands.h"
#include "app/safety_options.h"
#include "common/input_error.h"
#include "formats/gltf_builder.h"
#include "pipeline/animation_export.h"
#include "pipeline/scene_file.h"

#include <CLI/CLI.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>

namespace gt::app {
namespace {

struct ExportOptions {
  std::string scene;
  std::string out;
  std::string area_lights = "quad";
  std::string resolution;
  pipeline::AnimationExportOptions options;
  SafetyOptions safety;
};

int run_export(const ExportOptions& opt) {
  // Confined like render: export copies every buffer it loaded into the .glb, so it must never
  // load one from outside the roots (issue 18).
  install_input_policy(opt.safety, {opt.scene});
  const auto scene = pipeline::load_scene(opt.scene);
  const tinygltf::Model model = pipeline::build_animation_gltf(*scene, opt.options);
  formats::write_glb(model, opt.out);
  std::fprintf(
      stderr, "gesturetrace export: %s: %d frames at %g fps, %zu rotation channels, %zu nodes, %zu lights, %zu bytes\n",
      opt.out.c_str(), scene->sequence.frame_count(), opt.options.fps, model.animations[0].channels.size(),
      model.nodes.size(), model.lights.size(), static_cast<size_t>(std::filesystem::file_size(opt.out)));
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd =
      app.add_subcommand("export", "Export the scene's gesture sequence as one animated glTF binary (.glb)");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->out, "output .glb file")->required();
  cmd->add_option("--fps", opt->options.fps, "frames per second of the key times (default 24)")
      ->check(CLI::Range(1e-6, 1000.0));
  cmd->add_option("--area-lights", opt->area_lights,
                  "quad: area lights as emissive quads (exact, as rendered); spot: KHR_lights_punctual spots")
      ->check(CLI::IsMember(names(pipeline::kAreaLightExportNames)));
  cmd->add_option("--resolution", opt->resolution, "WxH for the camera's aspect ratio (default: the scene's)");
  add_safety_options(cmd, opt->safety);
  cmd->callback([opt, &exit_code]() {
    if (!std::isfinite(opt->options.fps)) throw InputError("", "--fps", "expected a frame rate in (0, 1000]");
    opt->options.area_lights = *parse_name(pipeline::kAreaLightExportNames, opt->area_lights);
    if (!opt->resolution.empty()) {
      static const std::regex re(R"((\d{1,5})[xX](\d{1,5}))");
      std::smatch m;
      if (!std::regex_match(opt->resolution, m, re) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
        throw InputError("", "--resolution", "expected WxH such as 640x480, got '" + opt->resolution + "'");
      opt->options.width = std::stoi(m[1]);
      opt->options.height = std::stoi(m[2]);
    }
    exit_code = run_export(*opt);
  });
}

}  // namespace gt::app
