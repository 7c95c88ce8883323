// Data-set scenes (pipeline/dataset.h, issue 15): frames are drawn from (seed, frame) alone, so a frame is
// the same whichever frames are drawn with it; draws stay inside their ranges and cover them; gestures
// come from the list, held or along a transition; the camera sits at its drawn distance from the target
// with the drawn roll; the hand transform scales and turns about the wrist; bad sections (reversed
// ranges, zero or negative counts, unknown keys and gestures) are InputErrors naming the field.
#include "pipeline/dataset.h"

#include "common/input_error.h"
#include "common/math.h"
#include "pipeline/scene_frames.h"
#include "support/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>

namespace gt::pipeline {
namespace {

const std::string kModels = std::string(GT_SOURCE_DIR) + "/models/";

motion::GestureLibrary library() { return motion::load_gesture_library(kModels + "gestures.json"); }

DatasetSpec dataset(const std::string& text, const motion::GestureLibrary& lib) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return parse_dataset(json::root(j, "scene.json"), lib);
}
Randomize randomize(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return parse_randomize(json::root(j, "scene.json"));
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Dataset, FramesDependOnSeedAndFrameOnly) {
  const auto lib = library();
  const DatasetSpec a = dataset(R"({"frames": 500, "seed": 4, "gestures": ["one", "two", "five"],
                                    "moving_fraction": 0.5})",
                                lib);
  std::set<int> seen;
  int moving = 0;
  for (int f = 1; f <= a.frames; ++f) {
    const DatasetFrame d = dataset_frame(a, f);
    seen.insert(d.to);
    EXPECT_TRUE(d.to == lib.index_of("one") || d.to == lib.index_of("two") || d.to == lib.index_of("five"));
    if (!d.held) {
      ++moving;
      EXPECT_NE(d.from, d.to);
      EXPECT_GT(d.progress, 0);
      EXPECT_LT(d.progress, 1);
    } else {
      EXPECT_EQ(d.progress, 1);
    }
    const DatasetFrame again = dataset_frame(a, f);
    EXPECT_EQ(again.from, d.from);
    EXPECT_EQ(again.progress, d.progress);
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_NEAR(moving / 500.0, 0.5, 0.07);
  DatasetSpec b = a;
  b.seed = 5;
  int same = 0;
  for (int f = 1; f <= 100; ++f) same += dataset_frame(a, f).to == dataset_frame(b, f).to;
  EXPECT_LT(same, 60);  // another seed, another data set (1/3 agree by chance)
}

TEST(Dataset, CameraDrawsStayInTheirRanges) {
  const Randomize r = randomize(R"({"seed": 9, "camera": {"target": [0, 0.1, 0], "distance_m": [0.3, 0.5],
      "azimuth_deg": [-60, 60], "elevation_deg": [-10, 40], "roll_deg": [-20, 20], "fov_deg": [30, 40]}})");
  render::CameraDesc base;
  double dmin = 1, dmax = 0, rmin = 90, rmax = -90;
  for (int f = 1; f <= 400; ++f) {
    const render::CameraDesc c = randomized_camera(r, base, f);
    const Imath::V3d to = c.position - Imath::V3d(0, 0.1, 0);
    const double d = to.length();
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
    EXPECT_EQ(c.look_at, Imath::V3d(0, 0.1, 0));
    const double el = std::asin(to.y / d) / kDegToRad, az = std::atan2(to.x, to.z) / kDegToRad;
    EXPECT_GE(el, -10 - 1e-9);
    EXPECT_LE(el, 40 + 1e-9);
    EXPECT_GE(az, -60 - 1e-9);
    EXPECT_LE(az, 60 + 1e-9);
    EXPECT_GE(c.fov_deg, 30);
    EXPECT_LE(c.fov_deg, 40);
    // Roll: the angle between up and world +Y projected off the view axis.
    const Imath::V3d fwd = -to / d, right = fwd.cross(Imath::V3d(0, 1, 0)).normalized();
    const Imath::V3d up0 = right.cross(fwd);
    const double roll = std::atan2(-c.up.dot(right), c.up.dot(up0)) / kDegToRad;
    EXPECT_NEAR(c.up.dot(fwd), 0, 1e-12);
    rmin = std::min(rmin, roll);
    rmax = std::max(rmax, roll);
  }
  EXPECT_GE(dmin, 0.3 - 1e-12);
  EXPECT_LE(dmax, 0.5 + 1e-12);
  EXPECT_LT(dmin, 0.31);  // the draws cover the range
  EXPECT_GT(dmax, 0.49);
  EXPECT_GE(rmin, -20 - 1e-9);
  EXPECT_LE(rmax, 20 + 1e-9);
  EXPECT_LT(rmin, -18);
  EXPECT_GT(rmax, 18);
}

