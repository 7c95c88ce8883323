// The paper's FIT and best-fit search (section 4) exactly as written, its literal reading (a failed n-group
// does not end the search; docs/reference/paper-notes.md), best guesses for gestures absent from the library (section
// 5).
#include "decode/best_fit.h"
#include "decode/decoding_library.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

DecodingLibrary lib_from(const std::string& gestures) {
  return parse_decoding_library(R"({"gestures": [)" + gestures + "]}", "test.json");
}

DecodingLibrary default_library() {
  return load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
}

HandShape shape_of(const std::string& name) {
  for (const auto& g : render_gestures())
    if (g.name == name) return hand_shape(pose_landmarks(g.pose));
  ADD_FAILURE() << name;
  return {};
}

// A paper-style entry: every listed finger with all of A, B, C and R.
std::string paper_entry(const NamedPose& g, double tolerance, std::initializer_list<int> fingers) {
  std::ostringstream s;
  s << R"({"name": ")" << g.name << R"(", "tolerance_deg": )" << tolerance << R"(, "essential": {)";
  bool first = true;
  for (int f : fingers) {
    const FingerPose& p = g.pose[f];
    s << (first ? "" : ", ") << '"' << kFingerNames[f] << R"(": {"flex_deg": [)" << p.a << ", " << p.b << ", " << p.c
      << R"(], "spread_deg": )" << p.r << "}";
    first = false;
  }
  s << "}}";
  return s.str();
}

}  // namespace

TEST(PaperFit, EachOfABCAndRMustBeStrictlyWithinT) {
  const DecodingLibrary lib = lib_from(
      R"({"name": "g", "tolerance_deg": 5, "essential": {"index": {"flex_deg": [10, 20, 30], "spread_deg": 4}}})");
  const FingerCondition& c = *lib.gestures[0].fingers[1];
  auto shape = [](double a, double b, double cc, double r) {
    FingerShape s;
    s.flex = {a * kDeg, b * kDeg, cc * kDeg};
    s.spread = r * kDeg;
    return s;
  };
  double err = 0;
  EXPECT_TRUE(finger_fits(c, shape(10, 20, 30, 4), 0, err));
  EXPECT_NEAR(err, 0, 1e-9);
  EXPECT_TRUE(finger_fits(c, shape(14.9, 15.1, 34.9, -0.9), 0, err));
  EXPECT_NEAR(err, 4.9, 1e-9);
  // |A^n - A^c| < T is strict: a difference of exactly T does not fit.
  EXPECT_FALSE(finger_fits(c, shape(10, 20, 30, 4 + 5.0 + 1e-9), 0, err));
  EXPECT_FALSE(finger_fits(c, shape(15.0001, 20, 30, 4), 0, err));
  EXPECT_FALSE(finger_fits(c, shape(10, 14.9, 30, 4), 0, err));
  EXPECT_FALSE(finger_fits(c, shape(10, 20, 35.1, 4), 0, err));
  EXPECT_FALSE(finger_fits(c, shape(10, 20, 30, -1.1), 0, err));
  EXPECT_NEAR(err, 5.1, 1e-9);
  // The curl, gap and pinch extensions do not enter a paper entry: a huge gap changes nothing.
  EXPECT_TRUE(finger_fits(c, shape(10, 20, 30, 4), 3.0, err));
}

TEST(PaperFit, PaperLibraryDecodesEveryRenderedGestureExactly) {
  // A library in the paper's own terms (A, B, C, R of every finger, T = 10 deg) on exact rendered poses.
  std::string entries;
  const auto gestures = render_gestures();
  for (size_t i = 0; i < 11; ++i) entries += (i ? "," : "") + paper_entry(gestures[i], 10, {0, 1, 2, 3, 4});
  const DecodingLibrary lib = lib_from(entries);
  for (size_t i = 0; i < 11; ++i) {
    for (double scale : {0.6, 1.0, 1.5}) {
      Placement pl;
      pl.scale = scale;
      pl.axis = V3d(1, 2, 3);
      pl.angle = 1.0 + double(i);
      pl.mirror = i % 2 == 0;
      const BestFit fit = best_fit(lib, hand_shape(place(pose_landmarks(gestures[i].pose), pl)));
      EXPECT_EQ(fit.label, gestures[i].name);
      EXPECT_EQ(fit.fingers_matched, 5);
      for (double e : fit.finger_error_deg) EXPECT_LT(e, 1e-6);
    }
  }
}

