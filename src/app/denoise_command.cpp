// `gesturetrace denoise FOLDER [-o DIR] [--temporal N] [--skip-existing]`: the denoise pass over a
// rendered EXR folder (pipeline/denoise_job.h). Exit 0 when every frame is written (or kept), 1 if a
// frame failed, 2 for bad input (nothing written), 130 when interrupted.
#include "app/commands.h"
#include "app/frame_output_options.h"
#include "app/progress.h"
#include "app/safety_options.h"
#include "common/input_error.h"
#include "pipeline/denoise_job.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

namespace gt::app {
namespace {

std::atomic<bool> g_denoise_interrupted{false};
extern "C" void on_denoise_interrupt(int sig) {
  if (g_denoise_interrupted.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

class DenoiseProgress : public pipeline::RenderObserver {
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

struct DenoiseOptions {
  pipeline::DenoiseRequest request;
  std::string view, frames;
  bool no_png = false;
  SafetyOptions safety;  // --limit only (frame_mpixels): denoise reads only the folder named on the command line
};

}  // namespace

void add_denoise_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<DenoiseOptions>();
  pipeline::DenoiseRequest& r = opt->request;
  CLI::App* cmd = app.add_subcommand(
      "denoise", "Denoise a folder of EXR frames rendered with --denoise-features (writes EXR + PNG frames)");
  cmd->add_option("folder", r.folder, "folder of rendered EXR frames")->required();
  cmd->add_option("-o,--output", r.output_folder, "output folder (default: FOLDER/denoised)");
  cmd->add_option("--temporal", r.temporal, "also filter over N frames before and after each frame (0 = off)")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--blend", r.blend,
                  "with --temporal: blend each denoised frame with the denoised frames this many before and after, "
                  "where they agree within their error estimates (0 = off; default 1)")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--frames", opt->frames, "only write frames A-B (neighbours outside are still read)");
  cmd->add_flag("--skip-existing", r.skip_existing, "keep frames whose denoised EXR and PNG exist (resume)");
  cmd->add_flag("--no-png", opt->no_png, "write the denoised EXR frames only");
  add_frame_output_options(cmd, r.threads, opt->view, "PNG view transform: srgb or filmic (default srgb)", r.no_labels,
                           r.reproducible);
  add_safety_options(cmd, opt->safety, false);
  cmd->callback([opt, cmd, &exit_code]() {
    pipeline::DenoiseRequest& r = opt->request;
    install_input_policy(opt->safety, {}, false);
    if (cmd->count("--view")) r.view = *parse_name(formats::kViewTransformNames, opt->view);
    r.png = !opt->no_png;
    if (!opt->frames.empty()) {
      int a = 0, b = 0;
      char tail = 0;
      if (std::sscanf(opt->frames.c_str(), "%d-%d%c", &a, &b, &tail) != 2 || a < 1 || b < a)
        throw InputError("", "--frames", "expected A-B with 1 <= A <= B, got '" + opt->frames + "'");
      r.first = a;
      r.last = b;
    }
    std::signal(SIGINT, on_denoise_interrupt);
    std::signal(SIGTERM, on_denoise_interrupt);
    DenoiseProgress progress;
    const pipeline::RenderOutcome outcome = pipeline::run_denoise_job(r, progress, &g_denoise_interrupted);
    progress.finish();
    if (outcome.interrupted) {
      std::cerr << "gesturetrace: interrupted; finished frames are complete, rerun with --skip-existing to resume\n";
      exit_code = kExitInterrupted;
      return;
    }
    exit_code = outcome.frames_failed ? kExitFrameFailed : kExitOk;
  });
}

}  // namespace gt::app
