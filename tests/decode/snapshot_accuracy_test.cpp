// Snapshot accuracy of the default decoding library (paper section 5 claims: any hand size, never
// misidentified) over hand size 0.6x-1.5x, random 3-D rotations, mirrored (left) hands and Gaussian
// landmark noise of 1, 2 and 5 mm per coordinate. Figures are printed; bounds are the measured ones.
#include "decode/best_fit.h"
#include "synthetic_hand.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace gt::decode;
using namespace gt::decode::test;

namespace {

struct Accuracy {
  int total = 0, correct = 0, unknown = 0, wrong = 0;
};

Accuracy measure(double noise_mm, int per_gesture, uint64_t seed) {
  const DecodingLibrary lib = load_decoding_library(std::string(GT_SOURCE_DIR) + "/models/decoding.json");
  Accuracy a;
  const auto gestures = render_gestures();
  for (size_t g = 0; g < gestures.size(); ++g) {
    for (int i = 0; i < per_gesture; ++i) {
      const uint64_t id = g * 100000 + uint64_t(i);
      Placement pl;
      pl.scale = 0.6 + 0.9 * hash_uniform(seed, id, 0);
      pl.axis = V3d(hash_gaussian(seed, id, 1), hash_gaussian(seed, id, 2), hash_gaussian(seed, id, 3));
      pl.angle = 2 * kPi * hash_uniform(seed, id, 4);
      pl.mirror = i % 2 == 1;
      Landmarks p = place(pose_landmarks(gestures[g].pose), pl);
      if (noise_mm > 0) p = add_noise(p, noise_mm * 0.001, seed, id);
      const std::string label = best_fit(lib, hand_shape(p)).label;
      ++a.total;
      if (label == expected_label(gestures[g].name))
        ++a.correct;
      else if (label == kUnknownGesture)
        ++a.unknown;
      else
        ++a.wrong;
    }
  }
  std::printf("[ noise %.0f mm ] %d snapshots: %.1f %% correct, %.1f %% unknown, %.1f %% wrong\n", noise_mm, a.total,
              100.0 * a.correct / a.total, 100.0 * a.unknown / a.total, 100.0 * a.wrong / a.total);
  return a;
}

}  // namespace

TEST(SnapshotAccuracy, ExactAtAnyScaleRotationAndSide) {
  const Accuracy a = measure(0, 200, 21);
  EXPECT_EQ(a.correct, a.total);
}

TEST(SnapshotAccuracy, Noise1mm) {
  const Accuracy a = measure(1, 200, 22);
  EXPECT_GE(a.correct, 0.99 * a.total);
  EXPECT_LE(a.wrong, 0.005 * a.total);
}

TEST(SnapshotAccuracy, Noise2mm) {
  const Accuracy a = measure(2, 200, 23);
  EXPECT_GE(a.correct, 0.95 * a.total);
  EXPECT_LE(a.wrong, 0.02 * a.total);
}

TEST(SnapshotAccuracy, Noise5mm) {
  const Accuracy a = measure(5, 200, 24);
  EXPECT_GE(a.correct, 0.60 * a.total);
}
