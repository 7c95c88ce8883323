// Completion detection and streaming decoding (paper sections 4-5) on synthetic sequences built with the
// test FK: random 1000-gesture sequences with the paper's linear timing and with minimum-jerk easing,
// random hand size, orientation and side, and tracker-like Gaussian noise.
#include "decode/stream_decoder.h"
#include "sequence_harness.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace gt::decode;
using namespace gt::decode::test;

TEST(StreamDecoder, LinearTimingDecodesEveryGestureWithinOneMinorFrame) {
  for (uint64_t seed : {1, 2}) {
    const SequenceResult r = run_sequence(seed, 1000, Timing::Linear, 0, 0, {});
    print("linear, no hold", r);
    EXPECT_EQ(r.decoded, 1000);
    EXPECT_EQ(r.wrong, 0);
    EXPECT_EQ(r.missed, 0);
    EXPECT_EQ(r.spurious, 0);
    EXPECT_LE(r.max_late, 1);
    EXPECT_LE(r.max_early, 0);
    EXPECT_TRUE(r.start_right);
  }
}

TEST(StreamDecoder, LinearTimingWithHoldsDecodesEveryGesture) {
  const SequenceResult r = run_sequence(3, 1000, Timing::Linear, 4, 0, {});
  print("linear, hold 4", r);
  EXPECT_EQ(r.decoded, 1000);
  EXPECT_EQ(r.wrong + r.missed + r.spurious, 0);
  EXPECT_LE(r.max_late, 1);
}

TEST(StreamDecoder, MinimumJerkTimingDecodesEveryGesture) {
  for (int hold : {0, 4}) {
    const SequenceResult r = run_sequence(4 + hold, 1000, Timing::MinimumJerk, hold, 0, {});
    print(hold ? "minimum jerk, hold 4" : "minimum jerk, no hold", r);
    EXPECT_EQ(r.decoded, 1000);
    EXPECT_EQ(r.wrong + r.missed + r.spurious, 0);
    // Stops are relative to each joint's peak rate: about 6 % of the movement before completion.
    EXPECT_LE(r.max_early, 3);
    EXPECT_LE(r.max_late, 1);
  }
}

TEST(StreamDecoder, ReversalWithoutPauseIsDetected) {
  // The paper's "one, two, one" without pauses: the middle finger opens then closes.
  const auto g = render_gestures();
  StreamDecoder d(default_library());
  std::vector<std::pair<long long, std::string>> events;
  auto feed = [&](const HandPoseDeg& p) {
    const auto e = d.observe(pose_landmarks(p));
    ASSERT_TRUE(e.has_value());
    if (e->snapshot) events.emplace_back(e->observation, e->label);
  };
  feed(g[1].pose);
  for (int j = 1; j <= 10; ++j) feed(lerp_pose(g[1].pose, g[2].pose, j / 10.0));
  for (int j = 1; j <= 10; ++j) feed(lerp_pose(g[2].pose, g[1].pose, j / 10.0));
  for (int j = 0; j < 3; ++j) feed(g[1].pose);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].second, "one");  // cause start: the hand shown from the first observation
  EXPECT_EQ(events[0].first, 0);
  EXPECT_EQ(events[1].second, "two");
  EXPECT_EQ(events[1].first, 11);  // the observation after the turning point (10)
  EXPECT_EQ(events[2].second, "one");
  EXPECT_EQ(events[2].first, 21);
  EXPECT_EQ(d.current_label(), "one");
}

TEST(StreamDecoder, StillHandIsDecodedOnceAtStartAndBadInputIsSkipped) {
  StreamDecoder d(default_library());
  const auto g = render_gestures();
  EXPECT_EQ(d.current_label(), kUnknownGesture);
  for (int i = 0; i < 20; ++i) {
    const auto e = d.observe(pose_landmarks(g[0].pose));
    ASSERT_TRUE(e.has_value());
    // The hand at rest from the first observation is a completed gesture (cause start), and only that.
    EXPECT_EQ(e->snapshot, i == 0);
    EXPECT_EQ(e->cause, i == 0 ? CompletionCause::Start : CompletionCause::None);
    EXPECT_EQ(e->label, "fist");
  }
  EXPECT_EQ(d.current_label(), "fist");
  Landmarks bad = pose_landmarks(g[0].pose);
  bad[3].x = std::nan("");
  EXPECT_FALSE(d.observe(bad).has_value());
  Landmarks zero;
  zero.fill(V3d(0, 0, 0));
  EXPECT_FALSE(d.observe(zero).has_value());
}

TEST(StreamDecoder, NoisyLandmarksWithSmoothing) {
  // The paper's rate-based detector under white Gaussian noise, with raised dead band, smoothed rates
  // (w = 0.15) and the quiet-hand gate: measured, not good enough for trackers (a noise-only joint can
  // snapshot a hand that is slowing down). The settle mode below is the one for noisy trackers.
  const SequenceResult r = run_sequence(11, 300, Timing::Linear, 4, 1, {2.0, 0.3, 0.15, 0.2});
  print("rates, linear, hold 4, white noise 1 mm", r);
  EXPECT_GE(r.decoded, 0.80 * r.gestures);  // measured 82.7 % / 17.0 % wrong
  EXPECT_LE(r.wrong, 0.20 * r.gestures);
}
