// Real MediaPipe hands (docs/reference/hand-kinematics.md section 9; paper section 6 future work): the six samples in
// /work/shared/data/mediapipe-hands, 3-D world landmarks and 2-D image landmarks, decode to their labels.
// Six samples are a smoke test of real input, not an accuracy figure.
#include "decode/landmark_csv.h"
#include "decode/stream_decoder.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <map>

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

namespace {

struct SetScore {
  int gestures = 0, right = 0, negatives = 0, unknown = 0;
};

// One keypoint-classifier set (class id + 42 numbers, mapping.json): decode --static with image up (-y).
SetScore score_keypoint_set(const std::string& dir) {
  std::ifstream m(dir + "/mapping.json");
  const auto mapping = nlohmann::json::parse(m);
  std::map<std::string, std::string> truth;
  for (auto it = mapping.begin(); it != mapping.end(); ++it) {
    std::string t = it.value()["maps_to"].get<std::string>();
    if (t == "like") t = "thumbs-up";
    if (t == "ok") t = "OK";
    truth[it.key()] = t;
  }
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  // The sources hold a few corrupt lines (two rows run together): the reader rejects such a file as a
  // whole, so the test keeps only lines of 43 fields and counts the others.
  std::ifstream file(dir + "/keypoint.csv");
  std::stringstream in;
  std::string line;
  int dropped = 0;
  while (std::getline(file, line)) {
    if (std::count(line.begin(), line.end(), ',') == 42)
      in << line << '\n';
    else
      dropped += !line.empty();
  }
  EXPECT_LE(dropped, 2) << dir;
  LandmarkCsvReader reader(in, dir + "/keypoint.csv");
  EXPECT_TRUE(reader.planar_layout());
  SetScore s;
  LandmarkRow row;
  while (reader.next(row)) {
    const auto t = truth.find(row.passthrough[0]);
    if (t == truth.end() || t->second == "exclude") continue;
    const std::string label = decode_snapshot(lib, row.points, ReadingSettings{Imath::V3d(0, -1, 0), -1}).label;
    if (t->second == "other") {
      ++s.negatives;
      s.unknown += label == kUnknownGesture;
    } else {
      ++s.gestures;
      s.right += label == t->second;
    }
  }
  return s;
}

}  // namespace

TEST(RealHands, KeypointSetsOfManyPeople) {
  // The 2-D keypoint sets of ../shared/data/gesture-keypoints (README "Accuracy on real hands"): per set,
  // bounds are the measured figures less 3 points, so a change that loses accuracy on real hands fails
  // here. Over all sets, negatives are held to issue 16's target (60 % unknown; measured 64.9 %); gesture
  // rows to the measurement less 2 points (89.8 %: the 90 % target is not met, README).
  const std::string root = std::string(GT_SHARED_DIR) + "/data/gesture-keypoints";
  if (!std::filesystem::exists(root)) GTEST_SKIP() << "keypoint data sets not present: " << root;
  struct Bound {
    const char* set;
    double gestures, negatives;  // minimum % right, minimum % of negatives unknown (-1: none)
  };
  SetScore all;
  for (const Bound& b : {Bound{"amnxd_8", 89, -1}, Bound{"bubupenguin_6", 89, -1}, Bound{"cfela_asl_digits", 93, 91},
                         Bound{"guestchoop_5", 90, -1}, Bound{"kelhuynh_asl", 94, 53},
                         Bound{"ksackvil_trackpad", 77, 76}, Bound{"sesaymb_counting", 61, -1}}) {
    const std::string dir = root + "/" + b.set;
    if (!std::filesystem::exists(dir + "/keypoint.csv")) continue;
    const SetScore s = score_keypoint_set(dir);
    std::printf("[ %s ] %d gesture rows %.1f %% right; %d negatives %.1f %% unknown\n", b.set, s.gestures,
                100.0 * s.right / std::max(1, s.gestures), s.negatives, 100.0 * s.unknown / std::max(1, s.negatives));
    EXPECT_GE(s.right, b.gestures / 100 * s.gestures) << b.set;
    if (b.negatives >= 0) {
      EXPECT_GE(s.unknown, b.negatives / 100 * s.negatives) << b.set;
    }
    all.gestures += s.gestures;
    all.right += s.right;
    all.negatives += s.negatives;
    all.unknown += s.unknown;
  }
  std::printf("[ all 2-D sets ] %d gesture rows %.1f %% right; %d negatives %.1f %% unknown\n", all.gestures,
              100.0 * all.right / std::max(1, all.gestures), all.negatives,
              100.0 * all.unknown / std::max(1, all.negatives));
  if (all.gestures < 10000) GTEST_SKIP() << "not every shared keypoint set is present: totals not checked";
  EXPECT_GE(all.unknown, 0.60 * all.negatives);
  EXPECT_GE(all.right, 0.878 * all.gestures);
}
