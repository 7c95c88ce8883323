// Decoding-library loader (paper sections 4-5): ordering by essential-finger count and every load error.
#include "common/input_error.h"
#include "decode/decoding_library.h"
#include "decode/finger_states.h"

#include <gtest/gtest.h>

#include <string>

using namespace gt::decode;

namespace {

// Expects parse to throw InputError whose pointer is `where` and whose message mentions `what`.
void expect_error(const std::string& json, const std::string& where, const std::string& what) {
  try {
    parse_decoding_library(json, "lib.json");
    ADD_FAILURE() << "accepted: " << json;
  } catch (const gt::InputError& e) {
    EXPECT_EQ(e.file(), "lib.json");
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

std::string one_gesture(const std::string& body) { return R"({"gestures": [)" + body + "]}"; }

}  // namespace

TEST(DecodingLibrary, DefaultLoadsOrderedByEssentialCount) {
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  ASSERT_GE(lib.gestures.size(), 11u);
  for (size_t i = 1; i < lib.gestures.size(); ++i)
    EXPECT_LE(lib.gestures[i - 1].essential_count, lib.gestures[i].essential_count);
  for (const char* name : {"fist", "one", "two", "three", "four", "five", "L", "horns", "OK", "thumbs-up", "call"}) {
    bool found = false;
    for (const auto& g : lib.gestures) found = found || g.name == name;
    EXPECT_TRUE(found) << name;
  }
  EXPECT_EQ(lib.group_begin[6], int(lib.gestures.size()));
}

TEST(DecodingLibrary, StableWithinCountAndGroupsIndexed) {
  const DecodingLibrary lib = parse_decoding_library(one_gesture(R"(
    {"name": "b2", "tolerance_deg": 10, "essential": {"index": {"curl_deg": 0}, "middle": {"curl_deg": 0}}},
    {"name": "a1", "tolerance_deg": 10, "essential": {"ring": {"curl_deg": 0}}},
    {"name": "c2", "tolerance_deg": 10, "essential": {"thumb": {"curl_deg": 0}, "pinky": {"curl_deg": 0}}},
    {"name": "d5", "tolerance_deg": 10, "pinch": {"max": 0.3},
     "essential": {"middle": {"curl_deg": 0}, "ring": {"curl_deg": 0}, "pinky": {"curl_deg": 0}}},
    {"name": "e1", "tolerance_deg": 10, "essential": {"index": {"flex_deg": [0, null, 5]}}})"),
                                                     "lib.json");
  ASSERT_EQ(lib.gestures.size(), 5u);
  const char* order[] = {"a1", "e1", "b2", "c2", "d5"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(lib.gestures[i].name, order[i]);
  EXPECT_EQ(lib.gestures[4].essential_count, 5);  // pinch makes thumb and index essential
  EXPECT_EQ(lib.group_begin[1], 0);
  EXPECT_EQ(lib.group_begin[2], 2);
  EXPECT_EQ(lib.group_begin[3], 4);
  EXPECT_EQ(lib.group_begin[5], 4);
  EXPECT_EQ(lib.group_begin[6], 5);
  EXPECT_FALSE(lib.gestures[1].fingers[1]->flex[1].has_value());  // null = joint free
}

TEST(DecodingLibrary, RejectsMalformedJson) { expect_error(R"({"gestures": [)", "line 1 column 15", "invalid JSON"); }

TEST(DecodingLibrary, RejectsMissingGestures) {
  expect_error(R"({"gesture": []})", "/gesture", "unknown key \"gesture\" (allowed: description, gestures)");
  expect_error(R"({"gestures": []})", "/gestures", "non-empty array");
  expect_error(R"([1, 2])", "/", "JSON object");
}

TEST(DecodingLibrary, RejectsUnknownFinger) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"toe": {"curl_deg": 0}}})"),
               "/gestures/0/essential/toe", "unknown finger");
}

TEST(DecodingLibrary, RejectsUnknownField) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"curls": 0}}})"),
               "/gestures/0/essential/index/curls", "unknown key \"curls\"");
}

TEST(DecodingLibrary, RejectsWrongArity) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"flex_deg": [0, 0]}}})"),
               "/gestures/0/essential/index/flex_deg", "array of 3");
}

TEST(DecodingLibrary, RejectsNonNumbersAndOutOfRange) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"curl_deg": "NaN"}}})"),
               "/gestures/0/essential/index/curl_deg", "expected a number");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"flex_deg": [0, 400, 0]}}})"),
               "/gestures/0/essential/index/flex_deg/1", "expected a number in [-180, 180] deg, got 400");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": -1, "essential": {"index": {"curl_deg": 0}}})"),
               "/gestures/0/tolerance_deg", "expected a number in [1e-06, 360] deg, got -1");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 1e999, "essential": {"index": {"curl_deg": 0}}})"),
               "line 1 column 46", "invalid JSON");  // nlohmann rejects the overflow while parsing
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"pinky": {"gap_deg": 10}}})"),
               "/gestures/0/essential/pinky/gap_deg", "no neighbour");
}

