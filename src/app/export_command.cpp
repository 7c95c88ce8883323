// `gesturetrace export SCENE -o FILE.glb`: the scene's whole gesture sequence as one animated glTF binary
// (issue 5): hand model, props, camera, lights and one rotation channel per joint, a key per minor frame
// (paper section 3), gesture markers in extras, so Blender or any glTF viewer replays the same motion.
#include "app/commands.h"
#include "common/input_error.h"
#include "io/gltf_animation_export.h"
#include "io/render_scene_json.h"
#include "io/scene_file.h"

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
  double fps = 24.0;
  std::string area_lights = "quad";
  std::string resolution;
};

int run_export(const ExportOptions& opt) {
  if (!(opt.fps > 0 && opt.fps <= 1000) || !std::isfinite(opt.fps))
    throw InputError("", "--fps", "expected a frame rate in (0, 1000]");
  const auto scene = io::load_scene(opt.scene);
  render::RenderParts parts = io::parse_render_parts(scene->doc, scene->path);
  if (!opt.resolution.empty()) {
    static const std::regex re(R"((\d{1,5})[xX](\d{1,5}))");
    std::smatch m;
    if (!std::regex_match(opt.resolution, m, re) || std::stoi(m[1]) < 1 || std::stoi(m[2]) < 1)
      throw InputError("", "--resolution", "expected WxH such as 640x480, got '" + opt.resolution + "'");
    parts.settings.width = std::stoi(m[1]);
    parts.settings.height = std::stoi(m[2]);
  }
  io::AnimationExportOptions eo;
  eo.fps = opt.fps;
  eo.area_lights = opt.area_lights == "spot" ? io::AreaLightExport::Spot : io::AreaLightExport::EmissiveQuad;
  const tinygltf::Model model = io::build_animation_gltf(*scene, parts, eo);
  io::write_glb(model, opt.out);
  std::fprintf(stderr, "gesturetrace export: %s: %d frames at %g fps, %zu rotation channels, %zu nodes, %zu lights, %zu bytes\n",
               opt.out.c_str(), scene->sequence.frame_count(), opt.fps, model.animations[0].channels.size(),
               model.nodes.size(), model.lights.size(), static_cast<size_t>(std::filesystem::file_size(opt.out)));
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Export the scene's gesture sequence as one animated glTF binary (.glb)");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->out, "output .glb file")->required();
  cmd->add_option("--fps", opt->fps, "frames per second of the key times (default 24)");
  cmd->add_option("--area-lights", opt->area_lights,
                  "quad: area lights as emissive quads (exact, as rendered); spot: KHR_lights_punctual spots")
      ->check(CLI::IsMember({"quad", "spot"}));
  cmd->add_option("--resolution", opt->resolution, "WxH for the camera's aspect ratio (default: the scene's)");
  cmd->callback([opt, &exit_code]() { exit_code = run_export(*opt); });
}

}  // namespace gt::app
