// Streaming reader of landmark CSV files for the decoder (paper section 6 future work: real tracker input).
// Two layouts: wide, one hand per row, 63 columns x0,y0,z0..x20,y20,z20 in MediaPipe order (or 42 columns
// x0,y0..x20,y20 without depth: the MediaPipe "keypoint classifier" CSV, z read as 0) after optional
// pass-through columns, header optional; long, the `gesturetrace motion` output, header
// frame,from_gesture,to_gesture,joint,x,y,z[,...], one row per WebXR joint per minor frame (the four finger
// metacarpal bases have no landmark and are dropped). Constant memory; errors name file and line.
#pragma once

#include "decode/landmarks.h"

#include <istream>
#include <string>
#include <vector>

namespace gt::decode {

struct LandmarkRow {
  Landmarks points;
  std::vector<std::string> passthrough;  // leading columns (wide) or frame, from_gesture, to_gesture (long)
  long long line = 0;                    // 1-based line where this hand starts
};

class LandmarkCsvReader {
 public:
  // Reads the first line to tell the layout (and whether a wide file has a header). Throws
  // gt::InputError(file, "line N", what) here and in next() on ragged rows, non-numbers, non-finite values,
  // too few columns, unknown or repeated joints, incomplete frames.
  LandmarkCsvReader(std::istream& in, std::string file);

  // The next hand; false at the end of the file.
  bool next(LandmarkRow& row);

  bool long_format() const { return long_format_; }
  bool planar_layout() const { return values_ == 2 * kLandmarks; }  // 42 values per row, no z
  const std::vector<std::string>& passthrough_names() const { return passthrough_names_; }

 private:
  bool read_fields(std::vector<std::string>& fields);  // next non-blank line, split on ','
  bool next_wide(LandmarkRow& row);
  bool next_long(LandmarkRow& row);
  double number(const std::string& text, const std::string& column) const;
  [[noreturn]] void fail(long long line, const std::string& what) const;

  std::istream& in_;
  std::string file_;
  bool long_format_ = false;
  size_t columns_ = 0;
  int values_ = 3 * kLandmarks;
  std::vector<std::string> passthrough_names_;
  std::vector<std::string> fields_, pending_;
  bool has_pending_ = false;
  long long line_ = 0, pending_line_ = 0;
  std::string text_;
};

}  // namespace gt::decode
