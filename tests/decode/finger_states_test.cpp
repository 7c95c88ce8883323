// Finger and thumb states (issue 16): the five finger states and four thumb states on exact synthetic
// hands (3-D), their margins tile the reading plane, the shapes the default library must not take for a
// gesture (ASL C, X, a bent B) come back unknown, projected (2-D) hands decode, orientation and --min-margin.
#include "decode/best_fit.h"
#include "decode/stream_decoder.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

DecodingLibrary default_library() {
  return load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
}

HandPoseDeg pose_named(const std::string& name) {
  for (const auto& g : render_gestures())
    if (g.name == name) return g.pose;
  ADD_FAILURE() << name;
  return {};
}

// Orthographic view along the model's palmar axis after `pl`, z dropped: a 2-D keypoint hand.
Landmarks project(const Landmarks& p) {
  Landmarks out = p;
  for (auto& v : out) v.z = 0;
  return out;
}

}  // namespace

TEST(FingerStates, ThreeDShapesReadAsTheirStates) {
  const FingerPose out{0, 0, 0, 45};  // the thumb held away, so no finger is held by it
  struct Case {
    FingerPose finger;
    FingerState want;
  };
  for (const Case& c : {Case{{0, 0, 0, 0}, FingerState::Straight}, Case{{10, 15, 10, 0}, FingerState::Straight},
                        Case{{90, 0, 0, 0}, FingerState::KnuckleBent}, Case{{0, 90, 45, 0}, FingerState::Hooked},
                        Case{{30, 45, 30, 0}, FingerState::HalfCurled}, Case{{85, 100, 67, 0}, FingerState::Curled},
                        Case{{60, 100, 70, 0}, FingerState::Curled}}) {
    HandPoseDeg pose{out, c.finger, c.finger, c.finger, c.finger};
    const HandShape h = hand_shape(pose_landmarks(pose));
    ASSERT_TRUE(h.valid);
    for (int f = 1; f < 5; ++f)
      EXPECT_EQ(int(h.states.fingers[f].state), int(c.want))
          << "finger " << f << " flex " << c.finger.a << "/" << c.finger.b << "/" << c.finger.c << " reach "
          << h.states.fingers[f].x << " bend " << h.states.fingers[f].y;
  }
}

TEST(FingerStates, HalfCurledFingerAtTheThumbTipIsHeld) {
  // The tucked thumb's tip meets a half-curled index (an O-like contact) but not the far half-curled pinky.
  const FingerPose tuck{20, 50, 40, -25}, half{30, 45, 30, 0};
  const HandShape h = hand_shape(pose_landmarks({tuck, half, FingerPose{}, FingerPose{}, half}));
  ASSERT_TRUE(h.valid);
  EXPECT_EQ(int(h.states.fingers[1].state), int(FingerState::Held)) << "thumb gap " << h.states.fingers[1].thumb_gap;
  EXPECT_LT(h.states.fingers[1].thumb_gap, 0.45);
  EXPECT_EQ(int(h.states.fingers[4].state), int(FingerState::HalfCurled))
      << "thumb gap " << h.states.fingers[4].thumb_gap;
}

TEST(FingerStates, ThumbStatesOfTheRenderGestures) {
  struct Case {
    const char* gesture;
    ThumbState want;
  };
  for (const Case& c :
       {Case{"L", ThumbState::Out}, Case{"thumbs-up", ThumbState::Out}, Case{"call", ThumbState::Out},
        Case{"five", ThumbState::Out}, Case{"OK", ThumbState::Touching}, Case{"one-pointing", ThumbState::Alongside}}) {
    const HandShape h = hand_shape(pose_landmarks(pose_named(c.gesture)));
    EXPECT_EQ(int(h.states.thumb.state), int(c.want)) << c.gesture << " angle " << h.states.thumb.angle << " reach "
                                                      << h.states.thumb.reach << " lateral " << h.states.thumb.lateral;
  }
  for (const char* g : {"fist", "one", "two", "four"}) {  // tucked or folded: never out
    const HandShape h = hand_shape(pose_landmarks(pose_named(g)));
    EXPECT_NE(int(h.states.thumb.state), int(ThumbState::Out)) << g;
  }
}

