// Landmark CSV reader (see landmark_csv.h): wide MediaPipe rows and the long per-joint motion CSV.
#include "decode/landmark_csv.h"

#include "common/input_error.h"
#include "common/input_policy.h"
#include "common/printable.h"
#include "decode/landmark_order.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace gt::decode {
namespace {

constexpr int kValues = 3 * kLandmarks;    // x, y, z per landmark
constexpr int kValues2d = 2 * kLandmarks;  // x, y per landmark (the keypoint-classifier layout)
const std::array<const char*, 7> kLongHeader = {"frame", "from_gesture", "to_gesture", "joint", "x", "y", "z"};

bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  while (*end == ' ' || *end == '\t') ++end;
  return end != begin && *end == '\0' && errno != ERANGE;
}

std::string value_name(int i, int per_landmark) {
  return std::string(1, "xyz"[i % per_landmark]) + std::to_string(i / per_landmark);
}

bool named(const std::vector<std::string>& fields, const char* name) {
  for (const auto& f : fields)
    if (f == name) return true;
  return false;
}

}  // namespace

LandmarkCsvReader::LandmarkCsvReader(std::istream& in, std::string file) : in_(in), file_(std::move(file)) {
  if (!read_fields(fields_)) fail(1, "empty file: expected landmark rows");
  bool is_long = fields_.size() >= kLongHeader.size();
  for (size_t i = 0; is_long && i < kLongHeader.size(); ++i) is_long = fields_[i] == kLongHeader[i];
  columns_ = fields_.size();
  if (is_long) {
    long_format_ = true;
    passthrough_names_ = {"frame", "from_gesture", "to_gesture"};
    return;
  }
  // Layout: 63 values x0,y0,z0..x20,y20,z20, or the keypoint-classifier's 42 values x0,y0..x20,y20 (no
  // depth). A header says which by its names (z0 present or not); without one, 63 or more trailing numbers
  // are 3-D and 42..62 are 2-D (a 2-D file with 21 or more numeric pass-through columns must name them).
  size_t numeric = 0;
  double v;
  while (numeric < columns_ && parse_number(fields_[columns_ - 1 - numeric], v)) ++numeric;
  const bool header = numeric < size_t(kValues2d);
  if (columns_ < size_t(kValues2d))
    fail(line_, "too few columns: expected at least 42 (x0,y0 .. x20,y20) or 63 (x0,y0,z0 .. x20,y20,z20), got " +
                    std::to_string(columns_));
  if (header) {
    values_ = named(fields_, "z0")          ? kValues
              : named(fields_, "x0")        ? kValues2d
              : columns_ >= size_t(kValues) ? kValues
                                            : kValues2d;
  } else {
    values_ = numeric >= size_t(kValues) ? kValues : kValues2d;
  }
  if (columns_ < size_t(values_))
    fail(line_, "too few columns: expected at least 63 (x0,y0,z0 .. x20,y20,z20), got " + std::to_string(columns_));
  const size_t lead = columns_ - values_;
  if (header) {
    passthrough_names_.assign(fields_.begin(), fields_.begin() + lead);
  } else {
    for (size_t i = 0; i < lead; ++i) passthrough_names_.push_back("column" + std::to_string(i + 1));
    pending_ = fields_;
    pending_line_ = line_;
    has_pending_ = true;
  }
}

void LandmarkCsvReader::fail(long long line, const std::string& what) const {
  throw InputError(file_, "line " + std::to_string(line), what);
}

