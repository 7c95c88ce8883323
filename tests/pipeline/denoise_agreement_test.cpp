// The denoiser on real renders of the shipped counting scene (issue 14 "tests that can fail"): the
// half-buffer variance matches the variance of independent renders; denoised 16 spp is far closer to a
// high-spp reference than the noisy input; error falls as spp rises. Small resolution keeps it fast;
// the numbers at 640x360 are in docs/denoising.md.
#include "pipeline/frame_denoise.h"
#include "pipeline/frame_pose.h"
#include "pipeline/scene_file.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace gt::pipeline {
namespace {

struct CountingScene {
  std::unique_ptr<Scene> scene;
  render::SceneGeometry geometry;
  explicit CountingScene(const std::string& path) : scene(load_scene(path)), geometry(scene_geometry(*scene)) {}

  // feature_spp < 0: the settings' default. edge_spp: 0 unless given, and no edge radius or hand samples
  // (the tests measure plain spp).
  render::FrameBuffers render(int frame, int w, int h, int spp, uint32_t seed, int feature_spp = -1,
                              int threads = 0, int edge_spp = 0) const {
    render::RenderParts parts = scene->render;
    parts.settings.width = w;
    parts.settings.height = h;
    parts.settings.spp = spp;
    parts.settings.seed = seed;
    parts.settings.denoise_features = true;
    if (feature_spp >= 0) parts.settings.feature_spp = feature_spp;
    parts.settings.edge_spp = edge_spp;
    parts.settings.edge_radius_px = 0;
    parts.settings.hand_spp = 0;
    parts.settings.threads = threads;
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
    if (spp == 16) {
      EXPECT_LT(den, 0.5 * raw);  // measured 2.6x at this size (docs/denoising.md: more at 640x360)
    }
    previous = den;
    if (spp == 16) {
      // The large bandwidth's ridge (denoise::Options::ridge_large) must lower the error: without it
      // the silhouette pixels, whose features are unlike their windows', keep most of their noise.
      denoise::Options unregularised;
      unregularised.ridge_large = unregularised.ridge;
      const denoise::FeatureFrame f = feature_frame(noisy);
      render::FrameBuffers plain = noisy;
      const std::vector<float> c = denoise::denoise(std::span<const denoise::FeatureFrame>(&f, 1), 0, unregularised).color;
      for (size_t i = 0; i < c.size() / 3; ++i)
        for (int k = 0; k < 3; ++k) plain.rgba[4 * i + k] = c[3 * i + k];
      const double without = rel_mse(plain, ref);
      std::printf("16 spp: relMSE denoised without the large bandwidth's ridge %.6f (with: %.6f)\n", without, den);
      EXPECT_LT(den, 0.97 * without);
      // Edge samples (render.edge_spp): the pixels that see two surfaces, where the denoiser removes
      // least noise, take 128 samples (a larger share of the pixels at this size than the 1% at 640x360).
      // Measured 0.000241 against 0.000554.
      const render::FrameBuffers edged = s.render(12, kW, kH, spp, 1, -1, 0, 128);
      const double with_edges = rel_mse(denoised(edged), ref);
      std::printf("16 spp: relMSE denoised with edge_spp 128 %.6f (without: %.6f)\n", with_edges, den);
      EXPECT_LT(with_edges, 0.8 * den);
    }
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

// The half buffers' albedo of a frame: mean of the halves (what the denoiser regresses on) and the
// half-buffer estimate of its variance, (A - B)^2 / 4, per pixel and channel.
struct AlbedoFeature {
  std::vector<double> mean, variance;
};
AlbedoFeature albedo_feature(const render::FrameBuffers& fb) {
  AlbedoFeature a;
  for (size_t i = 0; i < fb.albedo_half[0].size(); ++i) {
    const double x = fb.albedo_half[0][i], y = fb.albedo_half[1][i];
    a.mean.push_back(0.5 * (x + y));
    a.variance.push_back(0.25 * (x - y) * (x - y));
  }
  return a;
}
double mean_squared_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s / static_cast<double>(a.size());
}

TEST(DenoiseAgreement, FeatureSamplesLeaveTheBeautyAloneAndTheirNoiseFallsWithTheirCount) {
  // Frame 18: fingers moving (motion blur) over the backdrop, so the albedo mixes at silhouettes.
  const CountingScene s(kCounting);
  constexpr int kW = 64, kH = 36, kSpp = 4;
  const render::FrameBuffers from_beauty = s.render(18, kW, kH, kSpp, 1, 0);
  const render::FrameBuffers ref = s.render(18, kW, kH, kSpp, 9, 1024);  // another seed: independent features
  // The beauty, its half buffers and the AOVs do not depend on the feature samples.
  const render::FrameBuffers with64 = s.render(18, kW, kH, kSpp, 1, 64);
  EXPECT_EQ(with64.rgba, from_beauty.rgba);
  EXPECT_EQ(with64.color_half[0], from_beauty.color_half[0]);
  EXPECT_EQ(with64.color_half[1], from_beauty.color_half[1]);
  EXPECT_EQ(with64.albedo, from_beauty.albedo);
  EXPECT_EQ(with64.depth, from_beauty.depth);
  EXPECT_EQ(with64.bone_id, from_beauty.bone_id);
  // The feature samples are a pure function of (seed, frame, pixel, index): the same bits on one thread.
  const render::FrameBuffers one_thread = s.render(18, kW, kH, kSpp, 1, 64, 1);
  for (int h = 0; h < 2; ++h) {
    EXPECT_EQ(one_thread.albedo_half[h], with64.albedo_half[h]);
    EXPECT_EQ(one_thread.normal_half[h], with64.normal_half[h]);
  }
  const AlbedoFeature r = albedo_feature(ref);
  double previous = mean_squared_difference(albedo_feature(from_beauty).mean, r.mean);
  std::printf("albedo feature error, %d beauty samples: %.3g\n", kSpp, previous);
  for (int fs : {16, 64, 256}) {
    const double e = mean_squared_difference(albedo_feature(s.render(18, kW, kH, kSpp, 1, fs)).mean, r.mean);
    std::printf("albedo feature error, %3d feature samples: %.3g\n", fs, e);
    // 4x the samples: at least 3x less error (stratified samples of an edge: more than 4x)
    EXPECT_LT(e, previous / 3.0) << fs;
    previous = e;
  }
}

TEST(DenoiseAgreement, FeatureSamplesHaveTheBeautySamplesExpectation) {
  // The feature samples must see the pixel as the colour does: the same pixel filter, lens and shutter
  // sampling, so at a (moving) silhouette their albedo converges to the beauty samples' mixture. Many
  // samples of both (independent seeds), frame 10 (fist -> one, fingers moving): over the pixels whose
  // albedo is noisy (silhouettes: constant surfaces have none), the summed squared difference of the
  // two means over the summed variances (half-buffer estimates) is about 1 when the expectations
  // agree. Sampling the pixel centre instead makes it many times larger.
  const CountingScene s(kCounting);
  constexpr int kW = 64, kH = 36;
  const AlbedoFeature beauty = albedo_feature(s.render(10, kW, kH, 256, 5, 0));
  const AlbedoFeature features = albedo_feature(s.render(10, kW, kH, 1, 6, 1024));
  double d2 = 0, v = 0;
  int mixed = 0;
  for (size_t i = 0; i < beauty.mean.size(); ++i) {
    const double vi = beauty.variance[i] + features.variance[i];
    if (!(vi > 1e-8)) continue;
    const double d = beauty.mean[i] - features.mean[i];
    d2 += d * d;
    v += vi;
    ++mixed;
  }
  std::printf("albedo, beauty (256 samples) vs features (1024): squared difference / variance %.3f over %d noisy values\n",
              d2 / v, mixed);
  EXPECT_GT(mixed, 100);
  EXPECT_LT(d2 / v, 1.5);
}

}  // namespace
}  // namespace gt::pipeline
