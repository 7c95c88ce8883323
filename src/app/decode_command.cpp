// `gesturetrace decode FILE`: decodes gestures from landmark CSV (paper sections 4-5, and its section 6
// future work: real tracker landmarks). Rows are a time sequence run through the streaming decoder (one
// output row per snapshot) or, with --static, each row is a snapshot (one output row per input row).
#include "app/commands.h"
#include "common/input_error.h"
#include "decode/landmark_csv.h"
#include "decode/stream_decoder.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <unistd.h>

namespace gt::app {
namespace {

struct DecodeOptions {
  std::string input;
  std::string library;  // empty: the shipped models/decoding.json (default_library)
  std::string output;  // empty: stdout
  std::string aspect;  // "W/H" or a number; empty: coordinates already isotropic
  bool static_rows = false;
  decode::DetectorSettings detector;
  double min_margin = -1;  // --min-margin: weaker answers become unknown
  std::string up;          // --up; empty: -y for wide (image) rows, +y for the long motion CSV (world)
};

// The shipped library, found from the working directory (a checkout) or, failing that, beside the
// executable (build/gesturetrace -> models/decoding.json), so `decode FILE` works from anywhere.
std::string default_library() {
  const std::string rel = "models/decoding.json";
  std::error_code ec;
  if (std::filesystem::exists(rel, ec)) return rel;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& cand : {exe.parent_path().parent_path() / rel, exe.parent_path().parent_path().parent_path() / rel})
      if (std::filesystem::exists(cand, ec)) return cand.string();
  }
  return rel;
}