TEST(DecodingLibrary, RejectsDuplicateNames) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"curl_deg": 0}}},
                              {"name": "x", "tolerance_deg": 10, "essential": {"ring": {"curl_deg": 0}}})"),
               "/gestures/1/name", "duplicate");
}

TEST(DecodingLibrary, RejectsGestureWithoutEssentialFingersOrTolerance) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {}})"), "/gestures/0/essential",
               "at least one essential finger");
  expect_error(one_gesture(R"({"name": "x", "essential": {"index": {"curl_deg": 0}}})"), "/gestures/0/tolerance_deg",
               "missing");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {}}})"),
               "/gestures/0/essential/index", "at least one of");
  expect_error(one_gesture(R"({"name": "unknown", "tolerance_deg": 10, "essential": {"index": {"curl_deg": 0}}})"),
               "/gestures/0/name", "no-match");
}

TEST(DecodingLibrary, MissingFileIsInputError) {
  EXPECT_THROW(load_decoding_library("/nonexistent/decoding.json"), gt::InputError);
}

TEST(DecodingLibrary, StatePointingAndLabelKeys) {
  const DecodingLibrary lib =
      parse_decoding_library(one_gesture(
                                 R"({"name": "down", "label": "thumbs-down", "tolerance_deg": 10,
          "essential": {"thumb": {"state": "out", "pointing": "down", "pointing_tolerance_deg": 30},
                        "index": {"state": ["curled", "hooked"]}}})"),
                             "lib.json");
  ASSERT_EQ(lib.gestures.size(), 1u);
  const DecodingGesture& g = lib.gestures[0];
  EXPECT_EQ(g.label, "thumbs-down");
  EXPECT_EQ(g.fingers[0]->state_mask, 1u << int(ThumbState::Out));
  EXPECT_EQ(g.fingers[1]->state_mask, (1u << int(FingerState::Curled)) | (1u << int(FingerState::Hooked)));
  ASSERT_TRUE(g.fingers[0]->pointing.has_value());
  EXPECT_EQ(*g.fingers[0]->pointing, Pointing::Down);
  EXPECT_NEAR(g.fingers[0]->pointing_tolerance, 30 * 3.14159265358979 / 180, 1e-12);
  EXPECT_TRUE(lib.uses_states);
}

TEST(DecodingLibrary, RefinesIsStructural) {
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  auto at = [&](const std::string& n) {
    for (size_t i = 0; i < lib.gestures.size(); ++i)
      if (lib.gestures[i].name == n) return int(i);
    return -1;
  };
  EXPECT_TRUE(lib.gestures[at("five")].refines[at("four")]);
  EXPECT_TRUE(lib.gestures[at("L")].refines[at("one")]);
  EXPECT_TRUE(lib.gestures[at("thumbs-down")].refines[at("thumbs-up")]);
  EXPECT_FALSE(lib.gestures[at("thumbs-up")].refines[at("thumbs-down")]);
  EXPECT_FALSE(lib.gestures[at("two")].refines[at("horns")]);
  EXPECT_FALSE(lib.gestures[at("four")].refines[at("five")]);
}

TEST(DecodingLibrary, RejectsBadStatePointingAndLabel) {
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"state": "bent"}}})"),
               "/gestures/0/essential/index/state", "unknown state \"bent\"");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"thumb": {"state": "straight"}}})"),
               "/gestures/0/essential/thumb/state", "expected one of: out, alongside, across, touching");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"state": []}}})"),
               "/gestures/0/essential/index/state", "non-empty array");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"state": ["curled", 3]}}})"),
               "/gestures/0/essential/index/state/1", "expected a state name");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10, "essential": {"index": {"pointing": "left"}}})"),
               "/gestures/0/essential/index/pointing", "\"up\", \"down\" or \"sideways\"");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10,
                               "essential": {"index": {"state": "curled", "pointing_tolerance_deg": 20}}})"),
               "/gestures/0/essential/index/pointing_tolerance_deg", "without \"pointing\"");
  expect_error(one_gesture(R"({"name": "x", "tolerance_deg": 10,
                               "essential": {"index": {"pointing": "up", "pointing_tolerance_deg": 120}}})"),
               "/gestures/0/essential/index/pointing_tolerance_deg", "expected a number in [1, 90] deg, got 120");
  expect_error(
      one_gesture(
          R"({"name": "x", "label": "unknown", "tolerance_deg": 10, "essential": {"index": {"state": "curled"}}})"),
      "/gestures/0/label", "no-match answer");
  expect_error(
      one_gesture(R"({"name": "x", "label": 5, "tolerance_deg": 10, "essential": {"index": {"state": "curled"}}})"),
      "/gestures/0/label", "non-empty answer name");
}
