// The decode job (pipeline/decode_job.h): landmark CSV in, one label row per snapshot out, through the
// decoder's only hook, joint positions (paper section 5).
#include "pipeline/decode_job.h"

#include "common/input_error.h"
#include "decode/landmark_csv.h"
#include "formats/atomic_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace gt::pipeline {

namespace {

// The shipped library, found from the working directory (a checkout) or, failing that, beside the
// executable (build/gesturetrace -> models/decoding.json), so `decode FILE` works from anywhere.
std::string default_library() {
  const std::string rel = "models/decoding.json";
  std::error_code ec;
  if (std::filesystem::exists(rel, ec)) return rel;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& cand :
         {exe.parent_path().parent_path() / rel, exe.parent_path().parent_path().parent_path() / rel})
      if (std::filesystem::exists(cand, ec)) return cand.string();
  }
  return rel;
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
    case decode::CompletionCause::Stop:
      return "stop";
    case decode::CompletionCause::Reversal:
      return "reversal";
    case decode::CompletionCause::SpeedChange:
      return "speed-change";
    case decode::CompletionCause::Start:
      return "start";
    default:
      return "";
  }
}

// Header and rows of the output CSV.
void decode_rows(const DecodeRequest& r, const decode::DecodingLibrary& lib, decode::LandmarkCsvReader& reader,
                 std::ostream& out) {
  const decode::ReadingSettings reading{
      decode::parse_up_axis(r.up.empty() ? (reader.long_format() ? "+y" : "-y") : r.up), r.min_margin};
  for (const auto& name : reader.passthrough_names()) out << csv_field(name) << ',';
  if (!r.static_rows) out << "record,";
  out << "label,fingers_matched";
  if (!r.static_rows) out << ",cause";
  for (auto f : decode::kFingerNames) out << ",error_" << f << "_deg";
  out << ",margin,runner_up\n";

  decode::StreamDecoder decoder(lib, r.detector, reading);
  decode::LandmarkRow row;
  long long record = 0;
  while (reader.next(row)) {
    for (auto& p : row.points) {
      p.x *= r.aspect;
      p.z *= r.aspect;  // MediaPipe image z is on the x scale
    }
    decode::DecodeEvent e;
    if (r.static_rows) {
      e = decode::decode_snapshot(lib, row.points, reading);
    } else {
      const auto ev = decoder.observe(row.points);
      ++record;
      if (!ev || !ev->snapshot) continue;
      e = *ev;
    }
    for (const auto& f : row.passthrough) out << csv_field(f) << ',';
    if (!r.static_rows) out << (record - 1) << ',';
    out << csv_field(e.label) << ',' << e.fingers_matched;
    if (!r.static_rows) out << ',' << cause_name(e.cause);
    write_errors(out, e);
    out << ',' << std::round(e.margin * 1000) / 1000 << ',' << csv_field(e.runner_up) << '\n';
  }
}

}  // namespace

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

void run_decode_job(const DecodeRequest& r) {
  run_decode_job(r, decode::load_decoding_library(r.library.empty() ? default_library() : r.library));
}

void run_decode_job(const DecodeRequest& r, const decode::DecodingLibrary& lib) {
  std::ifstream in(r.input, std::ios::binary);
  if (!in) throw InputError(r.input, "", "cannot open landmark file");
  decode::LandmarkCsvReader reader(in, r.input);
  if (r.output.empty()) {
    decode_rows(r, lib, reader, std::cout);
    std::cout.flush();
    if (!std::cout) throw InputError("<stdout>", "", "write failed (disk full?)");
    return;
  }
  try {
    formats::write_file_atomically(r.output, [&](const std::filesystem::path& temp) {
      std::ofstream file(temp, std::ios::binary | std::ios::trunc);
      if (!file) throw std::runtime_error("cannot create the file");
      decode_rows(r, lib, reader, file);
      file.close();
      if (!file) throw std::runtime_error("write failed (disk full?)");
    });
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {  // unwritable path or full disk: a usage error, one line
    throw InputError("", "-o", e.what());
  }
}

}  // namespace gt::pipeline
