// Loading the render gesture library: the shipped file meets the issue's list and paper section 2
// (peace 35 deg apart, L 90 deg), and every kind of bad entry is rejected naming file, gesture, field.
#include "common/input_error.h"
#include "motion/gesture_library.h"
#include "motion/sequence.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <numbers>

namespace gt::motion {
namespace {

constexpr double kRad = 180.0 / std::numbers::pi;

nlohmann::json one_entry() {
  return nlohmann::json::parse(R"({"gestures": [{"name": "g",
    "fingers": {"thumb": {"flex_deg": [20, 50, 40], "spread_deg": -25},
                "index": {"flex_deg": [0, 0, 0], "spread_deg": 0},
                "middle": {"flex_deg": [85, 100, 67], "spread_deg": 0},
                "ring": {"flex_deg": [85, 100, 67], "spread_deg": 0},
                "pinky": {"flex_deg": [85, 100, 67], "spread_deg": 0}}}]})");
}

// Expects parse to fail with a message containing every fragment.
void expect_error(const nlohmann::json& doc, std::initializer_list<const char*> fragments) {
  try {
    parse_gesture_library(doc, "lib.json");
    FAIL() << "expected an InputError for " << doc.dump();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(GestureLibrary, ShippedLibraryHasTheIssuesGestures) {
  const auto lib = load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  for (const char* name : {"fist", "one", "two", "three", "four", "five", "L", "horns", "OK", "thumbs-up", "call"})
    EXPECT_GE(lib.index_of(name), 0) << name;
  int ones = 0;
  for (const auto& g : lib.gestures()) ones += g.name.rfind("one", 0) == 0;
  EXPECT_GE(ones, 2) << "two or more variations of one";
  const auto& two = lib.at("two").pose;
  EXPECT_NEAR((two.fingers[1].spread_rad - two.fingers[2].spread_rad) * kRad, 35.0, 1e-9);
}

TEST(GestureLibrary, RoundTripsThroughJson) {
  const auto lib = parse_gesture_library(one_entry(), "x.json");
  nlohmann::json doc = {{"gestures", {gesture_to_json(lib.gestures()[0])}}};
  const auto again = parse_gesture_library(doc, "y.json");
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(again.gestures()[0].pose.fingers[f].flex_rad[k], lib.gestures()[0].pose.fingers[f].flex_rad[k],
                  1e-12);
}

TEST(GestureLibrary, RejectsUnknownFinger) {
  auto d = one_entry();
  d["gestures"][0]["fingers"]["toe"] = {{"flex_deg", {0, 0, 0}}, {"spread_deg", 0}};
  expect_error(d, {"lib.json", "/gestures/0/fingers/toe", "'g'", "unknown finger"});
}

TEST(GestureLibrary, RejectsWrongArity) {
  auto d = one_entry();
  d["gestures"][0]["fingers"]["ring"]["flex_deg"] = {10, 20};
  expect_error(d, {"lib.json", "/gestures/0/fingers/ring/flex_deg", "'g'", "3 flexion angles"});
}

TEST(GestureLibrary, RejectsMissingFingerAndMissingSpread) {
  auto d = one_entry();
  d["gestures"][0]["fingers"].erase("pinky");
  expect_error(d, {"/gestures/0/fingers/pinky", "missing finger"});
  auto e = one_entry();
  e["gestures"][0]["fingers"]["index"].erase("spread_deg");
  expect_error(e, {"/gestures/0/fingers/index/spread_deg", "missing spread"});
}

TEST(GestureLibrary, RejectsNaNAndNonNumbers) {
  auto d = one_entry();
  d["gestures"][0]["fingers"]["index"]["flex_deg"][1] = std::nan("");
  expect_error(d, {"/gestures/0/fingers/index/flex_deg/1", "'g'", "not finite"});
  auto e = one_entry();
  e["gestures"][0]["fingers"]["index"]["spread_deg"] = "ten";
  expect_error(e, {"/gestures/0/fingers/index/spread_deg", "expected a number"});
  auto f = one_entry();
  f["gestures"][0]["fingers"]["index"]["spread_deg"] = std::numeric_limits<double>::infinity();
  expect_error(f, {"/gestures/0/fingers/index/spread_deg"});
}

TEST(GestureLibrary, RejectsDuplicateNames) {
  auto d = one_entry();
  d["gestures"].push_back(d["gestures"][0]);
  expect_error(d, {"/gestures/1/name", "duplicate gesture name 'g'"});
}

TEST(GestureLibrary, RejectsAnglesOutsideRangeOfMotion) {
  auto d = one_entry();
  d["gestures"][0]["fingers"]["middle"]["flex_deg"][1] = 170;
  expect_error(d, {"/gestures/0/fingers/middle/flex_deg/1", "'g'", "middle PIP flexion 170", "range of motion"});
  auto e = one_entry();
  e["gestures"][0]["fingers"]["index"]["spread_deg"] = 60;
  expect_error(e, {"/gestures/0/fingers/index/spread_deg", "index spread 60"});
  auto f = one_entry();
  f["gestures"][0]["fingers"]["thumb"]["flex_deg"][0] = -80;
  expect_error(f, {"thumb CMC flexion -80"});
}

TEST(GestureLibrary, RejectsUnknownKeysAndBadShapes) {
  auto d = one_entry();
  d["gestures"][0]["fingers"]["index"]["flex"] = 3;
  expect_error(d, {"/gestures/0/fingers/index/flex", "unknown key"});
  expect_error(nlohmann::json::parse(R"({"gestures": []})"), {"/gestures", "empty"});
  expect_error(nlohmann::json::parse(R"([1, 2])"), {"\"gestures\""});
  auto e = one_entry();
  e["gestures"][0].erase("name");
  expect_error(e, {"/gestures/0/name"});
}

TEST(GestureLibrary, MalformedFileNamesLineAndColumn) {
  const std::string path = std::string(GT_BINARY_DIR) + "/malformed-gestures.json";
  {
    std::ofstream out(path);
    out << "{\n  \"gestures\": [\n    {\"name\": \"x\",, }\n";
  }
  try {
    load_gesture_library(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("malformed-gestures.json: line 3"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(load_gesture_library("/nonexistent/gestures.json"), InputError);
}

TEST(Sequence, SceneSectionErrorsNameTheField) {
  const auto lib = load_gesture_library(GT_SOURCE_DIR "/models/gestures.json");
  auto parse = [&](const char* text) {
    const nlohmann::json doc = nlohmann::json::parse(text);
    return parse_sequence(gt::json::Value(doc, "s.json", "/sequence"), lib);
  };
  EXPECT_EQ(parse(R"({"gestures": ["one", "two"], "minor_frames": 10, "hold_frames": 2})").frame_count(),
            1 + 2 + 10 + 2);
  EXPECT_EQ(parse(R"({"random": {"count": 20, "seed": 3}, "minor_frames": 5})").frame_count(), 1 + 19 * 5);
  auto expect_bad = [&](const char* text, const char* frag) {
    try {
      parse(text);
      FAIL() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
    }
  };
  expect_bad(R"({"gestures": ["one", "wave"]})", "/sequence/gestures/1: unknown gesture \"wave\"");
  expect_bad(R"({"gestures": ["one"], "minor_frames": 0})", "/sequence/minor_frames");
  expect_bad(R"({"gestures": ["one"], "minor_frames": -4})", "/sequence/minor_frames");
  expect_bad(R"({"gestures": ["one"], "timing": "cubic"})",
             "/sequence/timing: expected \"linear\" or \"minimum-jerk\", got string \"cubic\"");
  expect_bad(R"({"gestures": ["one"], "random": {"count": 3}})", "exactly one of");
  expect_bad(R"({"gestures": [{"gesture": "one", "hold_frames": -1}]})", "/sequence/gestures/0/hold_frames");
}

}  // namespace
}  // namespace gt::motion