TEST(FingerStates, MarginsTileTheReadings) {
  // Random hands: exactly one state per digit has a positive margin, and it is the state read.
  int checked = 0;
  for (uint64_t i = 0; i < 2000; ++i) {
    HandPoseDeg pose;
    for (int f = 0; f < 5; ++f)
      pose[f] = {100 * hash_uniform(9, i, 4 * f), 110 * hash_uniform(9, i, 4 * f + 1),
                 90 * hash_uniform(9, i, 4 * f + 2), 40 * hash_uniform(9, i, 4 * f + 3) - 20};
    Landmarks p = pose_landmarks(pose);
    if (i % 2) p = project(p);
    const HandShape h = hand_shape(p);
    if (!h.valid) continue;
    for (int f = 1; f < 5; ++f) {
      const auto& r = h.states.fingers[f];
      int positive = 0;
      for (double m : r.margin) positive += m > 0;
      EXPECT_LE(positive, 1);
      EXPECT_GE(r.margin[int(r.state)], 0);
    }
    int positive = 0;
    for (double m : h.states.thumb.margin) positive += m > 0;
    EXPECT_LE(positive, 1);
    EXPECT_GE(h.states.thumb.margin[int(h.states.thumb.state)], 0);
    ++checked;
  }
  EXPECT_GT(checked, 1900);
}

TEST(FingerStates, NonGesturesAreUnknown) {
  // ASL C (all four half-curled, thumb opposed), X (index hooked, others curled), bent B (knuckles at 90,
  // fingers straight), U (index and middle straight side by side, tips closer than the knuckles), E
  // (fingers curled onto a thumb tucked across the palm below them): none is four, two,
  // five, one or fist. (ASL O is not here: seen onto the palm its thumb tip
  // meets the fingertips at about the PIP line and it reads fist; README.)
  const DecodingLibrary lib = default_library();
  const FingerPose tuck{20, 50, 40, -25}, curled{85, 100, 67, 0};
  struct Case {
    const char* name;
    HandPoseDeg pose;
  };
  const FingerPose c_shape{30, 45, 30, 0};
  for (const Case& c : {Case{"C", {FingerPose{0, 20, 20, 10}, c_shape, c_shape, c_shape, c_shape}},
                        Case{"X", {tuck, FingerPose{0, 90, 45, 0}, curled, curled, curled}},
                        Case{"bent B",
                             {tuck, FingerPose{90, 0, 0, 0}, FingerPose{90, 0, 0, 0}, FingerPose{90, 0, 0, 0},
                              FingerPose{90, 0, 0, 0}}},
                        Case{"U", {tuck, FingerPose{0, 0, 0, -12}, FingerPose{0, 0, 0, 10}, curled, curled}},
                        Case{"E",
                             {FingerPose{60, 50, 30, -45}, FingerPose{40, 110, 80, 0}, FingerPose{40, 110, 80, 0},
                              FingerPose{40, 110, 80, 0}, FingerPose{40, 110, 80, 0}}}}) {
    const BestFit fit = best_fit(lib, hand_shape(pose_landmarks(c.pose)));
    EXPECT_EQ(fit.label, kUnknownGesture) << c.name;
    EXPECT_LE(fit.margin, 0) << c.name;
  }
  // The thumb of E is tucked under the folded fingers, the render fist's lies on them.
  const HandShape e =
      hand_shape(pose_landmarks({FingerPose{60, 50, 30, -45}, FingerPose{40, 110, 80, 0}, FingerPose{40, 110, 80, 0},
                                 FingerPose{40, 110, 80, 0}, FingerPose{40, 110, 80, 0}}));
  EXPECT_EQ(int(e.states.thumb.state), int(ThumbState::Tucked)) << "below PIPs " << e.states.thumb.below_pips;
  EXPECT_GT(e.states.thumb.below_pips, 0.34);
  const HandShape fist = hand_shape(pose_landmarks({tuck, curled, curled, curled, curled}));
  EXPECT_NE(int(fist.states.thumb.state), int(ThumbState::Tucked)) << "below PIPs " << fist.states.thumb.below_pips;
}

