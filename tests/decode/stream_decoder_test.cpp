// Completion detection and streaming decoding (paper sections 4-5) on synthetic sequences built with the
// test FK: random 1000-gesture sequences with the paper's linear timing and with minimum-jerk easing,
// random hand size, orientation and side, and tracker-like Gaussian noise.
#include "decode/stream_decoder.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

DecodingLibrary default_library() {
  return load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
}

enum class Timing { Linear, MinimumJerk };

struct SequenceResult {
  int gestures = 0, decoded = 0, wrong = 0, missed = 0, spurious = 0;
  bool start_right = false;                 // the first observation was decoded (cause start) as the gesture shown
  int max_late = -1000, max_early = -1000;  // first snapshot frame minus completion frame (late > 0)
  double mean_offset = 0;
};

// Runs `count` random gestures (11 render gestures, no immediate repeat) through a StreamDecoder.
// noise: Gaussian white noise of noise_mm per coordinate, or with `tracker` the TrackerNoise model.
SequenceResult run_sequence(uint64_t seed, int count, Timing timing, int hold, double noise_mm,
                            DetectorSettings settings, const TrackerNoise* tracker = nullptr) {
  const auto all = render_gestures();
  const int kinds = 11;  // the library's own gestures; variations are tested statically
  // Randomly rotated hands have no meaningful up: read orientation-free (thumbs-down never fits).
  StreamDecoder decoder(default_library(), settings, ReadingSettings{std::nullopt, -1});
  Placement pl;
  pl.scale = 0.6 + 0.9 * hash_uniform(seed, 0, 90);
  pl.axis = V3d(hash_gaussian(seed, 0, 91), hash_gaussian(seed, 0, 92), hash_gaussian(seed, 0, 93));
  pl.angle = 2 * kPi * hash_uniform(seed, 0, 94);
  pl.mirror = hash_uniform(seed, 0, 95) < 0.5;
  pl.translate = V3d(0.1, -0.2, 0.5);

  struct Segment {
    int completion, window_begin, window_end;
    std::string label, from;
  };
  std::vector<Segment> segments;
  std::vector<std::pair<long long, std::string>> events;
  long long frame = 0;
  std::string start_label;
  TrackerNoiseModel model(tracker ? *tracker : TrackerNoise{}, seed);
  auto observe = [&](const HandPoseDeg& pose) {
    Landmarks p = place(pose_landmarks(pose), pl);
    if (tracker)
      p = model.apply(p);
    else if (noise_mm > 0)
      p = add_noise(p, noise_mm * 0.001, seed, uint64_t(frame));
    const auto e = decoder.observe(p);
    if (e && e->snapshot && e->cause == CompletionCause::Start)
      start_label = e->label;
    else if (e && e->snapshot)
      events.emplace_back(frame, e->label);
    ++frame;
  };
  int current = int(hash_uniform(seed, 1, 0) * kinds);
  observe(all[current].pose);
  const std::string first_label = expected_label(all[current].name);
  for (int k = 0; k < count; ++k) {
    int next = int(hash_uniform(seed, k + 2, 0) * (kinds - 1));
    if (next >= current) ++next;
    const int s = 8 + int(hash_uniform(seed, k + 2, 1) * 23);  // 8..30 minor frames
    const long long start = frame;
    for (int j = 1; j <= s; ++j) {
      const double t = double(j) / s;
      observe(lerp_pose(all[current].pose, all[next].pose, timing == Timing::Linear ? t : minimum_jerk(t)));
    }
    const int completion = int(frame - 1);
    for (int h = 0; h < hold; ++h) observe(all[next].pose);
    segments.push_back({completion, int(start + s / 2), 0, expected_label(all[next].name), all[current].name});
    current = next;
  }
  // The stream goes on after the last gesture (a finger can only be seen to stop by a later observation).
  for (int h = 0; h < 2; ++h) observe(all[current].pose);
  for (size_t i = 0; i < segments.size(); ++i)
    segments[i].window_end = i + 1 < segments.size() ? segments[i + 1].window_begin : int(frame);
  SequenceResult r;
  r.gestures = count;
  r.start_right = start_label == first_label;
  size_t e = 0;
  double offsets = 0;
  for (const auto& seg : segments) {
    while (e < events.size() && events[e].first < seg.window_begin) {
      ++r.spurious;
      ++e;
    }
    bool first = true, ok = false, bad = false;
    while (e < events.size() && events[e].first < seg.window_end) {
      if (first) {
        const int offset = int(events[e].first) - seg.completion;
        r.max_late = std::max(r.max_late, offset);
        r.max_early = std::max(r.max_early, -offset);
        offsets += offset;
        first = false;
      }
      (events[e].second == seg.label ? ok : bad) = true;
      ++e;
    }
    if (first) ++r.missed;
    if (bad) ++r.wrong;
    if ((first || bad) && r.missed + r.wrong <= 5)
      std::printf("  %s: %s -> %s at frame %d\n", first ? "missed" : "wrong", seg.from.c_str(), seg.label.c_str(),
                  seg.completion);
    if (ok && !bad) ++r.decoded;
  }
  r.mean_offset = offsets / std::max(1, count - r.missed);
  return r;
}

