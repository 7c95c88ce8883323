// Real MediaPipe hands (hand-kinematics.md section 9; paper section 6 future work): the six samples in
// /work/shared/data/mediapipe-hands, 3-D world landmarks and 2-D image landmarks, decode to their labels.
// Six samples are a smoke test of real input, not an accuracy figure.
#include "decode/landmark_csv.h"
#include "decode/stream_decoder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace gt::decode;

namespace {

// The sample files label "peace" what the libraries call "two".
std::string library_name(const std::string& label) { return label == "peace" ? "two" : label; }

void decode_file(const std::string& name, double aspect) {
  const std::string path = std::string(GT_SHARED_DIR) + "/data/mediapipe-hands/" + name;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "real MediaPipe samples not present: " << path;
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  std::ifstream in(path);
  LandmarkCsvReader reader(in, path);
  ASSERT_EQ(reader.passthrough_names().size(), 2u);
  LandmarkRow row;
  int rows = 0;
  while (reader.next(row)) {
    for (auto& p : row.points) {
      p.x *= aspect;
      p.z *= aspect;
    }
    const DecodeEvent e = decode_snapshot(lib, row.points);
    EXPECT_EQ(e.label, library_name(row.passthrough[0])) << name << " " << row.passthrough[1];
    EXPECT_GE(e.fingers_matched, 4);
    ++rows;
  }
  EXPECT_EQ(rows, 6);
}

}  // namespace

TEST(RealHands, WorldLandmarksDecodeToTheirLabels) { decode_file("world_landmarks.csv", 1.0); }

TEST(RealHands, ImageLandmarksDecodeToTheirLabels) {
  // The source images' sizes are not in the samples; square pixels and aspect 1 are assumed (README).
  decode_file("image_landmarks.csv", 1.0);
}