TEST(Dataset, HandTransformTurnsAndScalesAboutTheWrist) {
  const Randomize r = randomize(R"({"seed": 2, "hand_scale": [0.8, 1.2], "wrist_deg": [-30, 30]})");
  const Imath::V3d wrist(0.01, 0.02, 0.03), tip(0.01, 0.21, 0.03);
  for (int f = 1; f <= 50; ++f) {
    const Imath::M44d m = randomized_hand(r, wrist, f);
    EXPECT_NEAR(((wrist * m) - wrist).length(), 0, 1e-12);
    const double len = ((tip * m) - (wrist * m)).length();
    EXPECT_GE(len, 0.19 * 0.8 - 1e-12);
    EXPECT_LE(len, 0.19 * 1.2 + 1e-12);
  }
  EXPECT_EQ(randomized_hand(randomize(R"({"seed": 2})"), wrist, 3), Imath::M44d());
}

TEST(Dataset, BadSections) {
  const auto lib = library();
  EXPECT_NE(error_of([&] { dataset(R"({"frames": -3})", lib); }).find("/frames"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 0})", lib); }).find("/frames"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "gestures": ["nope"]})", lib); }).find("/gestures/0"),
            std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "gestures": []})", lib); }).find("/gestures"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "framez": 3})", lib); }).find("framez"), std::string::npos);
  EXPECT_NE(error_of([&] { dataset(R"({"frames": 5, "moving_fraction": 1.5})", lib); }).find("/moving_fraction"),
            std::string::npos);
  const std::string reversed = error_of([] { randomize(R"({"camera": {"distance_m": [0.6, 0.3]}})"); });
  EXPECT_NE(reversed.find("/camera/distance_m"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("reversed"), std::string::npos) << reversed;
  EXPECT_NE(error_of([] { randomize(R"({"camera": {"distance_m": [-1, 0.3]}})"); }).find("/camera/distance_m/0"),
            std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"camera": {"distance": [0.3, 0.6]}})"); }).find("distance"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"hand_scale": [1.1]})"); }).find("/hand_scale"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"per": "pixel"})"); }).find("/per"), std::string::npos);
  EXPECT_NE(error_of([] { randomize(R"({"albedo": [0.2, 0.8]})"); }).find("albedo"), std::string::npos);
}

TEST(Dataset, SceneFramesAreTheDrawnGestures) {
  const testing::TempDir dir("dataset-test");
  std::ofstream(dir.file("scene.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                        << R"(gestures.json", "decoding": ")" << kModels << R"(decoding.json",
    "dataset": {"frames": 40, "seed": 3, "gestures": ["one", "five", "fist"], "moving_fraction": 0.4},
    "randomize": {"seed": 1, "camera": {"distance_m": [0.3, 0.4]}},
    "render": {"resolution": [16, 16], "spp": 1}})";
  const auto scene = load_scene(dir.file("scene.json"));
  ASSERT_EQ(scene->sequence.frame_count(), 40);
  ASSERT_TRUE(camera_varies(*scene));
  const auto& g = scene->library.gestures();
  for (int f = 1; f <= 40; ++f) {
    const FrameGesture fg = scene_gesture(*scene, f);
    const DatasetFrame d = dataset_frame(*scene->dataset, f);
    EXPECT_EQ(fg.to, d.to);
    if (fg.held) {  // the held end pose is the gesture's own pose
      const BonePose want = scene->hand.skeleton.solve(g[fg.to].pose);
      const BonePose got = scene_bones(*scene, f);
      for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR((want.position[j] - got.position[j]).length(), 0, 1e-12);
    }
  }
  // "sequence" and "dataset" together are an error.
  std::ofstream(dir.file("both.json")) << R"({"hand": ")" << kModels << R"(hand-bones.glb", "gestures": ")" << kModels
                                       << R"(gestures.json", "sequence": {"gestures": ["one"]},
    "dataset": {"frames": 4}})";
  EXPECT_NE(error_of([&] { load_scene(dir.file("both.json")); }).find("/sequence"), std::string::npos);
}

}  // namespace
}  // namespace gt::pipeline
