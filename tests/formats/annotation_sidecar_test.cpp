// Annotation sidecar (formats/annotation_sidecar.h, issue 15): rows recorded in any order over several
// runs give the same merged bytes as one ordered run; a row survives its JSON round trip; the COCO file
// has every field COCO readers need (images, annotations with 21 x [x, y, v], num_keypoints, bbox, area,
// categories with names and a 1-based skeleton) with v = 0 keypoints zeroed; a broken row is named in
// the error and nothing is merged. (The CSV's layout is checked against the decoder's reader in
// tests/pipeline/annotations_test.cpp.)
#include "formats/annotation_sidecar.h"

#include "common/input_error.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace gt::formats;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

AnnotationRow sample_row(int frame) {
  AnnotationRow r;
  r.frame = frame;
  r.file = "hand." + std::to_string(frame) + ".png";
  r.width = 64;
  r.height = 48;
  r.fx = r.fy = 65.9457;
  r.cx = 32;
  r.cy = 24;
  const double rt[3][4] = {{1, 0, 0, 0}, {0, -1, 0, 0.1}, {0, 0, -1, 0.45}};
  std::copy(&rt[0][0], &rt[0][0] + 12, &r.world_to_camera[0][0]);
  for (int j = 0; j < gt::kJointCount; ++j) {
    Keypoint& k = r.joints[j];
    k.world = Imath::V3d(0.01 * j - 0.1, 0.005 * j + 0.001 * frame, 0.002 * (j % 5));
    k.camera = Imath::V3d(k.world.x, 0.1 - k.world.y, 0.45 - k.world.z);
    k.u = r.fx * k.camera.x / k.camera.z + r.cx;
    k.v = r.fy * k.camera.y / k.camera.z + r.cy;
    k.visibility = j == 24 ? KeypointVisibility::kOutside
                           : (j % 7 == 3 ? KeypointVisibility::kOccluded : KeypointVisibility::kVisible);
  }
  r.mask_box = BoxPx{10, 5, 30.5, 20};
  r.mask_pixels = 321 + frame;
  r.keypoint_box = BoxPx{12.25, 6, 20, 18};
  r.handedness = "left";
  r.from = "one";
  r.to = frame % 2 ? "two" : "one";
  r.held = frame % 2 == 0;
  r.progress = r.held ? 1.0 : frame / 13.0;
  r.decoded_label = "one";
  return r;
}

TEST(AnnotationSidecar, OrderAndRunSplitDoNotChangeBytes) {
  const gt::testing::TempDir ordered("annotations-ordered"), shuffled("annotations-shuffled");
  const fs::path a = ordered.path(), b = shuffled.path();
  std::vector<int> frames;
  for (int f = 1; f <= 9; ++f) frames.push_back(f);
  AnnotationSidecar one(a);
  for (int f : frames) one.record(sample_row(f));
  one.rebuild();
  std::shuffle(frames.begin(), frames.end(), std::mt19937(7));
  AnnotationSidecar two(b);
  for (size_t i = 0; i < frames.size(); ++i) {
    two.record(sample_row(frames[i]));
    if (i == 4) two.rebuild();  // an earlier "run" merged what it had
  }
  two.rebuild();
  for (const char* name : {"annotations.coco.json", "keypoints.csv", "parts.json"})
    EXPECT_EQ(read_all(a / name), read_all(b / name)) << name;
  EXPECT_EQ(one.rows().size(), 9u);
}

TEST(AnnotationSidecar, RowRoundTrip) {
  const AnnotationRow r = sample_row(3);
  const AnnotationRow back = parse_annotation_row(annotation_row_json(r), "row.json");
  EXPECT_EQ(annotation_row_json(back), annotation_row_json(r));
  EXPECT_NEAR(back.joints[5].u, r.joints[5].u, 1e-4);
  EXPECT_NEAR(back.joints[5].camera.z, r.joints[5].camera.z, 1e-7);
  EXPECT_EQ(back.joints[3].visibility, KeypointVisibility::kOccluded);
  EXPECT_FALSE(back.held);
}

TEST(AnnotationSidecar, CocoFields) {
  const nlohmann::json j = nlohmann::json::parse(coco_json({sample_row(1), sample_row(2)}));
  ASSERT_EQ(j.at("images").size(), 2u);
  ASSERT_EQ(j.at("annotations").size(), 2u);
  const auto& cat = j.at("categories").at(0);
  EXPECT_EQ(cat.at("keypoints").size(), 21u);
  EXPECT_EQ(cat.at("keypoints").at(0), "wrist");
  EXPECT_EQ(cat.at("keypoints").at(20), "pinky_tip");
  ASSERT_EQ(cat.at("skeleton").size(), 20u);
  for (const auto& e : cat.at("skeleton")) {
    EXPECT_GE(e.at(0).get<int>(), 1);
    EXPECT_LE(e.at(1).get<int>(), 21);
  }
  EXPECT_EQ(cat.at("skeleton").at(0), nlohmann::json::array({1, 2}));  // wrist - thumb CMC
  EXPECT_EQ(cat.at("skeleton").at(4), nlohmann::json::array({1, 6}));  // wrist - index MCP
  for (const auto& a : j.at("annotations")) {
    EXPECT_EQ(a.at("image_id"), a.at("id"));
    const auto& kp = a.at("keypoints");
    ASSERT_EQ(kp.size(), 63u);
    int labelled = 0;
    for (int i = 0; i < 21; ++i) {
      const int v = kp.at(3 * i + 2).get<int>();
      ASSERT_TRUE(v >= 0 && v <= 2);
      labelled += v > 0;
      if (v == 0) EXPECT_EQ(kp.at(3 * i).get<double>(), 0.0);
    }
    EXPECT_EQ(a.at("num_keypoints").get<int>(), labelled);
    EXPECT_EQ(a.at("keypoints").at(3 * 20 + 2), 0);  // pinky tip (WebXR 24) is outside
    EXPECT_EQ(a.at("bbox").size(), 4u);
    EXPECT_EQ(a.at("webxr").at("keypoints_2d").size(), 25u);
  }
}

TEST(AnnotationSidecar, BrokenRowIsNamed) {
  const gt::testing::TempDir broken("annotations-broken");
  const fs::path d = broken.path();
  AnnotationSidecar s(d);
  s.record(sample_row(1));
  std::ofstream(d / ".annotations" / "00000002.json") << "{\"frame\": 2}";
  try {
    s.rebuild();
    FAIL() << "no error";
  } catch (const gt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("00000002.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(s.coco_path()));
}

}  // namespace
