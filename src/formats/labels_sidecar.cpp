// Labels sidecar (see labels_sidecar.h): per-frame JSON rows merged into sorted CSV/JSON files.
#include "formats/labels_sidecar.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "formats/atomic_file.h"
#include "formats/folder_lock.h"
#include "formats/row_files.h"

namespace gt::formats {
namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json to_json(const LabelRow& r) {
  nlohmann::ordered_json j;
  j["frame"] = r.frame;
  j["file"] = r.file;
  j["gesture"] = r.gesture;
  j["decoded_label"] = r.decoded_label;
  j["snapshot"] = r.snapshot;
  j["fingers_matched"] = r.fingers_matched;
  return j;
}

LabelRow from_json(const nlohmann::json& j, const fs::path& file) {
  LabelRow r;
  const auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.contains(name)) throw InputError(file.string(), std::string("/") + name, "missing field");
    return j.at(name);
  };
  try {
    r.frame = field("frame").get<int>();
    r.file = field("file").get<std::string>();
    r.gesture = field("gesture").get<std::string>();
    r.decoded_label = field("decoded_label").get<std::string>();
    r.snapshot = field("snapshot").get<bool>();
    r.fingers_matched = field("fingers_matched").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "", std::string("bad label row: ") + e.what());
  }
  return r;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

LabelsSidecar::LabelsSidecar(fs::path folder) : folder_(std::move(folder)) {}

fs::path LabelsSidecar::row_path(int frame) const { return row_file_path(folder_ / ".labels", frame); }

std::string labels_csv(const std::vector<LabelRow>& rows) {
  std::string s = "frame,file,gesture,decoded_label,snapshot,fingers_matched\n";
  for (const auto& r : rows) {
    s += std::to_string(r.frame) + "," + csv_field(r.file) + "," + csv_field(r.gesture) + "," +
         csv_field(r.decoded_label) + "," + (r.snapshot ? "yes" : "no") + "," + std::to_string(r.fingers_matched) +
         "\n";
  }
  return s;
}

void LabelsSidecar::record(const LabelRow& row, bool rebuild_merged) const {
  write_row_file(folder_ / ".labels", row.frame, to_json(row).dump(1) + "\n");
  if (rebuild_merged) rebuild();
}

std::vector<LabelRow> LabelsSidecar::rows() const {
  std::vector<LabelRow> rows;
  for (const auto& [path, text] : read_row_files(folder_ / ".labels")) {
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw InputError(path.string(), "", "label row is not a JSON object");
    rows.push_back(from_json(j, path));
  }
  std::sort(rows.begin(), rows.end(), [](const LabelRow& a, const LabelRow& b) { return a.frame < b.frame; });
  return rows;
}

void LabelsSidecar::rebuild() const {
  std::error_code ec;
  fs::create_directories(folder_ / ".labels", ec);
  FolderLock lock(folder_ / ".labels" / ".lock");
  const std::vector<LabelRow> all = rows();
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const auto& r : all) arr.push_back(to_json(r));
  write_text_atomically(csv_path(), labels_csv(all));
  write_text_atomically(json_path(), arr.dump(1) + "\n");
}

}  // namespace gt::formats
