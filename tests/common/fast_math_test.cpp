// atan2_fast against double-precision atan2: the accuracy its comment claims, over the circle, at tiny and
// huge ratios, and at the signed zeros and infinities.
#include "common/fast_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace gt {
namespace {

TEST(FastMath, Atan2IsWithinTwoTenMillionthsOverTheCircle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> angle(-kPiF, kPiF), log_r(-30.0f, 30.0f);
  double worst = 0.0, worst_small = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    const float t = angle(rng), r = std::exp(log_r(rng));
    const float x = r * std::cos(t), y = r * std::sin(t);
    const double ref = std::atan2(static_cast<double>(y), static_cast<double>(x));
    if (ref == 0.0) continue;
    const double rel = std::abs(atan2_fast(y, x) - ref) / std::abs(ref);
    worst = std::max(worst, rel);
    if (std::abs(y) <= std::abs(x)) worst_small = std::max(worst_small, rel);
  }
  EXPECT_LT(worst, 2e-7);
  EXPECT_LT(worst_small, 1.4e-7);
  // Tiny and huge ratios: the small angle keeps its relative precision (the solid angle of a far light).
  for (float q : {1e-30f, 1e-12f, 3e-7f, 1e-3f}) {
    const double qd = q, small = std::atan(qd);
    EXPECT_NEAR(atan2_fast(q, 1.0f) / small, 1.0, 1.4e-7) << q;
    EXPECT_NEAR(atan2_fast(-q, 1.0f) / -small, 1.0, 1.4e-7) << q;
    EXPECT_NEAR(atan2_fast(1.0f, q), 0.5 * kPi - small, 2e-7) << q;
    EXPECT_NEAR(atan2_fast(q, -1.0f), kPi - small, 4e-7) << q;
  }
}

TEST(FastMath, Atan2ZerosInfinitiesAndNanAreStdAtan2s) {
  const float inf = std::numeric_limits<float>::infinity();
  for (float y : {0.0f, -0.0f})
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, inf, -inf}) {
      EXPECT_EQ(atan2_fast(y, x), std::atan2(y, x)) << y << " " << x;
      EXPECT_EQ(std::signbit(atan2_fast(y, x)), std::signbit(std::atan2(y, x))) << y << " " << x;
    }
  for (float y : {1.0f, -2.0f, inf, -inf})
    for (float x : {0.0f, -0.0f, 3.0f, -3.0f}) EXPECT_NEAR(atan2_fast(y, x), std::atan2(y, x), 1e-6) << y << " " << x;
  EXPECT_NEAR(atan2_fast(1.0f, inf), 0.0f, 0.0f);
  EXPECT_NEAR(atan2_fast(-1.0f, -inf), -kPiF, 1e-6);
  EXPECT_TRUE(std::isnan(atan2_fast(std::nanf(""), 1.0f)));
  EXPECT_TRUE(std::isnan(atan2_fast(1.0f, std::nanf(""))));
}

}  // namespace
}  // namespace gt