bool LandmarkCsvReader::read_fields(std::vector<std::string>& fields) {
  // Lines are read with a bound (issue 18): a file without newlines cannot grow memory without limit;
  // the decoder keeps only the current row.
  const InputLimits& limits = policy().limits;
  std::streambuf* buf = in_.rdbuf();
  while (true) {
    text_.clear();
    bool any = false;
    for (int c = buf ? buf->sbumpc() : EOF; c != EOF; c = buf->sbumpc()) {
      any = true;
      if (c == '\n') break;
      if (static_cast<int64_t>(text_.size()) >= limits.csv_line_bytes)
        fail(line_ + 1, "line longer than " + std::to_string(limits.csv_line_bytes) + " bytes exceeds the " +
                            limit_hint("csv_line_kb"));
      text_ += static_cast<char>(c);
    }
    if (!any) {
      in_.setstate(std::ios::eofbit);
      break;
    }
    ++line_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    if (text_.find_first_not_of(" \t") == std::string::npos) continue;
    fields.clear();
    size_t start = 0;
    while (true) {
      const size_t comma = text_.find(',', start);
      if (static_cast<int64_t>(fields.size()) >= limits.csv_columns)
        fail(line_,
             "more than " + std::to_string(limits.csv_columns) + " fields exceeds the " + limit_hint("csv_columns"));
      fields.emplace_back(text_, start, comma == std::string::npos ? std::string::npos : comma - start);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return true;
  }
  return false;
}

double LandmarkCsvReader::number(const std::string& text, const std::string& column) const {
  double v;
  if (!parse_number(text, v)) fail(line_, "column " + column + ": expected a number, got " + quote(text));
  if (!std::isfinite(v)) fail(line_, "column " + column + ": expected a finite number, got " + quote(text));
  return v;
}

bool LandmarkCsvReader::next(LandmarkRow& row) { return long_format_ ? next_long(row) : next_wide(row); }

bool LandmarkCsvReader::next_wide(LandmarkRow& row) {
  if (has_pending_) {
    fields_.swap(pending_);
    has_pending_ = false;
  } else if (!read_fields(fields_)) {
    return false;
  }
  if (fields_.size() != columns_)
    fail(line_, "expected " + std::to_string(columns_) + " columns, got " + std::to_string(fields_.size()));
  const size_t lead = columns_ - values_;
  const int per = values_ / kLandmarks;
  row.line = line_;
  row.passthrough.assign(fields_.begin(), fields_.begin() + lead);
  for (int i = 0; i < kLandmarks; ++i) row.points[i].z = 0;  // 2-D: no depth (the decoder reads it as planar)
  for (int i = 0; i < values_; ++i) row.points[i / per][i % per] = number(fields_[lead + i], value_name(i, per));
  return true;
}

bool LandmarkCsvReader::next_long(LandmarkRow& row) {
  std::array<bool, kLandmarks> seen{};
  std::string frame;
  bool started = false;
  while (true) {
    if (!has_pending_) {
      if (!read_fields(pending_)) break;
      pending_line_ = line_;
      has_pending_ = true;
      if (pending_.size() != columns_)
        fail(line_, "expected " + std::to_string(columns_) + " columns, got " + std::to_string(pending_.size()));
    }
    if (started && pending_[0] != frame) break;  // the next frame begins: keep this row for later
    if (!started) {
      started = true;
      frame = pending_[0];
      row.line = pending_line_;
      row.passthrough.assign(pending_.begin(), pending_.begin() + 3);
    }
    has_pending_ = false;
    const std::string& joint = pending_[3];
    int landmark = -2;
    for (const auto& j : kWebXrJoints)
      if (j.name == joint) landmark = j.landmark;
    if (landmark == -2) fail(line_, "column joint: unknown WebXR joint " + quote(joint));
    if (landmark < 0) continue;  // finger metacarpal base: no MediaPipe landmark
    if (seen[landmark]) fail(line_, "frame " + quote(frame) + ": joint " + quote(joint) + " given twice");
    seen[landmark] = true;
    for (int k = 0; k < 3; ++k) row.points[landmark][k] = number(pending_[4 + k], kLongHeader[4 + k]);
  }
  if (!started) return false;
  for (int i = 0; i < kLandmarks; ++i)
    if (!seen[i]) {
      std::string name;
      for (const auto& j : kWebXrJoints)
        if (j.landmark == i) name = j.name;
      fail(row.line, "frame " + quote(frame) + " lacks joint '" + name + "'");
    }
  return true;
}

}  // namespace gt::decode
