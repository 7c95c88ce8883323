// `gesturetrace render SCENE -o DIR`: a gesture sequence to a folder of EXR or PNG frames, with
// labels (issue "Film-quality rendering"; paper sections 3-5). The scene loads once for the whole
// range; every frame is written atomically; --skip-existing resumes; exit 0 only if every frame
// succeeded, 1 if any failed, 2 for usage or scene errors, 130 when interrupted.
#include "app/commands.h"
#include "app/render_session.h"
#include "common/input_error.h"
#include "io/atomic_file.h"
#include "io/frame_spec.h"
#include "io/labels_sidecar.h"
#include "io/progress.h"
#include "io/render_scene_json.h"
#include "io/view_transform.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <regex>

namespace gt::app {
namespace {

// SIGINT/SIGTERM: the first sets the flag (the renderer checks it per tile, the frame loop per frame)
// so the command removes its temporaries and exits 130; a second one stops at once (default action).
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int sig) {
  if (g_interrupted.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

struct RenderOptions {
  std::string scene;
  std::string out;
  std::string frames;
  int spp = 0;
  bool spp_given = false;  // --spp 0 is an error, not "the scene's value"
  std::string resolution;
  int threads = 0;
  std::string format;
  bool skip_existing = false;
  bool list_frames = false;
  bool no_labels = false;
  bool reproducible = false;
  std::string view;
  std::string material_override;
  double adaptive_threshold = 0;
  bool adaptive_given = false;
  int adaptive_min_spp = 0;
  bool adaptive_min_given = false;
  bool noise_aovs = false;
  long long seed = 0;
  bool seed_given = false;
  std::string light_sampling;
};

void parse_resolution(const std::string& text, render::RenderSettings& s) {
  static const std::regex re(R"((\d{1,6})[xX](\d{1,6}))");
  std::smatch m;
  if (!std::regex_match(text, m, re)) throw InputError("", "--resolution", "expected WxH such as 1280x720, got '" + text + "'");
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 1 || h < 1 || w > 16384 || h > 16384 || static_cast<long long>(w) * h > 100'000'000LL)
    throw InputError("", "--resolution", "resolution " + text + " is outside 1x1 .. 16384x16384 (at most 100 Mpixel)");
  s.width = w;
  s.height = h;
}

int run_render(const RenderOptions& opt) {
  // Handlers first: a signal while the scene loads or the BVH builds is honoured as soon as that ends.
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const auto scene = io::load_scene(opt.scene);
  const int n = scene->sequence.frame_count();
  if (opt.list_frames) {
    std::printf("1-%d\n", n);
    return kExitOk;
  }
  render::RenderParts parts = io::parse_render_parts(scene->doc, scene->path);
  auto& settings = parts.settings;
  if (opt.spp_given) {
    if (opt.spp < 1 || opt.spp > 1 << 20)
      throw InputError("", "--spp", "expected 1 .. 1048576 samples per pixel, got " + std::to_string(opt.spp));
    settings.spp = opt.spp;
  }
  if (opt.seed_given) {
    if (opt.seed < 0 || opt.seed > 4294967295LL)
      throw InputError("", "--seed", "expected 0 .. 4294967295, got " + std::to_string(opt.seed));
    settings.seed = static_cast<uint32_t>(opt.seed);
  }
  if (opt.adaptive_given) {
    if (!(opt.adaptive_threshold >= 0 && opt.adaptive_threshold <= 1))
      throw InputError("", "--adaptive", "expected a noise threshold 0 (off) .. 1 in display units, e.g. 0.004");
    settings.adaptive_threshold = static_cast<float>(opt.adaptive_threshold);
  }
  if (opt.adaptive_min_given) {
    if (opt.adaptive_min_spp < 2 || opt.adaptive_min_spp > 1 << 20)
      throw InputError("", "--adaptive-min-spp", "expected 2 .. 1048576 samples, got " + std::to_string(opt.adaptive_min_spp));
    settings.adaptive_min_spp = opt.adaptive_min_spp;
  }
  if (!opt.light_sampling.empty()) settings.sample_all_lights = opt.light_sampling == "all";
  if (!opt.resolution.empty()) parse_resolution(opt.resolution, settings);
  if (opt.threads < 0 || opt.threads > 1024) throw InputError("", "--threads", "expected 0 (all cores) .. 1024");
  settings.threads = opt.threads;
  if (!opt.material_override.empty()) {
    if (opt.material_override != "white-clay" && opt.material_override != "lambert")
      throw InputError("", "--material-override", "expected white-clay or lambert");
    settings.material_override = opt.material_override;
  }
  const std::vector<int> frames = io::parse_frame_spec(opt.frames.empty() ? "1-" + std::to_string(n) : opt.frames, 1, n);

  io::OutputSettings out = scene->output;
  if (!opt.out.empty()) out.folder = opt.out;
  if (out.folder.empty())
    throw InputError(scene->path, "/output/folder", "no output folder: give -o DIR or output.folder in the scene");
  if (!opt.format.empty()) out.format = opt.format;
  if (!opt.view.empty()) out.view = opt.view;
  io::OutputOptions oo;
  oo.format = io::parse_image_format(out.format, opt.format.empty() ? scene->path : "", opt.format.empty() ? "/output/format" : "--format");
  oo.exr.compression = out.compression == "dwaa" ? "dwaa:45" : out.compression;
  oo.exr.deterministic_metadata = opt.reproducible;
  oo.exr.noise_aovs = out.noise_aovs || opt.noise_aovs;
  oo.png.bits = out.png_bits;
  oo.png.view = io::parse_view_transform(out.view);
  oo.png.exposure_stops = static_cast<float>(out.exposure);
  oo.png.burn_label = out.burn_labels && !opt.no_labels && !scene->decoding_path.empty();
  oo.png.deterministic_metadata = opt.reproducible;
  const io::FrameWriter writer(out.folder, out.name, oo);
  io::remove_stray_temp_files(writer.folder(), io::StrayScope::kDeadProcesses);
  const io::LabelsSidecar sidecar(writer.folder());

  std::vector<int> todo;
  for (int f : frames)
    if (!(opt.skip_existing && writer.exists(f))) todo.push_back(f);

  io::Progress progress(static_cast<int>(frames.size()));
  for (int f : frames)
    if (opt.skip_existing && writer.exists(f)) progress.frame_skipped(f);
  if (todo.empty()) {
    // Nothing to render, but a run killed before its last merge left labels.csv/json behind the rows.
    if (!sidecar.rows().empty()) sidecar.rebuild();
    progress.finish();
    return kExitOk;
  }

  const std::vector<FrameLabel> labels = decode_sequence(*scene, todo.back());
  const render::SceneGeometry geometry = load_scene_geometry(*scene);
  render::Renderer renderer(geometry, parts);
  renderer.set_cancel_flag(&g_interrupted);
  Imath::M44d w2c, w2ndc;
  camera_matrices(parts.camera, settings.width, settings.height, w2c, w2ndc);

  int failed = 0;
  render::FrameBuffers fb;
  // labels.csv/json are merged from the per-frame rows at most every few seconds and at the end, so a
  // 2000-frame run does not re-read every row after every frame. The rows are the truth: any later run
  // (or a kill before the final merge) rebuilds the merged files from them.
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_merge = Clock::now();
  bool merge_pending = false;
  auto merge_labels = [&] {
    if (!merge_pending) return;
    try {
      sidecar.rebuild();
      merge_pending = false;
    } catch (const std::exception& e) {
      ++failed;
      progress.message(std::string("labels: ") + e.what());
    }
    last_merge = Clock::now();
  };
  for (int f : todo) {
    if (g_interrupted.load()) break;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      renderer.set_instance_transforms(instance_transforms(*scene, geometry, settings, f));
      renderer.render(f, fb);
      if (g_interrupted.load()) break;
      io::FrameMetadata meta;
      meta.frame = f;
      meta.gesture = gesture_description(*scene, f);
      meta.decoded_label = labels[f].label;
      meta.world_to_camera = w2c;
      meta.world_to_ndc = w2ndc;
      meta.spp = settings.spp;
      meta.adaptive_threshold = settings.adaptive_threshold;
      meta.mean_spp = static_cast<double>(renderer.last_sample_count()) /
                      (static_cast<double>(settings.width) * settings.height);
      meta.seed = settings.seed;
      meta.render_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      writer.write(fb, meta);
      io::LabelRow row;
      row.frame = f;
      row.file = writer.file_name(f);
      row.gesture = meta.gesture;
      row.decoded_label = labels[f].label;
      row.snapshot = labels[f].snapshot;
      row.fingers_matched = labels[f].fingers_matched;
      sidecar.record(row, /*rebuild_merged=*/false);
      merge_pending = true;
      if (Clock::now() - last_merge > std::chrono::seconds(5)) merge_labels();
      progress.frame_done(f, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } catch (const std::exception& e) {
      ++failed;
      progress.message("frame " + std::to_string(f) + " failed: " + e.what());
    }
  }
  merge_labels();
  progress.finish();
  if (g_interrupted.load()) {
    io::remove_stray_temp_files(writer.folder(), io::StrayScope::kThisProcess);
    std::cerr << "gesturetrace: interrupted; finished frames are complete, rerun with --skip-existing to resume\n";
    return kExitInterrupted;
  }
  return failed ? kExitFrameFailed : kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a gesture sequence to a folder of EXR or PNG frames");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->out, "output folder (default: the scene's output.folder)");
  cmd->add_option("--frames", opt->frames, "frames: N, A-B, A-BxS or A-B:S, comma lists (default: all)");
  cmd->add_option("--spp", opt->spp, "samples per pixel (overrides the scene)");
  cmd->add_option("--seed", opt->seed, "sampler seed (overrides the scene's render.seed)");
  cmd->add_option("--adaptive", opt->adaptive_threshold,
                  "adaptive sampling: stop a pixel when its display-value standard error is below this (e.g. "
                  "0.004; 0 = off; --spp is then the maximum)");
  cmd->add_option("--adaptive-min-spp", opt->adaptive_min_spp,
                  "samples before a pixel may stop (default max(16, 4 sqrt(spp)))");
  cmd->add_option("--light-sampling", opt->light_sampling,
                  "next-event estimation: all = one sample of every light group per vertex (up to 8 groups), "
                  "one = pick one light by power (overrides the scene's render.light_sampling)")
      ->check(CLI::IsMember({"all", "one"}));
  cmd->add_option("--resolution", opt->resolution, "WxH (overrides the scene)");
  cmd->add_option("--threads", opt->threads, "worker threads, 0 = all cores (output is identical for any count)");
  cmd->add_option("--format", opt->format, "exr or png (overrides the scene)")->check(CLI::IsMember({"exr", "png"}));
  cmd->add_option("--view", opt->view, "PNG view transform: srgb or filmic")->check(CLI::IsMember({"srgb", "filmic"}));
  cmd->add_option("--material-override", opt->material_override, "white-clay (0.8, roughness 0.6) or lambert (0.8, no specular): one material on every mesh");
  cmd->add_flag("--skip-existing", opt->skip_existing, "keep frames already complete in the folder (resume)");
  cmd->add_flag("--noise-aovs", opt->noise_aovs, "EXR: also write variance.R/G/B and samples.count per pixel");
  cmd->add_flag("--no-labels", opt->no_labels, "do not burn the decoded label into PNG frames");
  cmd->add_flag("--reproducible", opt->reproducible,
                "omit wall-clock metadata (render time, date) so reruns give byte-identical files");
  cmd->add_flag("--list-frames", opt->list_frames, "print the sequence's frame range and exit");
  cmd->callback([opt, cmd, &exit_code]() {
    opt->spp_given = cmd->count("--spp") > 0;
    opt->adaptive_given = cmd->count("--adaptive") > 0;
    opt->seed_given = cmd->count("--seed") > 0;
    opt->adaptive_min_given = cmd->count("--adaptive-min-spp") > 0;
    exit_code = run_render(*opt);
  });
}

}  // namespace gt::app
