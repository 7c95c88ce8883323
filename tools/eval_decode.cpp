// eval_decode: measure the decoder on labelled real landmarks (issue 16; paper section 6 future work).
// Per data set: accuracy of gesture rows, per-class accuracy, negatives read as unknown, a confusion matrix.
// A data set is a folder (or a CSV file) in one of these layouts:
//   - keypoint classifier: no header; column 0 a class id, then 42 numbers x0,y0..x20,y20 (keypoint.csv);
//   - a header with a `label` column anywhere and 63 (x,y,z) or 42 (x,y) numeric columns, other text
//     columns passed over (hand_landmarks.csv, world_landmarks.csv, image_landmarks.csv).
// Labels: mapping.json beside the CSV maps class ids to gesture names ({"id": {"maps_to": name}}); without
// it the label is the gesture name. "other" = a negative (unknown is right), "exclude" = not scored;
// like -> thumbs-up, ok -> OK, peace/victory -> two. Decoding is decode --static: one snapshot per row.
#include "common/input_error.h"
#include "decode/stream_decoder.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using gt::decode::Landmarks;

namespace {

const std::string kNegative = "(negative)";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(v);
}

std::string our_name(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "like" || s == "thumb_up" || s == "thumbs_up") return "thumbs-up";
  if (s == "ok") return "OK";
  if (s == "l") return "L";
  if (s == "peace" || s == "victory") return "two";
  if (s == "other") return kNegative;
  return s;
}

struct Tally {
  std::map<std::string, std::map<std::string, int>> confusion;  // truth -> answer -> rows
  std::map<std::string, std::map<std::string, int>> by_source;  // negatives: source label -> answer -> rows
  int rows = 0, excluded = 0, malformed = 0;
};

struct Options {
  std::vector<std::string> inputs;
  std::string library;
  std::string up = "-y";
  double min_margin = -1;
  double aspect = 1;
  bool matrix = false;
  std::string dump;
  std::vector<std::string> relabel;  // SOURCE=NAME: rows whose source label is SOURCE are NAME
};

