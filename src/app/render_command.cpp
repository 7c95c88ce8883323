// `gesturetrace render SCENE -o DIR`: argument parsing for the render job (pipeline/render_job.h; issue
// "Film-quality rendering"; paper sections 3-5), the progress bar, and SIGINT/SIGTERM. Exit 0 only if
// every frame succeeded, 1 if any failed, 2 for usage or scene errors, 130 when interrupted.
#include "app/commands.h"
#include "app/frame_output_options.h"
#include "app/progress.h"
#include "app/safety_options.h"
#include "common/input_error.h"
#include "pipeline/render_job.h"
#include "pipeline/scene_file.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <regex>

namespace gt::app {
namespace {

// SIGINT/SIGTERM: the first sets the flag (the renderer checks it per tile row, the job per frame) so
// the command removes its temporaries and exits 130; a second one stops at once (default action).
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int sig) {
  if (g_interrupted.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

struct RenderOptions {
  std::string scene;
  pipeline::RenderRequest request;
  int spp = 0;
  long long seed = 0;
  double adaptive_threshold = 0;
  int adaptive_min_spp = 0;
  int feature_spp = 0;
  int edge_spp = 0;
  int indirect_samples = 1;
  int sky_samples = 4;
  int hand_radius = 0;
  int hand_spp = 0;
  double edge_radius = 0;
  std::string light_sampling, resolution, format, view, material_override;
  bool list_frames = false;
  SafetyOptions safety;
};

// The progress bar (app/progress.h) as the job's observer.
class ProgressObserver : public pipeline::RenderObserver {
 public:
  void start(int frames) override { bar_ = std::make_unique<Progress>(frames); }
  void frame_skipped(int frame) override { bar_->frame_skipped(frame); }
  void frame_done(int frame, double seconds) override { bar_->frame_done(frame, seconds); }
  void message(const std::string& line) override { bar_->message(line); }
  void finish() {
    if (bar_) bar_->finish();
  }

 private:
  std::unique_ptr<Progress> bar_;
};

void parse_resolution(const std::string& text, pipeline::RenderRequest& r) {
  static const std::regex re(R"((\d{1,6})[xX](\d{1,6}))");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw InputError("", "--resolution", "expected WxH such as 1280x720, got '" + text + "'");
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 1 || h < 1 || w > 16384 || h > 16384 || static_cast<long long>(w) * h > 100'000'000LL)
    throw InputError("", "--resolution", "resolution " + text + " is outside 1x1 .. 16384x16384 (at most 100 Mpixel)");
  r.width = w;
  r.height = h;
}

int run_render(const RenderOptions& opt) {
  // Handlers first: a signal while the scene loads or the BVH builds is honoured as soon as that ends.
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  install_input_policy(opt.safety, {opt.scene});
  const auto scene = pipeline::load_scene(opt.scene);
  if (opt.list_frames) {
    std::printf("1-%d\n", scene->sequence.frame_count());
    return kExitOk;
  }
  ProgressObserver progress;
  const pipeline::RenderOutcome outcome = pipeline::run_render_job(*scene, opt.request, progress, &g_interrupted);
  progress.finish();
  if ((opt.request.annotations || scene->output.annotations) && outcome.frame_seconds > 0) {
    char line[160];
    std::snprintf(line, sizeof line, "annotations: %.3f s of %.3f s in the frame loop (%.2f%%)\n",
                  outcome.annotation_seconds, outcome.frame_seconds,
                  100.0 * outcome.annotation_seconds / outcome.frame_seconds);
    std::cerr << line;
  }
  if (outcome.interrupted) {
    std::cerr << "gesturetrace: interrupted; finished frames are complete, rerun with --skip-existing to resume\n";
    return kExitInterrupted;
  }
  return outcome.frames_failed ? kExitFrameFailed : kExitOk;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RenderOptions>();
  pipeline::RenderRequest& r = opt->request;
  CLI::App* cmd = app.add_subcommand("render", "Render a gesture sequence to a folder of EXR or PNG frames");
  cmd->add_option("scene", opt->scene, "scene JSON")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", r.output_folder, "output folder (default: the scene's output.folder)");
  cmd->add_option("--frames", r.frames, "frames: N, A-B, A-BxS or A-B:S, comma lists (default: all)");
  cmd->add_option("--spp", opt->spp, "samples per pixel (overrides the scene)")->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--seed", opt->seed, "sampler seed (overrides the scene's render.seed)")
      ->check(CLI::Range(0LL, 4294967295LL));
  cmd->add_option("--adaptive", opt->adaptive_threshold,
                  "adaptive sampling: stop a pixel when its display-value standard error is below this (e.g. "
                  "0.004; 0 = off; --spp is then the maximum)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--adaptive-min-spp", opt->adaptive_min_spp,
                  "samples before a pixel may stop (default max(16, 4 sqrt(spp)))")
      ->check(CLI::Range(2, 1 << 20));
  cmd->add_option("--feature-spp", opt->feature_spp,
                  "denoiser features (albedo, normal) from this many primary-ray-only samples per pixel (0 = from "
                  "the beauty samples; overrides the scene's render.feature_spp)")
      ->check(CLI::Range(0, 1 << 16));
  cmd->add_option("--edge-spp", opt->edge_spp,
                  "samples in all for pixels whose first --spp samples see more than one object (an object "
                  "edge: another bone, or the background); 0 = none extra; overrides render.edge_spp")
      ->check(CLI::Range(0, 1 << 20));
  cmd->add_option("--indirect-samples", opt->indirect_samples,
                  "first-bounce directions per camera sample at its first surface: their next vertex's direct "
                  "light averaged, deeper light from one (1 = one; overrides render.indirect_samples)")
      ->check(CLI::Range(1, render::kMaxIndirectSamples));
  cmd->add_option("--sky-samples", opt->sky_samples,
                  "under a constant sky with no other light: sky samples at the camera vertex (at most 4 at the "
                  "next; powers of two stratify best; overrides render.sky_samples, default 4)")
      ->check(CLI::Range(1, render::kMaxSkySamples));
  cmd->add_option("--hand-spp", opt->hand_spp,
                  "samples in all for pixels whose first --spp samples see the hand (with --edge-spp: edge "
                  "pixels take the larger count); 0 = none extra; overrides render.hand_spp")
      ->check(CLI::Range(0, 1 << 20));
  cmd->add_option("--hand-radius", opt->hand_radius,
                  "with --hand-spp: also pixels within this many pixels of a pixel centre that sees the hand (one "
                  "ray per pixel; 0 = the pixel's own samples only); overrides render.hand_radius_px")
      ->check(CLI::Range(0, render::kMaxHandRadius));
  cmd->add_option("--edge-radius", opt->edge_radius,
                  "with --edge-spp: also pixels whose probes this many pixels left, right, up and down see another "
                  "surface (0 = the pixel's own samples only); overrides render.edge_radius_px")
      ->check(CLI::Range(0.0, 64.0));
  cmd->add_option("--light-sampling", opt->light_sampling,
                  "next-event estimation: all = one sample of every light group per vertex (up to 8 groups), "
                  "one = pick one light by power (overrides the scene's render.light_sampling)")
      ->check(CLI::IsMember(names(render::kLightSamplingNames)));
  cmd->add_option("--resolution", opt->resolution, "WxH (overrides the scene)");
  cmd->add_option("--format", opt->format, "exr or png (overrides the scene)")
      ->check(CLI::IsMember(names(formats::kImageFormatNames)));
  cmd->add_option("--material-override", opt->material_override,
                  "white-clay (0.8, roughness 0.6) or lambert (0.8, no specular): one material on every mesh; "
                  "lambert-sss: lambert except subsurface (skin) materials")
      ->check(CLI::IsMember(names(render::kMaterialOverrideNames)));
  cmd->add_flag("--skip-existing", r.skip_existing, "keep frames already complete in the folder (resume)");
  cmd->add_flag("--noise-aovs", r.noise_aovs, "EXR: also write variance.R/G/B and samples.count per pixel");
  cmd->add_flag("--denoise", r.denoise,
                "denoise every frame from its own half buffers (EXR keeps the raw beauty as layer noisy)");
  cmd->add_flag("--denoise-features", r.denoise_features,
                "EXR: write the denoiser's half-buffer layers (colorA/B, albedoA/B, NA/NB) for `gesturetrace denoise`");
  cmd->add_flag("--no-denoise", r.no_denoise,
                "raw frames: ignore the scene's output.denoise and output.denoise_features (--denoise-features "
                "still writes the layers)")
      ->excludes("--denoise");
  cmd->add_flag("--annotations", r.annotations,
                "write per-frame ground truth: keypoints, visibility, camera, boxes, gesture (annotations.coco.json, "
                "keypoints.csv, parts.json; docs/training-data.md)");
  add_frame_output_options(cmd, r.threads, opt->view, "PNG view transform: srgb or filmic (overrides the scene)",
                           r.no_labels, r.reproducible);
  cmd->add_flag("--list-frames", opt->list_frames, "print the sequence's frame range and exit");
  add_safety_options(cmd, opt->safety);
  cmd->callback([opt, cmd, &exit_code]() {
    pipeline::RenderRequest& r = opt->request;
    const auto given = [&](const char* name) { return cmd->count(name) > 0; };
    if (given("--spp")) r.spp = opt->spp;
    if (given("--seed")) r.seed = static_cast<uint32_t>(opt->seed);
    if (given("--adaptive")) r.adaptive_threshold = static_cast<float>(opt->adaptive_threshold);
    if (given("--adaptive-min-spp")) r.adaptive_min_spp = opt->adaptive_min_spp;
    if (given("--feature-spp")) r.feature_spp = opt->feature_spp;
    if (given("--edge-spp")) r.edge_spp = opt->edge_spp;
    if (given("--indirect-samples")) r.indirect_samples = opt->indirect_samples;
    if (given("--sky-samples")) r.sky_samples = opt->sky_samples;
    if (given("--hand-spp")) r.hand_spp = opt->hand_spp;
    if (given("--hand-radius")) r.hand_radius_px = opt->hand_radius;
    if (given("--edge-radius")) r.edge_radius_px = static_cast<float>(opt->edge_radius);
    if (given("--light-sampling")) r.sample_all_lights = parse_name(render::kLightSamplingNames, opt->light_sampling);
    if (given("--format")) r.format = parse_name(formats::kImageFormatNames, opt->format);
    if (given("--view")) r.view = parse_name(formats::kViewTransformNames, opt->view);
    if (given("--material-override"))
      r.material_override = parse_name(render::kMaterialOverrideNames, opt->material_override);
    if (given("--resolution")) parse_resolution(opt->resolution, r);
    exit_code = run_render(*opt);
  });
}

}  // namespace gt::app
