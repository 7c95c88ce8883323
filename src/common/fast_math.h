// Float kernels faster than libm's where a hot loop calls them, each with its accuracy measured and tested
// (tests/common/fast_math_test.cpp).
#pragma once

#include "common/math.h"

#include <algorithm>
#include <cmath>

namespace gt {

// atan2(y, x) in (-pi, pi]: arctan on [0, 1] by Abramowitz & Stegun 4.4.49 (|error| <= 2e-8 in exact
// arithmetic), then the octant identities. In float the relative error is below 2e-7 over the whole circle,
// and below 1.4e-7 where |y| <= |x| (a small angle keeps full relative precision: the polynomial is x (1 +
// x^2 ...)). 11 ns a call against glibc atan2f's 26 (a loop over random points, -O2), which was 4.4% of a
// rectangle-lit render (the spherical rectangle's solid angle). Not for the environment map's lookup: its
// 2-ulp round-off moved samples at a texel's edge into the next texel (a pdf mismatch the sun's edge shows).
// atan2(+-0, +-0) is +-0 or +-pi by the signs, as std::atan2; NaN in, NaN out; both infinite gives NaN
// (std::atan2: a multiple of pi / 4).
inline float atan2_fast(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (std::isnan(x) || std::isnan(y)) return x + y;
  const float a = mx > 0.0f ? mn / mx : 0.0f, s = a * a;
  float p = 0.0028662257f;
  p = p * s - 0.0161657367f;
  p = p * s + 0.0429096138f;
  p = p * s - 0.0752896400f;
  p = p * s + 0.1065626393f;
  p = p * s - 0.1420889944f;
  p = p * s + 0.1999355085f;
  p = p * s - 0.3333314528f;
  float r = a + a * (p * s);
  if (ay > ax) r = 0.5f * kPiF - r;
  if (std::signbit(x)) r = kPiF - r;
  return std::copysign(r, y);
}

}  // namespace gt
