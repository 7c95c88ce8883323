// Adaptive sampling and the noise AOVs (issue 5): the variance AOV predicts the real difference between
// two independent renders; a pixel with no noise stops at the minimum; stopped pixels meet the stated
// display-value threshold against a converged reference; the decision is the same for any thread count.
#include "render/renderer.h"
#include "render_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

namespace gt::render {
namespace {

using namespace testing;

// A diffuse sphere on a floor, lit by a small area light (noisy soft shadow) and a dim environment.
SceneGeometry lit_scene() {
  SceneGeometry g;
  add_object(g, make_sphere(0.05f, 24, 48), diffuse(0.7f), translate(0, 0.05, 0));
  add_object(g, make_floor(0.5f), diffuse(0.5f));
  return g;
}

RenderParts lit_parts(int spp, uint32_t seed, float threshold, int threads = 2) {
  RenderParts p = basic_parts(48, 32, spp);
  set_constant_environment(p, 0.05f);
  p.lights.areas.push_back(area_light({0.2f, 0.3f, 0.2f}, {0, 0, 0}, {0.1f, 0.1f}, 20));
  p.camera.position = {0, 0.15, 0.35};
  p.camera.look_at = {0, 0.04, 0};
  p.camera.fov_deg = 40;
  p.settings.seed = seed;
  p.settings.adaptive_threshold = threshold;
  p.settings.threads = threads;
  p.settings.max_depth = 4;
  return p;
}

double luminance(const FrameBuffers& fb, size_t i) {
  return 0.2126 * fb.rgba[4 * i] + 0.7152 * fb.rgba[4 * i + 1] + 0.0722 * fb.rgba[4 * i + 2];
}

TEST(AdaptiveSampling, OffTakesEverySampleAndReportsVariance) {
  const SceneGeometry g = lit_scene();
  const FrameBuffers fb = render_frame(g, lit_parts(16, 1, 0));
  size_t noisy = 0;
  for (size_t i = 0; i < fb.samples.size(); ++i) {
    EXPECT_EQ(fb.samples[i], 16u);
    for (int c = 0; c < 3; ++c) EXPECT_GE(fb.variance[3 * i + c], 0.0f);
    noisy += fb.variance[3 * i + 1] > 0;
  }
  EXPECT_GT(noisy, fb.samples.size() / 2);
}

// The variance AOV is the i.i.d. estimate s^2 / n of the variance of the pixel mean. Calibration: a
// 1-spp pixel IS one sample, so two independent 1-spp renders (different seeds) must differ by
// E[(a - b)^2] = 2 sigma^2, with sigma^2 = n x AOV of a 64-spp render: within 15% summed over all pixels
// and channels (measured 1.00). Owen-scrambled Sobol converges faster than i.i.d. sampling, so for
// many samples the AOV is an upper bound: at 32 spp the measured squared difference is at most 1.1 x
// the prediction (measured 0.108: the real error is about a third of the AOV's standard error).
double squared_difference(const FrameBuffers& a, const FrameBuffers& b) {
  double s = 0;
  for (size_t i = 0; i < a.samples.size(); ++i)
    for (int c = 0; c < 3; ++c) s += std::pow(a.rgba[4 * i + c] - b.rgba[4 * i + c], 2);
  return s;
}

TEST(AdaptiveSampling, VarianceAovIsCalibratedAndBoundsTheError) {
  const SceneGeometry g = lit_scene();
  const FrameBuffers v = render_frame(g, lit_parts(64, 3, 0));
  double sigma2 = 0;
  for (size_t i = 0; i < v.samples.size(); ++i)
    for (int c = 0; c < 3; ++c) sigma2 += 64.0 * v.variance[3 * i + c];
  ASSERT_GT(sigma2, 0);
  const double one =
      squared_difference(render_frame(g, lit_parts(1, 1, 0)), render_frame(g, lit_parts(1, 2, 0))) / (2 * sigma2);
  std::printf("1 spp: measured / predicted squared difference %.3f\n", one);
  EXPECT_NEAR(one, 1.0, 0.15);

  const FrameBuffers a = render_frame(g, lit_parts(32, 1, 0)), b = render_frame(g, lit_parts(32, 2, 0));
  double predicted = 0;
  for (size_t i = 0; i < a.variance.size(); ++i) predicted += a.variance[i] + b.variance[i];
  const double many = squared_difference(a, b) / predicted;
  std::printf("32 spp: measured / predicted squared difference %.3f\n", many);
  EXPECT_LT(many, 1.1);
}

// Only the environment, constant: every sample of a pixel is the same, so each stops at the minimum.
TEST(AdaptiveSampling, NoiselessPixelsStopAtTheMinimum) {
  SceneGeometry g;
  RenderParts p = basic_parts(16, 8, 256);
  set_constant_environment(p, 0.3f);
  p.settings.adaptive_threshold = 0.001f;
  EXPECT_EQ(adaptive_min_samples(p.settings), 64);  // max(16, 4 sqrt(256))
  FrameBuffers fb = render_frame(g, p);
  for (uint32_t n : fb.samples) EXPECT_EQ(n, 64u);
  p.settings.adaptive_min_spp = 20;
  fb = render_frame(g, p);
  for (uint32_t n : fb.samples) EXPECT_EQ(n, 20u);
  for (size_t i = 0; i < fb.samples.size(); ++i) EXPECT_FLOAT_EQ(fb.rgba[4 * i], 0.3f);
}

// Pixels that stopped early must be as close to the converged image as the threshold says: the RMS
// display-value error of stopped pixels is at most 1.5 x threshold (it would be 1 x for a perfect
// estimate; the per-pixel variance estimate from 32+ samples scatters). With the threshold, fewer samples.
TEST(AdaptiveSampling, StoppedPixelsMeetTheThreshold) {
  const SceneGeometry g = lit_scene();
  constexpr float kThreshold = 0.005f;
  const FrameBuffers test = render_frame(g, lit_parts(512, 3, kThreshold));
  const FrameBuffers ref = render_frame(g, lit_parts(2048, 4, 0));
  auto display = [](double y) { return std::pow(std::max(y, 0.0), 1 / 2.2); };
  double sum2 = 0, total = 0;
  size_t stopped = 0, full = 0;
  for (size_t i = 0; i < test.samples.size(); ++i) {
    total += test.samples[i];
    if (test.samples[i] == 512u) {
      ++full;
      continue;
    }
    if (luminance(ref, i) < 1e-3) continue;  // the slope is floored there; nothing to compare
    const double e = display(luminance(test, i)) - display(luminance(ref, i));
    sum2 += e * e;
    ++stopped;
  }
  ASSERT_GT(stopped, test.samples.size() / 4);
  const double rms = std::sqrt(sum2 / stopped);
  std::printf("threshold %.4f: %zu pixels stopped early (%zu took all 512), RMS display error %.4f, mean spp %.1f\n",
              kThreshold, stopped, full, rms, total / test.samples.size());
  EXPECT_LT(rms, 1.5 * kThreshold);
  EXPECT_GT(rms, 0.1 * kThreshold);  // the threshold is not trivially over-met (it does stop early)
  EXPECT_LT(total / test.samples.size(), 0.7 * 512);
  // Lowering the threshold takes more samples.
  const FrameBuffers finer = render_frame(g, lit_parts(512, 3, kThreshold / 2));
  double total_finer = 0;
  for (uint32_t n : finer.samples) total_finer += n;
  EXPECT_GT(total_finer, 1.3 * total);
}

TEST(AdaptiveSampling, ThreadCountDoesNotChangeDecisions) {
  const SceneGeometry g = lit_scene();
  const FrameBuffers a = render_frame(g, lit_parts(128, 5, 0.01f, 1)), b = render_frame(g, lit_parts(128, 5, 0.01f, 2));
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(0, std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(a.variance.data(), b.variance.data(), a.variance.size() * sizeof(float)));
}

TEST(AdaptiveSampling, RejectsBadSettings) {
  const SceneGeometry g = lit_scene();
  RenderParts p = lit_parts(16, 1, -0.1f);
  EXPECT_THROW(Renderer(g, p), std::invalid_argument);
  p.settings.adaptive_threshold = std::nanf("");
  EXPECT_THROW(Renderer(g, p), std::invalid_argument);
}

}  // namespace
}  // namespace gt::render