TEST(FingerStates, ProjectedHandsDecodeIn2d) {
  // Render gestures seen by a camera within 40 deg of the palm normal, any roll, half mirrored, then z
  // dropped (a 2-D keypoint file): the projection-invariant reading decodes them.
  const DecodingLibrary lib = default_library();
  int total = 0, right = 0, wrong = 0;
  for (const auto& g : render_gestures()) {
    for (int i = 0; i < 100; ++i) {
      const uint64_t id = uint64_t(i) + 1000 * uint64_t(total / 100);
      // Tilt about an in-plane axis by up to 40 deg, then roll about the view axis.
      const double tilt = 40 * kDeg * hash_uniform(5, id, 1), dir = 2 * kPi * hash_uniform(5, id, 2);
      Placement tilt_pl;
      tilt_pl.axis = V3d(std::cos(dir), std::sin(dir), 0);
      tilt_pl.angle = tilt;
      tilt_pl.mirror = i % 2 == 1;
      Landmarks p = place(pose_landmarks(g.pose), tilt_pl);
      Placement roll;
      roll.axis = V3d(0, 0, 1);
      roll.angle = 2 * kPi * hash_uniform(5, id, 3);
      p = project(place(p, roll, 1.0));
      const std::string label = best_fit(lib, hand_shape(p)).label;
      ++total;
      right += label == expected_label(g.name);
      wrong += label != expected_label(g.name) && label != kUnknownGesture;
    }
  }
  std::printf("[ 2-D projections ] %d hands: %.1f %% right, %.1f %% wrong\n", total, 100.0 * right / total,
              100.0 * wrong / total);
  // Measured 90.8 % right, 8.9 % wrong (tilted thumbs read out or in across the 0 deg boundary).
  EXPECT_GE(right, 0.88 * total);
  EXPECT_LE(wrong, 0.11 * total);
}

TEST(FingerStates, OrientationSeparatesThumbsDownOnlyWithAnUpDirection) {
  const DecodingLibrary lib = default_library();
  // The model hand: +y distal; a thumbs-up's thumb points along +y (rest ray 45 deg radial, up to the side).
  const Landmarks up_hand = pose_landmarks(pose_named("thumbs-up"));
  // Turn the hand about the view axis until its thumb points straight down (-y).
  const V3d t = up_hand[4] - up_hand[2];
  Placement flip;
  flip.axis = V3d(0, 0, 1);
  flip.angle = -kPi / 2 - std::atan2(t.y, t.x);
  const Landmarks down_hand = place(up_hand, flip, 1.0);
  EXPECT_EQ(best_fit(lib, hand_shape(up_hand, V3d(0, 1, 0))).label, "thumbs-up");
  EXPECT_EQ(best_fit(lib, hand_shape(down_hand, V3d(0, 1, 0))).label, "thumbs-down");
  // Without an up direction the decoder stays orientation-free, as the paper's.
  EXPECT_EQ(best_fit(lib, hand_shape(down_hand)).label, "thumbs-up");
  // Image landmarks have y down: the same flipped hand is a thumbs-up there.
  EXPECT_EQ(best_fit(lib, hand_shape(down_hand, V3d(0, -1, 0))).label, "thumbs-up");
}

TEST(FingerStates, MarginRunnerUpAndMinMargin) {
  const DecodingLibrary lib = default_library();
  BestFit fit = best_fit(lib, hand_shape(pose_landmarks(pose_named("thumbs-up"))));
  EXPECT_EQ(fit.label, "thumbs-up");
  EXPECT_GT(fit.margin, 0);
  EXPECT_LE(fit.margin, fit.fit_margin);
  EXPECT_NE(fit.runner_up, "fist");  // thumbs-up refines fist: fist is no rival
  EXPECT_NE(fit.runner_up, "thumbs-up");
  apply_min_margin(fit, fit.margin / 2);
  EXPECT_EQ(fit.label, "thumbs-up");
  apply_min_margin(fit, 1.5);  // margins are at most 1
  EXPECT_EQ(fit.label, kUnknownGesture);
  EXPECT_EQ(fit.gesture, -1);
  // The same through decode_snapshot's reading settings.
  const DecodeEvent e = decode_snapshot(lib, pose_landmarks(pose_named("five")), ReadingSettings{std::nullopt, 1.5});
  EXPECT_EQ(e.label, kUnknownGesture);
}
