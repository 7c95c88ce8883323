// Per-frame gesture labels beside the frames: <folder>/labels.csv and labels.json (paper §4: what was
// rendered vs what the decoder read). Resumable: each frame's row lives in <folder>/.labels/<frame>.json;
// the merged files are rebuilt from all rows, sorted by frame, so any split into runs or order of
// frames gives the same bytes as one run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gt::formats {

struct LabelRow {
  int frame = 0;
  std::string file;           // frame file name relative to the folder ("counting.0017.exr")
  std::string gesture;        // being rendered: "one -> two" while moving, "two" while held
  std::string decoded_label;  // decoder's label at this frame ("" if none)
  bool snapshot = false;      // the decoder took a snapshot (completion detected) at this frame
  int fingers_matched = 0;    // essential fingers of decoded_label within tolerance
  bool operator==(const LabelRow&) const = default;
};

class LabelsSidecar {
 public:
  explicit LabelsSidecar(std::filesystem::path folder);

  // Writes .labels/<frame>.json atomically, then (if rebuild_merged) rebuild(). Re-recording a frame
  // replaces its row. A long run passes false for most frames and rebuilds now and then and at the end:
  // rebuild() reads every row, so rebuilding after each frame makes a run O(frames^2).
  void record(const LabelRow& row, bool rebuild_merged = true) const;

  // Rewrites labels.csv and labels.json atomically from every row in .labels/, sorted by frame.
  // Holds an flock on .labels/.lock so concurrent workers on one folder cannot lose each other's rows.
  void rebuild() const;

  // All rows in .labels/, sorted by frame. Throws InputError naming a row file that does not parse.
  std::vector<LabelRow> rows() const;

  std::filesystem::path csv_path() const { return folder_ / "labels.csv"; }
  std::filesystem::path json_path() const { return folder_ / "labels.json"; }
  std::filesystem::path row_path(int frame) const;  // folder/.labels/00000017.json

 private:
  std::filesystem::path folder_;
};

// CSV text of rows (header + one line per row, RFC 4180 quoting, "\n" line ends): exposed for tests.
std::string labels_csv(const std::vector<LabelRow>& rows);

}  // namespace gt::formats