double parse_aspect(const std::string& text) {
  double w = 0, h = 1;
  const size_t slash = text.find('/');
  try {
    size_t used = 0;
    if (slash == std::string::npos) {
      w = std::stod(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } else {
      w = std::stod(text.substr(0, slash), &used);
      if (used != slash) throw std::invalid_argument(text);
      const std::string rest = text.substr(slash + 1);
      h = std::stod(rest, &used);
      if (used != rest.size()) throw std::invalid_argument(text);
    }
  } catch (const std::exception&) {
    throw InputError("", "--aspect", "expected W/H (e.g. 16/9) or a positive number, got '" + text + "'");
  }
  if (!(w > 0) || !(h > 0) || !std::isfinite(w / h))
    throw InputError("", "--aspect", "expected a positive width/height ratio, got '" + text + "'");
  return w / h;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_errors(std::ostream& out, const decode::DecodeEvent& e) {
  for (double d : e.finger_error_deg) {
    out << ',';
    if (std::isfinite(d)) out << std::round(d * 10) / 10;
  }
}

const char* cause_name(decode::CompletionCause c) {
  switch (c) {
    case decode::CompletionCause::Stop: return "stop";
    case decode::CompletionCause::Reversal: return "reversal";
    case decode::CompletionCause::SpeedChange: return "speed-change";
    case decode::CompletionCause::Start: return "start";
    default: return "";
  }
}

void run_decode(const DecodeOptions& opt) {
  const decode::DecodingLibrary lib = decode::load_decoding_library(opt.library.empty() ? default_library() : opt.library);
  const double aspect = opt.aspect.empty() ? 1.0 : parse_aspect(opt.aspect);
  std::ifstream in(opt.input, std::ios::binary);
  if (!in) throw InputError(opt.input, "", "cannot open landmark file");
  decode::LandmarkCsvReader reader(in, opt.input);
  const decode::ReadingSettings reading{decode::parse_up_axis(opt.up.empty() ? (reader.long_format() ? "+y" : "-y") : opt.up),
                                        opt.min_margin};

  std::ofstream file;
  std::filesystem::path temp;
  // A device or FIFO (/dev/stdout, /dev/full) is written in place: renaming over it would replace it.
  std::error_code ec;
  const bool in_place = !opt.output.empty() && std::filesystem::exists(opt.output, ec) &&
                        !std::filesystem::is_regular_file(opt.output, ec);
  if (!opt.output.empty()) {
    const std::filesystem::path target(opt.output);
    temp = target;
    if (!in_place) temp += ".tmp" + std::to_string(::getpid());
    file.open(temp, std::ios::binary | std::ios::trunc);
    if (!file) throw InputError(opt.output, "", "cannot write output file (expected a writable path)");
  }
  std::ostream& out = opt.output.empty() ? std::cout : file;
  try {
    for (const auto& name : reader.passthrough_names()) out << csv_field(name) << ',';
    if (!opt.static_rows) out << "record,";
    out << "label,fingers_matched";
    if (!opt.static_rows) out << ",cause";
    for (auto f : decode::kFingerNames) out << ",error_" << f << "_deg";
    out << ",margin,runner_up\n";

    decode::StreamDecoder decoder(lib, opt.detector, reading);
    decode::LandmarkRow row;
    long long record = 0;
    while (reader.next(row)) {
      for (auto& p : row.points) {
        p.x *= aspect;
        p.z *= aspect;  // MediaPipe image z is on the x scale
      }
      decode::DecodeEvent e;
      if (opt.static_rows) {
        e = decode::decode_snapshot(lib, row.points, reading);
      } else {
        const auto ev = decoder.observe(row.points);
        ++record;
        if (!ev || !ev->snapshot) continue;
        e = *ev;
      }
      for (const auto& f : row.passthrough) out << csv_field(f) << ',';
      if (!opt.static_rows) out << (record - 1) << ',';
      out << csv_field(e.label) << ',' << e.fingers_matched;
      if (!opt.static_rows) out << ',' << cause_name(e.cause);
      write_errors(out, e);
      out << ',' << std::round(e.margin * 1000) / 1000 << ',' << csv_field(e.runner_up) << '\n';
    }
    out.flush();
    if (!out) throw InputError(opt.output.empty() ? "<stdout>" : opt.output, "", "write failed (disk full?)");
    if (!opt.output.empty()) {
      file.close();
      if (!file) throw InputError(opt.output, "", "write failed (disk full?)");
      if (!in_place) std::filesystem::rename(temp, opt.output);
    }
  } catch (...) {
    if (!opt.output.empty() && !in_place) {
      file.close();
      std::error_code ec;
      std::filesystem::remove(temp, ec);
    }
    throw;
  }
}

}  // namespace

void add_decode_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<DecodeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "decode", "Decode gestures from 21-landmark CSV (MediaPipe order) or the long CSV `gesturetrace motion` writes");
  cmd->add_option("FILE", opt->input, "landmark CSV")->required();
  cmd->add_flag("--static", opt->static_rows, "every row is a snapshot (no completion detection)");
  cmd->add_option("--aspect", opt->aspect, "image width/height for normalised image landmarks, e.g. 16/9");
  cmd->add_option("--library", opt->library, "decoding library JSON (default: the shipped models/decoding.json)");
  cmd->add_option("-o,--output", opt->output, "output CSV (default: standard output)");
  cmd->add_option("--moving-deg", opt->detector.moving_deg_per_frame,
                  "dead band: a joint moves above this many degrees per row")->capture_default_str();
  cmd->add_option("--stop-fraction", opt->detector.stop_fraction,
                  "a joint has stopped below this fraction of its peak rate")->capture_default_str();
  cmd->add_option("--smoothing", opt->detector.smoothing,
                  "weight of the newest rate, 0 < w <= 1 (lower for noisy trackers)")->capture_default_str();
  cmd->add_option("--quiet-fraction", opt->detector.quiet_fraction,
                  "noisy trackers: report a completion only once the summed joint rates fall below this fraction "
                  "of their peak (0 = off)")->capture_default_str();
  cmd->add_option("--min-margin", opt->min_margin,
                  "answers whose margin (confidence, column margin) is below this become unknown");
  cmd->add_option("--up", opt->up,
                  "the input's up direction for orientation conditions: +x..-z or none (default -y for wide "
                  "image rows, +y for the long motion CSV)");
  cmd->add_option("--settle", opt->detector.settle_frames,
                  "noisy trackers: a gesture is complete once its answer holds this many rows with the hand still "
                  "(0 = the paper's joint-rate detector)")->capture_default_str();
  cmd->callback([opt, &exit_code]() {
    if (opt->detector.settle_frames < 0 || opt->detector.settle_frames > 1000)
      throw InputError("", "--settle", "expected 0..1000 rows");
    if (!std::isfinite(opt->min_margin)) throw InputError("", "--min-margin", "expected a finite number");
    if (!(opt->detector.smoothing > 0 && opt->detector.smoothing <= 1))
      throw InputError("", "--smoothing", "expected 0 < w <= 1");
    if (!(opt->detector.moving_deg_per_frame > 0)) throw InputError("", "--moving-deg", "expected > 0");
    if (!(opt->detector.stop_fraction > 0 && opt->detector.stop_fraction < 1))
      throw InputError("", "--stop-fraction", "expected 0 < f < 1");
    if (!(opt->detector.quiet_fraction >= 0 && opt->detector.quiet_fraction < 1))
      throw InputError("", "--quiet-fraction", "expected 0 <= f < 1");
    run_decode(*opt);
    exit_code = kExitOk;
  });
}

}  // namespace gt::app