// One CSV file: every row's truth and the decoder's answer.
void evaluate_file(const fs::path& csv, const Options& opt, const gt::decode::DecodingLibrary& lib, Tally& t,
                   std::ofstream* dump) {
  std::map<std::string, std::string> mapping, source;  // class id -> our name / source label
  const fs::path map_path = csv.parent_path() / "mapping.json";
  if (fs::exists(map_path)) {
    std::ifstream m(map_path);
    const auto j = nlohmann::json::parse(m, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw gt::InputError(map_path.string(), "/", "malformed JSON");
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!it.value().contains("maps_to") || !it.value()["maps_to"].is_string())
        throw gt::InputError(map_path.string(), "/" + it.key() + "/maps_to", "expected a gesture name");
      mapping[it.key()] = it.value()["maps_to"].get<std::string>();
      source[it.key()] = it.value().value("source_label", it.key());
    }
  }
  std::ifstream in(csv);
  if (!in) throw gt::InputError(csv.string(), "", "cannot open");
  gt::decode::ReadingSettings reading{gt::decode::parse_up_axis(opt.up), opt.min_margin};
  std::string line;
  long long n = 0;
  int label_col = 0, values = 0;
  size_t width = 0;  // fields per line, from the first
  std::vector<int> coords;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto f = split(line);
    double v;
    if (coords.empty()) {  // the first line decides the layout
      bool header = false;
      for (const auto& x : f) header = header || !number(x, v);
      if (header) {
        const auto it = std::find(f.begin(), f.end(), "label");
        if (it == f.end()) throw gt::InputError(csv.string(), "line 1", "header without a 'label' column");
        label_col = int(it - f.begin());
        for (int i = 0; i < int(f.size()); ++i)
          if (i != label_col && f[i] != "sample_id") coords.push_back(i);
        if (coords.size() != 63 && coords.size() != 42)
          throw gt::InputError(csv.string(), "line 1", "expected 63 or 42 coordinate columns besides 'label'");
        values = int(coords.size());
        width = f.size();
        continue;
      }
      values = f.size() >= 64 ? 63 : 42;
      width = f.size();
      for (int i = int(f.size()) - values; i < int(f.size()); ++i) coords.push_back(i);
    }
    if (f.size() != width) {  // a corrupt line (rows run together, a cut row): counted, not scored
      ++t.malformed;
      continue;
    }
    const int per = values / 21;
    Landmarks p;
    for (int i = 0; i < 21; ++i) p[i] = Imath::V3d(0, 0, 0);
    for (int k = 0; k < values; ++k) {
      if (!number(f[coords[k]], v))
        throw gt::InputError(csv.string(), "line " + std::to_string(n),
                             "coordinate column " + std::to_string(coords[k] + 1) + ": expected a number");
      p[k / per][k % per] = v;
    }
    for (auto& q : p) {
      q.x *= opt.aspect;
      q.z *= opt.aspect;
    }
    const std::string raw = f[label_col];
    std::string truth = mapping.empty() ? raw : (mapping.count(raw) ? mapping[raw] : "exclude");
    if (truth == "exclude") {
      ++t.excluded;
      continue;
    }
    truth = our_name(truth);
    for (const auto& r : opt.relabel) {
      const size_t eq = r.find('=');
      if (eq == std::string::npos) throw gt::InputError("", "--relabel", "expected SOURCE=NAME, got '" + r + "'");
      if (r.substr(0, eq) == (source.count(raw) ? source[raw] : raw)) truth = our_name(r.substr(eq + 1));
    }
    const auto e = gt::decode::decode_snapshot(lib, p, reading);
    ++t.rows;
    ++t.confusion[truth][e.label];
    if (truth == kNegative) ++t.by_source[source.count(raw) ? source[raw] : raw][e.label];
    if (dump) {
      const auto h = gt::decode::hand_shape(p, reading.up);
      *dump << csv.parent_path().lexically_normal().filename().string() << ',' << n << ',' << truth << ','
            << (source.count(raw) ? source[raw] : raw) << ',' << e.label << ',' << e.margin << ',' << e.runner_up << ','
            << gt::decode::kThumbStateNames[int(h.states.thumb.state)] << ',' << h.states.thumb.pinch << ','
            << h.states.thumb.angle << ',' << h.states.thumb.reach << ',' << h.states.thumb.lateral << ','
            << h.fingers[0].curl * 57.29577951308232 << ',' << h.states.thumb.bend;
      for (int k = 1; k < 5; ++k)
        *dump << ',' << gt::decode::kFingerStateNames[int(h.states.fingers[k].state)] << ',' << h.states.fingers[k].x
              << ',' << h.states.fingers[k].y;
      *dump << '\n';
    }
  }
}

std::vector<fs::path> landmark_files(const fs::path& input) {
  if (!fs::is_directory(input)) return {input};
  std::vector<fs::path> out;
  for (const char* name : {"keypoint.csv", "hand_landmarks.csv", "world_landmarks.csv", "image_landmarks.csv"})
    if (fs::exists(input / name)) out.push_back(input / name);
  if (out.empty())
    throw gt::InputError(input.string(), "", "no keypoint.csv, hand_landmarks.csv or *_landmarks.csv here");
  return out;
}

double pct(int a, int b) { return b ? 100.0 * a / b : 0.0; }

struct Score {
  int gesture_rows = 0, gesture_right = 0, negatives = 0, negatives_unknown = 0;
};

