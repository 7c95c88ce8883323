// relMSE, SSIM and flicker (tools/golden/image_metrics.h) on images with known answers.
#include "golden/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using gt::golden::flicker;
using gt::golden::rel_mse;
using gt::golden::ssim;

TEST(ImageMetrics, RelMseMatchesTheDefinition) {
  const int w = 4, h = 2;
  std::vector<float> ref(3 * w * h, 0.5f), x = ref;
  EXPECT_EQ(rel_mse(x, ref, w, h), 0.0);
  x[0] = 0.6f;  // one channel of one pixel off by 0.1: 0.01 / (0.25 + 0.01) / 24
  EXPECT_NEAR(rel_mse(x, ref, w, h), 0.01 / 0.26 / 24.0, 1e-7);
  EXPECT_NEAR(rel_mse(x, ref, w, h, {0, 0, 1, 1}), 0.01 / 0.26 / 3.0, 1e-7);
  EXPECT_EQ(rel_mse(x, ref, w, h, {1, 0, 4, 2}), 0.0);
}

TEST(ImageMetrics, SsimIsOneForIdenticalImagesAndFallsWithNoise) {
  const int w = 48, h = 32;
  std::vector<float> ref(3 * w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) ref[3 * (y * w + x) + c] = 0.05f + 0.01f * x + 0.005f * y;
  EXPECT_NEAR(ssim(ref, ref, w, h), 1.0, 1e-12);
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> small = ref, large = ref;
  for (size_t i = 0; i < ref.size(); ++i) {
    const float n = g(rng);
    small[i] += 0.01f * n;
    large[i] += 0.1f * n;
  }
  const double s_small = ssim(small, ref, w, h), s_large = ssim(large, ref, w, h);
  EXPECT_LT(s_small, 1.0);
  EXPECT_GT(s_small, 0.9);
  EXPECT_LT(s_large, s_small - 0.1);
}

TEST(ImageMetrics, FlickerIsTheMeanAbsoluteDisplayDifference) {
  const int w = 2, h = 2;
  std::vector<std::vector<float>> held(3, std::vector<float>(12, 0.25f));
  EXPECT_EQ(flicker(held, w, h), 0.0);
  held[1][5] = 1.0f;  // one channel, one frame: |1 - 0.25^(1/2.2)| counted in two pairs
  const double d = 1.0 - std::pow(0.25, 1 / 2.2);
  EXPECT_NEAR(flicker(held, w, h), 2 * d / (12.0 * 2), 1e-6);
  EXPECT_THROW(flicker({held[0]}, w, h), std::invalid_argument);
}

}  // namespace
