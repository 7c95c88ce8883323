// The denoiser on real renders of the shipped counting scene (issue 14 "tests that can fail"): the
// half-buffer variance matches the variance of independent renders; denoised 16 spp is far closer to a
// high-spp reference than the noisy input; error falls as spp rises. Small resolution keeps it fast;
// the numbers at 640x360 are in docs/denoising.md.
#include "pipeline/frame_denoise.h"
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace gt::pipeline {
namespace {

struct CountingScene {
  std::unique_ptr<Scene> scene;
  render::SceneGeometry geometry;
  explicit CountingScene(const std::string& path) : scene(load_scene(path)), geometry(scene_geometry(*scene)) {}

  render::FrameBuffers render(int frame, int w, int h, int spp, uint32_t seed) const {
    render::RenderParts parts = scene->render;
    parts.settings.width = w;
    parts.settings.height = h;
    parts.settings.spp = spp;
    parts.settings.seed = seed;
    parts.settings.denoise_features = true;
    render::Renderer r(geometry, parts);
    r.set_instance_transforms(instance_transforms(*scene, geometry, parts.settings, frame));
    render::FrameBuffers fb;
    r.render(frame, fb);
    return fb;
  }
};

const std::string kCounting = std::string(GT_SOURCE_DIR) + "/scenes/counting.json";

double rel_mse(const render::FrameBuffers& x, const render::FrameBuffers& ref) {
  double s = 0;
  const size_t n = static_cast<size_t>(x.width) * x.height;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = x.rgba[4 * i + c] - ref.rgba[4 * i + c];
      s += d * d / (static_cast<double>(ref.rgba[4 * i + c]) * ref.rgba[4 * i + c] + 0.01);
    }
  return s / (3.0 * n);
}

render::FrameBuffers denoised(const render::FrameBuffers& fb) {
  const render::FrameBuffers* window[] = {&fb};
  return denoised_frame(window, 0, 0);
}

TEST(DenoiseAgreement, HalfBufferVarianceMatchesIndependentRenders) {
  // 24 renders with different seeds: the empirical variance of each pixel's mean against the
  // half-buffer estimate (A - B)^2 / 4, both averaged over the frame.
  const CountingScene s(kCounting);
  constexpr int kRuns = 24, kW = 64, kH = 36;
  std::vector<render::FrameBuffers> runs;
  for (int k = 0; k < kRuns; ++k) runs.push_back(s.render(12, kW, kH, 16, 100 + k));
  double empirical = 0, estimated = 0;
  const size_t n = static_cast<size_t>(kW) * kH;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      double sum = 0, sum2 = 0;
      for (const auto& fb : runs) {
        const double v = fb.rgba[4 * i + c];
        sum += v;
        sum2 += v * v;
        const double d = fb.color_half[0][3 * i + c] - fb.color_half[1][3 * i + c];
        estimated += d * d / 4.0 / kRuns;
      }
      empirical += (sum2 - sum * sum / kRuns) / (kRuns - 1);
    }
  std::printf("variance of the mean: empirical %.4g, half-buffer estimate %.4g, ratio %.3f\n", empirical / n,
              estimated / n, estimated / empirical);
  EXPECT_NEAR(estimated / empirical, 1.0, 0.10);
}

TEST(DenoiseAgreement, DenoisedSixteenSppIsFarCloserToTheReferenceAndErrorFallsWithSpp) {
  const CountingScene s(kCounting);
  constexpr int kW = 128, kH = 72;
  const render::FrameBuffers ref = s.render(12, kW, kH, 384, 7);
  double previous = 1e30;
  for (int spp : {4, 16, 64}) {
    const render::FrameBuffers noisy = s.render(12, kW, kH, spp, 1);
    const double raw = rel_mse(noisy, ref), den = rel_mse(denoised(noisy), ref);
    std::printf("%2d spp: relMSE noisy %.5f denoised %.5f (%.1fx lower)\n", spp, raw, den, raw / den);
    EXPECT_LT(den, previous) << spp;           // error falls as spp rises
    if (spp == 16) EXPECT_LT(den, 0.5 * raw);  // measured 2.6x at this size (docs/denoising.md: more at 640x360)
    previous = den;
  }
}

TEST(DenoiseAgreement, ANoiseFreeRenderComesBackUnchanged) {
  // The path tracer has no noise-free mode (every sample is random), so: a 1-spp render's even half
  // copied into the odd half, as a renderer without randomness would fill both (zero variance).
  const CountingScene s(kCounting);
  render::FrameBuffers fb = s.render(12, 64, 36, 1, 3);
  fb.color_half[1] = fb.color_half[0];
  fb.albedo_half[1] = fb.albedo_half[0];
  fb.normal_half[1] = fb.normal_half[0];
  const render::FrameBuffers out = denoised(fb);
  double worst = 0;
  for (size_t i = 0; i < fb.color_half[0].size() / 3; ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(static_cast<double>(out.rgba[4 * i + c]) - fb.color_half[0][3 * i + c]));
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace gt::pipeline