Score report(const std::string& name, const Tally& t, bool matrix) {
  Score s;
  std::set<std::string> answers;
  for (const auto& [truth, row] : t.confusion)
    for (const auto& [answer, c] : row) {
      answers.insert(answer);
      if (truth == kNegative) {
        s.negatives += c;
        if (answer == gt::decode::kUnknownGesture) s.negatives_unknown += c;
      } else {
        s.gesture_rows += c;
        if (answer == truth) s.gesture_right += c;
      }
    }
  if (t.malformed) std::printf("   (%d malformed lines skipped)\n", t.malformed);
  std::printf("== %s: %d rows (%d excluded); gesture rows %d, right %.1f %%; negatives %d, unknown %.1f %%\n",
              name.c_str(), t.rows, t.excluded, s.gesture_rows, pct(s.gesture_right, s.gesture_rows), s.negatives,
              pct(s.negatives_unknown, s.negatives));
  for (const auto& [truth, row] : t.confusion) {
    int total = 0;
    std::vector<std::pair<int, std::string>> sorted;
    for (const auto& [answer, c] : row) {
      total += c;
      sorted.emplace_back(-c, answer);
    }
    std::sort(sorted.begin(), sorted.end());
    const std::string& good = truth == kNegative ? gt::decode::kUnknownGesture : truth;
    const int right = row.count(good) ? row.at(good) : 0;
    std::printf("   %-11s %5d  %5.1f %%  read as:", truth.c_str(), total, pct(right, total));
    for (size_t i = 0; i < sorted.size() && i < 4; ++i)
      std::printf(" %s %.0f%%", sorted[i].second.c_str(), pct(-sorted[i].first, total));
    std::printf("\n");
  }
  for (const auto& [src, row] : t.by_source) {
    int total = 0;
    for (const auto& [a, c] : row) total += c;
    const int unk = row.count(gt::decode::kUnknownGesture) ? row.at(gt::decode::kUnknownGesture) : 0;
    std::printf("     negative %-10s %4d  unknown %5.1f %%  read as:", src.c_str(), total, pct(unk, total));
    for (const auto& [a, c] : row)
      if (a != gt::decode::kUnknownGesture && c * 10 >= total) std::printf(" %s %.0f%%", a.c_str(), pct(c, total));
    std::printf("\n");
  }
  if (matrix) {
    std::printf("   confusion (rows: truth, columns: answer)\n   %-11s", "");
    for (const auto& a : answers) std::printf(" %9.9s", a.c_str());
    std::printf("\n");
    for (const auto& [truth, row] : t.confusion) {
      std::printf("   %-11s", truth.c_str());
      for (const auto& a : answers) std::printf(" %9d", row.count(a) ? row.at(a) : 0);
      std::printf("\n");
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Per-class accuracy, negatives and confusion of the gesture decoder on labelled landmark folders"};
  Options opt;
  app.add_option("INPUT", opt.inputs, "data set folders or CSV files (keypoint classifier or labelled landmarks)")
      ->required();
  app.add_option("--library", opt.library, "decoding library (default: models/decoding.json of this source tree)");
  app.add_option("--up", opt.up, "the input's up direction: -y for image landmarks (default), +y, ..., none")
      ->capture_default_str();
  app.add_option("--min-margin", opt.min_margin, "answers below this margin count as unknown");
  app.add_option("--aspect", opt.aspect, "scale x and z by this (image width / height)");
  app.add_option("--relabel", opt.relabel,
                 "SOURCE=NAME: score rows of source label SOURCE as NAME (e.g. a set's "
                 "thumbs-down negatives once the library has thumbs-down)");
  app.add_flag("--matrix", opt.matrix, "print the full confusion matrix");
  app.add_option("--dump", opt.dump, "write one CSV row per hand: truth, answer, margin, thumb and finger readings");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto lib =
        gt::decode::load_decoding_library(opt.library.empty() ? GT_SOURCE_DIR "/models/decoding.json" : opt.library);
    std::ofstream dump;
    if (!opt.dump.empty()) {
      dump.open(opt.dump);
      dump << "set,line,truth,source,answer,margin,runner_up,thumb,pinch,angle,reach,lateral,thumb_curl,thumb_bend";
      for (const char* f : {"index", "middle", "ring", "pinky"}) dump << ',' << f << ',' << f << "_x," << f << "_y";
      dump << '\n';
    }
    Score all;
    for (const auto& input : opt.inputs) {
      for (const auto& file : landmark_files(input)) {
        Tally t;
        evaluate_file(file, opt, lib, t, dump.is_open() ? &dump : nullptr);
        const fs::path dir = fs::path(input).lexically_normal();
        const std::string name = fs::is_directory(input)
                                     ? (dir.has_filename() ? dir.filename() : dir.parent_path().filename()).string() +
                                           "/" + file.filename().string()
                                     : file.string();
        const Score s = report(name, t, opt.matrix);
        all.gesture_rows += s.gesture_rows;
        all.gesture_right += s.gesture_right;
        all.negatives += s.negatives;
        all.negatives_unknown += s.negatives_unknown;
      }
    }
    std::printf("== all: gesture rows %d, right %.1f %%; negatives %d, unknown %.1f %%\n", all.gesture_rows,
                pct(all.gesture_right, all.gesture_rows), all.negatives, pct(all.negatives_unknown, all.negatives));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