void print(const char* name, const SequenceResult& r) {
  std::printf(
      "[ %s ] %d gestures: %d decoded, %d wrong, %d missed, %d spurious; first snapshot late by <= %d, "
      "early by <= %d frames, mean offset %.2f\n",
      name, r.gestures, r.decoded, r.wrong, r.missed, r.spurious, r.max_late, r.max_early, r.mean_offset);
}

}  // namespace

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

TEST(StreamDecoder, TrackerNoiseSettleMode) {
  // Under the TrackerNoise model (correlated jitter, rho 0.8, plus 2 % outlier frames that throw one digit
  // 20 mm), settle mode (5 observations), hold 4, both timings, random hand size, orientation and side per
  // sequence. Every cell asserts issue 16's targets: 2 mm >= 95 % decoded / <= 2 % wrong, 5 mm 85 % / 5 %;
  // the 1 mm cells are held to the 2 mm targets. Measured here: minimum jerk 100 / 0, 100 / 0, 93.0 / 3.3 %;
  // linear 98.4 / 0, 98.7 / 0.1, 88.0 / 4.7 % (README: on seeds 101-106, whose hands are smaller on
  // average, linear 5 mm is 80.7 / 7.0 %).
  DetectorSettings settle;
  settle.settle_frames = 5;
  struct Case {
    double sigma_mm;
    Timing timing;
    double min_decoded, max_wrong;
  };
  for (const Case& c : {Case{1, Timing::MinimumJerk, 0.95, 0.02}, Case{2, Timing::MinimumJerk, 0.95, 0.02},
                        Case{5, Timing::MinimumJerk, 0.85, 0.05}, Case{1, Timing::Linear, 0.95, 0.02},
                        Case{2, Timing::Linear, 0.95, 0.02}, Case{5, Timing::Linear, 0.85, 0.05}}) {
    TrackerNoise noise;
    noise.sigma_mm = c.sigma_mm;
    SequenceResult total;
    for (uint64_t seed : {31, 32, 33}) {
      const SequenceResult r = run_sequence(seed, 300, c.timing, 4, 0, settle, &noise);
      total.gestures += r.gestures;
      total.decoded += r.decoded;
      total.wrong += r.wrong;
      total.missed += r.missed;
      total.spurious += r.spurious;
      total.max_late = std::max(total.max_late, r.max_late);
      total.max_early = std::max(total.max_early, r.max_early);
    }
    char name[96];
    std::snprintf(name, sizeof name, "settle 5, %s, hold 4, tracker noise %.0f mm",
                  c.timing == Timing::Linear ? "linear" : "minimum jerk", c.sigma_mm);
    print(name, total);
    EXPECT_GE(total.decoded, c.min_decoded * total.gestures) << name;
    EXPECT_LE(total.wrong, c.max_wrong * total.gestures) << name;
  }
}

TEST(StreamDecoder, TrackerNoiseModelIsCorrelatedAndHasOutliers) {
  // The noise model itself: the stated standard deviation, lag-1 correlation near rho, outliers near the rate.
  TrackerNoise n;
  n.sigma_mm = 2;
  TrackerNoiseModel m(n, 7);
  Landmarks zero;
  zero.fill(V3d(0, 0, 0));
  double sum2 = 0, lag = 0, prev = 0;
  const int frames = 20000;
  for (int t = 0; t < frames; ++t) {
    const double x = m.apply(zero)[0].x * 1000;  // the wrist is never an outlier digit
    sum2 += x * x;
    if (t > 0) lag += x * prev;
    prev = x;
  }
  EXPECT_NEAR(std::sqrt(sum2 / frames), 2.0, 0.15);
  EXPECT_NEAR(lag / sum2, 0.8, 0.03);
  EXPECT_NEAR(double(m.outliers()) / frames, 0.02, 0.004);
}
