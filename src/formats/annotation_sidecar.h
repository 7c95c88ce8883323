// Per-frame annotations beside the frames (docs/training-data.md), merged like the labels sidecar
// (formats/labels_sidecar.h): each frame's row is <folder>/.annotations/<frame:08d>.json, written
// atomically; the merged files are rebuilt from every row, sorted by frame, under an flock, so any split
// into runs or order of frames gives the same bytes:
//   annotations.coco.json  COCO keypoints (21 MediaPipe-order landmarks) plus our fields per annotation
//   keypoints.csv          wide MediaPipe layout, image-normalised x, y, z: `gesturetrace decode` reads it
//   parts.json             the bone-id AOV's label table (id -> joint and bone)
#pragma once

#include "formats/annotation_row.h"

#include <filesystem>
#include <string>
#include <vector>

namespace gt::formats {

class AnnotationSidecar {
 public:
  explicit AnnotationSidecar(std::filesystem::path folder);

  void record(const AnnotationRow& row) const;
  // Rewrites the three merged files atomically from every row in .annotations/.
  void rebuild() const;
  // All rows, sorted by frame. Throws InputError naming a row file that does not parse.
  std::vector<AnnotationRow> rows() const;

  std::filesystem::path coco_path() const { return folder_ / "annotations.coco.json"; }
  std::filesystem::path csv_path() const { return folder_ / "keypoints.csv"; }
  std::filesystem::path parts_path() const { return folder_ / "parts.json"; }
  std::filesystem::path row_path(int frame) const;

 private:
  std::filesystem::path folder_;
};

// The merged files' text from rows (exposed for tests).
std::string annotation_row_json(const AnnotationRow& row);
AnnotationRow parse_annotation_row(const std::string& text, const std::string& file);
std::string coco_json(const std::vector<AnnotationRow>& rows);
std::string keypoint_csv(const std::vector<AnnotationRow>& rows);
std::string parts_json();

// MediaPipe landmark names in order ("wrist", "thumb_cmc", ... "pinky_tip") and the 20 bones of the
// COCO skeleton, 1-based.
const std::array<const char*, kLandmarkCount>& landmark_names();

}  // namespace gt::formats