TEST(BestFit, FailedGroupDoesNotEndTheSearch) {
  // Literal reading: the 1-finger group has no FIT, yet the 2-finger group is still searched.
  const auto g = render_gestures();
  const DecodingLibrary lib = lib_from(paper_entry({"index-up", g[1].pose}, 10, {1}) + "," +
                                       paper_entry({"thumb-pinky", g[10].pose}, 10, {0, 4}));
  const BestFit fit = best_fit(lib, shape_of("call"));
  EXPECT_EQ(fit.label, "thumb-pinky");
  EXPECT_EQ(fit.fingers_matched, 2);
  EXPECT_EQ(fit.gestures_examined, 2);
  EXPECT_TRUE(std::isnan(fit.finger_error_deg[1]));
  EXPECT_LT(fit.finger_error_deg[4], 1e-6);
}

TEST(BestFit, FirstFitJumpsToNextGroupAndLastGuessWins) {
  // The paper's horns walk-through: 1 finger, then 2, then a failed 3-finger group: 2 fingers win.
  const auto g = render_gestures();
  const NamedPose horns = g[7];
  const DecodingLibrary lib = lib_from(
      paper_entry({"index-a", horns.pose}, 10, {1}) + "," + paper_entry({"index-b", horns.pose}, 10, {1}) + "," +
      paper_entry({"horns2", horns.pose}, 10, {1, 4}) + "," + paper_entry({"three-ish", g[2].pose}, 10, {1, 2, 4}));
  const BestFit fit = best_fit(lib, shape_of("horns"));
  EXPECT_EQ(fit.label, "horns2");
  EXPECT_EQ(fit.fingers_matched, 2);
  // index-a fits, so index-b (same group) is skipped: examined index-a, horns2, three-ish.
  EXPECT_EQ(fit.gestures_examined, 3);
}

TEST(BestFit, NothingFitsIsUnknown) {
  const auto g = render_gestures();
  const DecodingLibrary lib = lib_from(paper_entry({"L", g[6].pose}, 10, {0, 1}));
  const BestFit fit = best_fit(lib, shape_of("fist"));
  EXPECT_EQ(fit.label, kUnknownGesture);
  EXPECT_EQ(fit.fingers_matched, 0);
  EXPECT_EQ(fit.gesture, -1);
}

TEST(BestFit, DefaultLibraryDecodesEveryRenderGestureAndVariation) {
  const DecodingLibrary lib = default_library();
  for (const auto& g : render_gestures()) {
    const BestFit fit = best_fit(lib, hand_shape(pose_landmarks(g.pose)));
    EXPECT_EQ(fit.label, expected_label(g.name)) << g.name;
    EXPECT_GE(fit.fingers_matched, 4) << g.name;
  }
}

TEST(BestFit, AbsentGestureGivesBestGuessWithMostFingers) {
  // Remove "five" from the default library: an open hand is then "four", matched on 4 fingers (section 5).
  DecodingLibrary full = default_library();
  std::string kept;
  DecodingLibrary lib = full;
  lib.gestures.clear();
  for (const auto& g : full.gestures)
    if (g.name != "five") lib.gestures.push_back(g);
  int at = 0;
  for (int n = 1; n <= 6; ++n) {
    while (at < int(lib.gestures.size()) && lib.gestures[at].essential_count < n) ++at;
    lib.group_begin[n] = at;
  }
  const BestFit fit = best_fit(lib, shape_of("five"));
  EXPECT_EQ(fit.label, "four");
  EXPECT_EQ(fit.fingers_matched, 4);
  // A half-open hand matching nothing is unknown.
  HandPoseDeg half;
  for (auto& f : half) f = {35, 40, 28, 0};  // curl 103: between extended (< 100) and curled (> 110)
  EXPECT_EQ(best_fit(full, hand_shape(pose_landmarks(half))).label, kUnknownGesture);
}
