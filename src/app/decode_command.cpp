// `gesturetrace decode FILE`: argument parsing for the decode job (pipeline/decode_job.h; paper sections
// 4-5 and its section 6 future work: real tracker landmarks).
#include "app/commands.h"
#include "app/safety_options.h"
#include "common/input_error.h"
#include "pipeline/decode_job.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <memory>

namespace gt::app {
namespace {

struct DecodeOptions {
  pipeline::DecodeRequest request;
  std::string aspect;    // "W/H" or a number; empty: coordinates already isotropic
  SafetyOptions safety;  // --limit only: decode reads only the files named on the command line
};

}  // namespace

void add_decode_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<DecodeOptions>();
  pipeline::DecodeRequest& r = opt->request;
  CLI::App* cmd = app.add_subcommand(
      "decode", "Decode gestures from 21-landmark CSV (MediaPipe order) or the long CSV `gesturetrace motion` writes");
  cmd->add_option("FILE", r.input, "landmark CSV")->required();
  cmd->add_flag("--static", r.static_rows, "every row is a snapshot (no completion detection)");
  cmd->add_option("--aspect", opt->aspect, "image width/height for normalised image landmarks, e.g. 16/9");
  cmd->add_option("--library", r.library, "decoding library JSON (default: the shipped models/decoding.json)");
  cmd->add_option("-o,--output", r.output, "output CSV (default: standard output)");
  cmd->add_option("--moving-deg", r.detector.moving_deg_per_frame,
                  "dead band: a joint moves above this many degrees per row")
      ->capture_default_str();
  cmd->add_option("--stop-fraction", r.detector.stop_fraction,
                  "a joint has stopped below this fraction of its peak rate")
      ->capture_default_str();
  cmd->add_option("--smoothing", r.detector.smoothing,
                  "weight of the newest rate, 0 < w <= 1 (lower for noisy trackers)")
      ->capture_default_str();
  cmd->add_option("--quiet-fraction", r.detector.quiet_fraction,
                  "noisy trackers: report a completion only once the summed joint rates fall below this fraction "
                  "of their peak (0 = off)")
      ->capture_default_str();
  cmd->add_option("--min-margin", r.min_margin,
                  "answers whose margin (confidence, column margin) is below this become unknown");
  cmd->add_option("--up", r.up,
                  "the input's up direction for orientation conditions: +x..-z or none (default -y for wide "
                  "image rows, +y for the long motion CSV)");
  cmd->add_option("--settle", r.detector.settle_frames,
                  "noisy trackers: a gesture is complete once its answer holds this many rows with the hand still "
                  "(0 = the paper's joint-rate detector)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  add_safety_options(cmd, opt->safety, false);
  cmd->callback([opt, &exit_code]() {
    pipeline::DecodeRequest& r = opt->request;
    install_input_policy(opt->safety, {}, false);
    if (!std::isfinite(r.min_margin)) throw InputError("", "--min-margin", "expected a finite number");
    if (!(r.detector.smoothing > 0 && r.detector.smoothing <= 1))
      throw InputError("", "--smoothing", "expected 0 < w <= 1");
    if (!(r.detector.moving_deg_per_frame > 0)) throw InputError("", "--moving-deg", "expected > 0");
    if (!(r.detector.stop_fraction > 0 && r.detector.stop_fraction < 1))
      throw InputError("", "--stop-fraction", "expected 0 < f < 1");
    if (!(r.detector.quiet_fraction >= 0 && r.detector.quiet_fraction < 1))
      throw InputError("", "--quiet-fraction", "expected 0 <= f < 1");
    if (!opt->aspect.empty()) r.aspect = pipeline::parse_aspect(opt->aspect);
    pipeline::run_decode_job(r);
    exit_code = kExitOk;
  });
}

}  // namespace gt::app
