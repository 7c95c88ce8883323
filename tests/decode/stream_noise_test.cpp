// Completion detection under tracker noise (issue 16, point 6): settle mode against the TrackerNoise model
// (synthetic_hand.h: AR(1) jitter per landmark coordinate, rho 0.8 per observation, plus 2 % outlier frames
// that throw one digit 20 mm). Targets: 2 mm >= 95 % of transitions decoded, <= 2 % wrong; 5 mm 85 % / 5 %.
// Random 300-gesture sequences, hold 4, random hand size (0.6-1.5x), orientation and side per seed.
#include "sequence_harness.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

struct Cell {
  double sigma_mm;
  Timing timing;
  double min_decoded, max_wrong;
};

// Every cell holds the targets; the 1 mm cells are held to the 2 mm ones.
const std::vector<Cell> kCells = {{1, Timing::MinimumJerk, 0.95, 0.02}, {2, Timing::MinimumJerk, 0.95, 0.02},
                                  {5, Timing::MinimumJerk, 0.85, 0.05}, {1, Timing::Linear, 0.95, 0.02},
                                  {2, Timing::Linear, 0.95, 0.02},      {5, Timing::Linear, 0.85, 0.05}};

void check_cells(uint64_t first_seed, uint64_t last_seed, const char* set) {
  DetectorSettings settle;
  settle.settle_frames = 5;
  for (const Cell& c : kCells) {
    TrackerNoise noise;
    noise.sigma_mm = c.sigma_mm;
    SequenceResult total;
    for (uint64_t seed = first_seed; seed <= last_seed; ++seed) {
      const SequenceResult r = run_sequence(seed, 300, c.timing, 4, 0, settle, &noise);
      total.gestures += r.gestures;
      total.decoded += r.decoded;
      total.wrong += r.wrong;
      total.missed += r.missed;
      total.spurious += r.spurious;
      total.max_late = std::max(total.max_late, r.max_late);
      total.max_early = std::max(total.max_early, r.max_early);
    }
    char name[128];
    std::snprintf(name, sizeof name, "%s: settle 5, %s, hold 4, tracker noise %.0f mm", set,
                  c.timing == Timing::Linear ? "linear" : "minimum jerk", c.sigma_mm);
    print(name, total);
    EXPECT_GE(total.decoded, c.min_decoded * total.gestures) << name;
    EXPECT_LE(total.wrong, c.max_wrong * total.gestures) << name;
  }
}

}  // namespace

TEST(StreamDecoder, TrackerNoiseSettleMode) {
  // The seeds the settle mode's choices were checked on (31-33: hands 0.94-1.30x). Measured (docs/decoding.md):
  // minimum jerk 100 / 0, 100 / 0, 98.2 / 1.3 %; linear 98.7 / 0, 98.9 / 0, 95.3 / 3.0 % (decoded / wrong).
  check_cells(31, 33, "tuning seeds");
}

TEST(StreamDecoder, TrackerNoiseSettleModeHeldOutSeeds) {
  // Seeds no choice was made on (201-230: 30 hands, 0.63-1.35x, 9000 transitions per cell). Measured:
  // minimum jerk 100 / 0, 100 / 0, 97.0 / 1.9 %; linear 98.2 / 0, 98.4 / 0.1, 91.4 / 4.8 %.
  check_cells(201, 230, "held-out seeds");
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
