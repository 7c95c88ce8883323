// The denoiser on synthetic buffers with answers known in closed form (denoise/denoiser.h).
#include "denoise/denoiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace {

using gt::denoise::FeatureFrame;
using gt::denoise::Options;

// Owns the buffers a FeatureFrame points into.
struct Buffers {
  int w = 0, h = 0;
  std::vector<float> color[2], albedo, normal, depth;
  std::vector<uint32_t> id;

  Buffers(int width, int height) : w(width), h(height) {
    const size_t n = static_cast<size_t>(w) * h;
    color[0].assign(3 * n, 0.0f);
    color[1].assign(3 * n, 0.0f);
    albedo.assign(3 * n, 0.5f);
    normal.assign(3 * n, 0.0f);
    for (size_t i = 0; i < n; ++i) normal[3 * i + 2] = 1.0f;
    depth.assign(n, 1.0f);
    id.assign(n, 1u);
  }
  size_t at(int x, int y) const { return static_cast<size_t>(y) * w + x; }
  FeatureFrame frame() const {
    FeatureFrame f;
    f.width = w;
    f.height = h;
    for (int k = 0; k < 2; ++k) {
      f.color[k] = color[k];
      f.albedo[k] = albedo;
      f.normal[k] = normal;
    }
    f.depth = depth;
    f.id = id;
    return f;
  }
  // Fills both halves with `value(x, y, c)` plus independent Gaussian noise of deviation sigma.
  template <class F>
  void fill(F value, float sigma, uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0.0f, 1.0f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < 2; ++k) color[k][3 * at(x, y) + c] = value(x, y, c) + sigma * g(rng);
  }
};

std::vector<float> run(const Buffers& b, const Options& o = {}) {
  const FeatureFrame f = b.frame();
  return gt::denoise::denoise(std::span<const FeatureFrame>(&f, 1), 0, o).color;
}

TEST(AffineFit, RecoversAnAffineFunctionOfTheFeaturesForAnyWeights) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int dims = 7, n = 60;
  std::vector<float> f(n * dims), v(n * 3), w(n);
  const float a[3] = {0.3f, -0.1f, 0.7f};
  for (int q = 0; q < n; ++q) {
    w[q] = u(rng);
    for (int j = 0; j < dims; ++j) f[q * dims + j] = u(rng);
    for (int c = 0; c < 3; ++c) {
      float s = a[c];
      for (int j = 0; j < dims; ++j) s += 0.2f * static_cast<float>((j + 1) * (c + 1) % 5 - 2) * f[q * dims + j];
      v[q * 3 + c] = s;
    }
  }
  const std::vector<float> at = {0.5f, 0.2f, 0.9f, 0.1f, 0.4f, 0.6f, 0.3f};
  float out[3];
  gt::denoise::affine_fit(dims, f, v, w, at, out);
  for (int c = 0; c < 3; ++c) {
    float expect = a[c];
    for (int j = 0; j < dims; ++j) expect += 0.2f * static_cast<float>((j + 1) * (c + 1) % 5 - 2) * at[j];
    EXPECT_NEAR(out[c], expect, 1e-4) << c;
  }
  // A zero-order (weighted mean) filter would be far off: the check above can fail.
  float mean = 0, wsum = 0;
  for (int q = 0; q < n; ++q) mean += w[q] * v[q * 3], wsum += w[q];
  float expect0 = a[0];
  for (int j = 0; j < dims; ++j) expect0 += 0.2f * static_cast<float>((j + 1) % 5 - 2) * at[j];
  EXPECT_GT(std::abs(mean / wsum - expect0), 1e-2);
}

TEST(Denoise, ColourExactlyAffineInTheFeaturesIsRecoveredExactly) {
  // Albedo, normal and depth vary over the image; the colour is an affine function of them. The half
  // buffers are that colour plus and minus a constant, so each half is itself affine in the features
  // (its regression is exact) while the half-buffer variance, and so the NL-means weights, are not zero.
  Buffers b(48, 40);
  std::vector<float> truth(3 * 48 * 40);
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x) {
      const size_t i = b.at(x, y);
      const float fx = x / 47.0f, fy = y / 39.0f;
      b.albedo[3 * i + 0] = 0.2f + 0.6f * fx;
      b.albedo[3 * i + 1] = 0.3f + 0.4f * fy * fy;
      b.albedo[3 * i + 2] = 0.5f + 0.3f * std::sin(6.0f * fx);
      const float nx = 0.5f * std::sin(3.0f * fy), nz = std::sqrt(1.0f - nx * nx);
      b.normal[3 * i + 0] = nx;
      b.normal[3 * i + 1] = 0.0f;
      b.normal[3 * i + 2] = nz;
      b.depth[i] = 0.5f + fx * fy;
      for (int c = 0; c < 3; ++c) {
        const float v = 0.1f + (0.8f + 0.1f * c) * b.albedo[3 * i + c] + 0.3f * nx - 0.1f * nz + 0.05f / b.depth[i];
        truth[3 * i + c] = v;
        const float offset = 0.02f * (c + 1);
        b.color[0][3 * i + c] = v + offset;
        b.color[1][3 * i + c] = v - offset;
      }
    }
  const std::vector<float> out = run(b);
  double worst = 0;
  for (size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, std::abs(static_cast<double>(out[i]) - truth[i]));
  EXPECT_LT(worst, 1e-4);
}

TEST(Denoise, NoiseFreeInputComesBackUnchanged) {
  // Both halves identical (no noise, e.g. a 1-spp render of a scene without randomness): zero variance.
  Buffers b(40, 32);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 2.0f);
  for (size_t i = 0; i < b.color[0].size(); ++i) b.color[0][i] = b.color[1][i] = u(rng);
  for (size_t i = 0; i < b.albedo.size(); ++i) b.albedo[i] = 0.25f * u(rng);
  const std::vector<float> out = run(b);
  double worst = 0;
  for (size_t i = 0; i < out.size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(out[i]) - b.color[0][i]));
  EXPECT_LT(worst, 1e-4);
}

// Standard deviation of a-b over the pixels at least `margin` from the border.
double deviation(const Buffers& b, const std::vector<float>& img, float truth, int margin) {
  double s = 0;
  int n = 0;
  for (int y = margin; y < b.h - margin; ++y)
    for (int x = margin; x < b.w - margin; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = img[3 * b.at(x, y) + c] - truth;
        s += d * d;
        ++n;
      }
  return std::sqrt(s / n);
}

TEST(Denoise, IidNoiseOnAConstantIsReducedByTheWindowFactor) {
  // Constant features: each window's regression is a weighted mean over its (2r+1)^2 = 121 pixels, and
  // the collaborative output averages the windows covering a pixel, so a pixel's value is a linear
  // combination (weights summing to 1) of the (4r+1)^2 = 441 pixels within 2r. Uniform weights over
  // them would reduce the standard deviation by sqrt(441) = 21; NL-means weights on pure noise are not
  // uniform, so less, but no such filter can do better than 21.
  Buffers b(96, 96);
  const float sigma = 0.1f;
  b.fill([](int, int, int) { return 0.5f; }, sigma, 11);
  std::vector<float> noisy(b.color[0].size());
  for (size_t i = 0; i < noisy.size(); ++i) noisy[i] = 0.5f * (b.color[0][i] + b.color[1][i]);
  const double before = deviation(b, noisy, 0.5f, 8), after = deviation(b, run(b), 0.5f, 8);
  EXPECT_NEAR(before, sigma / std::sqrt(2.0), 0.005);  // the mean of two halves
  const double factor = before / after;
  std::printf("noise reduction factor %.2f (collaborative footprint bound 21)\n", factor);
  EXPECT_GT(factor, 8.0);
  EXPECT_LT(factor, 21.0 * 1.1);
}

TEST(Denoise, NoColourCrossesABoneIdEdge) {
  // Same features on both sides (albedo cannot tell them apart), only the id changes at x = 32.
  Buffers b(64, 48);
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x) b.id[b.at(x, y)] = x < 32 ? 3u : 7u;
  b.fill([](int x, int, int) { return x < 32 ? 0.2f : 0.8f; }, 0.05f, 17);
  const std::vector<float> out = run(b);
  // Column means next to the edge: a one-pixel blur would put 0.35 / 0.65 there; noise of a column mean
  // is about 0.003 (noisy input), so 0.01 means under 2% of the 0.6 step crossed.
  for (int x : {30, 31, 32, 33}) {
    double m = 0;
    for (int y = 0; y < b.h; ++y)
      for (int c = 0; c < 3; ++c) m += out[3 * b.at(x, y) + c];
    m /= 3.0 * b.h;
    EXPECT_NEAR(m, x < 32 ? 0.2 : 0.8, 0.01) << "column " << x;
  }
  // The edge pixels are denoised too (patch pairs across the edge do not count against a neighbour):
  // the residual deviation in the edge columns is well below the noisy input's 0.035.
  double s = 0;
  int n = 0;
  for (int y = 8; y < b.h - 8; ++y)
    for (int x : {31, 32})
      for (int c = 0; c < 3; ++c, ++n) s += std::pow(out[3 * b.at(x, y) + c] - (x < 32 ? 0.2 : 0.8), 2);
  EXPECT_LT(std::sqrt(s / n), 0.015);
}

TEST(Denoise, AHardAlbedoEdgeStaysSharp) {
  // Two quads of different albedo, the same id (one object): colour = 0.9 * albedo + 0.05.
  Buffers b(64, 48);
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x)
      for (int c = 0; c < 3; ++c) b.albedo[3 * b.at(x, y) + c] = x < 32 ? 0.1f : 0.7f;
  b.fill([](int x, int, int) { return 0.05f + 0.9f * (x < 32 ? 0.1f : 0.7f); }, 0.05f, 23);
  const std::vector<float> out = run(b);
  for (int x : {30, 31, 32, 33}) {
    double m = 0;
    for (int y = 0; y < b.h; ++y)
      for (int c = 0; c < 3; ++c) m += out[3 * b.at(x, y) + c];
    m /= 3.0 * b.h;
    EXPECT_NEAR(m, x < 32 ? 0.14 : 0.68, 0.01) << "column " << x;
  }
}

TEST(Denoise, AFireflyStaysInsideTheFilterFootprint) {
  Buffers b(64, 64);
  b.fill([](int, int, int) { return 0.5f; }, 0.02f, 29);
  const std::vector<float> clean = run(b);
  for (int c = 0; c < 3; ++c) b.color[0][3 * b.at(32, 32) + c] = 200.0f;  // one sample's worth, in half 0
  const std::vector<float> fire = run(b);
  // Footprint: the firefly's own value enters the fits of the windows that contain it (centres within
  // r = 5), which are evaluated within r of their centre: 10 px. Its variance (box 2) moves the
  // NL-means weights of patches (radius 1) within 3 px, hence the fits of windows centred within 8 px,
  // evaluated within 13 px; the SURE blend box (3) makes 16 px.
  int outside_changed = 0;
  double inside_max = 0;
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x) {
      const int d = std::max(std::abs(x - 32), std::abs(y - 32));
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * b.at(x, y) + c;
        if (d > 16)
          outside_changed += fire[i] != clean[i];
        else if (d > 10)
          inside_max = std::max(inside_max, std::abs(static_cast<double>(fire[i]) - clean[i]));
      }
    }
  EXPECT_EQ(outside_changed, 0);
  // Beyond the windows that contain it the firefly's energy does not arrive (only weights move).
  EXPECT_LT(inside_max, 0.05);
}

TEST(Denoise, BitIdenticalForAnyThreadCount) {
  Buffers b(70, 45);  // not a multiple of the tile size
  b.fill([](int x, int y, int c) { return 0.3f + 0.002f * x * (c + 1) + 0.004f * y; }, 0.1f, 31);
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x) b.id[b.at(x, y)] = (x / 20 + y / 15) % 3;
  Options one, two, all;
  one.threads = 1;
  two.threads = 2;
  all.threads = 0;
  const auto a = run(b, one), c = run(b, two), d = run(b, all);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.data(), d.data(), a.size() * sizeof(float)), 0);
}

// Mean absolute frame-to-frame difference of a sequence of images (the flicker figure).
double flicker(const std::vector<std::vector<float>>& s) {
  double d = 0;
  size_t n = 0;
  for (size_t f = 1; f < s.size(); ++f)
    for (size_t i = 0; i < s[f].size(); ++i, ++n) d += std::abs(s[f][i] - s[f - 1][i]);
  return d / n;
}

TEST(Denoise, TemporalWindowReducesFlickerOnAHeldPose) {
  // Five frames of the same still image with independent noise: frame-to-frame differences of the
  // single-frame results are residual noise; filtering over three frames reduces them.
  std::vector<Buffers> seq;
  for (int f = 0; f < 5; ++f) {
    seq.emplace_back(48, 48);
    seq.back().fill([](int x, int, int) { return x < 24 ? 0.3f : 0.6f; }, 0.1f, 100 + f);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        for (int c = 0; c < 3; ++c) seq.back().albedo[3 * seq.back().at(x, y) + c] = x < 24 ? 0.3f : 0.6f;
  }
  std::vector<FeatureFrame> frames;
  for (const Buffers& b : seq) frames.push_back(b.frame());
  const Options o;
  std::vector<std::vector<float>> single, temporal;
  for (int f = 1; f <= 3; ++f) {
    single.push_back(gt::denoise::denoise(std::span<const FeatureFrame>(&frames[f], 1), 0, o).color);
    temporal.push_back(gt::denoise::denoise(std::span<const FeatureFrame>(&frames[f - 1], 3), 1, o).color);
  }
  const double fs = flicker(single), ft = flicker(temporal);
  std::printf("flicker single %.5f temporal %.5f\n", fs, ft);
  EXPECT_LT(ft, 0.75 * fs);
}

TEST(Denoise, SpaceTimeWindowsFlickerLessAndDoNotDependOnThreads) {
  // As above, over three frames: windows centred on every frame's grid (the default) against windows
  // on the centre frame only; and the temporal result is bit-identical for any thread count.
  std::vector<Buffers> seq;
  for (int f = 0; f < 6; ++f) {
    seq.emplace_back(70, 45);
    seq.back().fill([](int x, int y, int c) { return 0.3f + 0.002f * x * (c + 1) + 0.004f * y; }, 0.1f, 200 + f);
    for (int y = 0; y < 45; ++y)
      for (int x = 0; x < 70; ++x) seq.back().id[seq.back().at(x, y)] = (x / 20 + y / 15) % 3;
  }
  std::vector<FeatureFrame> frames;
  for (const Buffers& b : seq) frames.push_back(b.frame());
  Options st, centre_only;
  centre_only.space_time_windows = false;
  std::vector<std::vector<float>> a, b;
  for (int f = 1; f <= 4; ++f) {
    a.push_back(gt::denoise::denoise(std::span<const FeatureFrame>(&frames[f - 1], 3), 1, st).color);
    b.push_back(gt::denoise::denoise(std::span<const FeatureFrame>(&frames[f - 1], 3), 1, centre_only).color);
  }
  const double fst = flicker(a), fc = flicker(b);
  std::printf("flicker space-time %.5f centre-frame windows %.5f\n", fst, fc);
  EXPECT_LT(fst, fc);
  Options one, two;
  one.threads = 1;
  two.threads = 2;
  const auto r1 = gt::denoise::denoise(std::span<const FeatureFrame>(&frames[0], 3), 1, one).color;
  const auto r2 = gt::denoise::denoise(std::span<const FeatureFrame>(&frames[0], 3), 1, two).color;
  ASSERT_EQ(r1.size(), r2.size());
  EXPECT_EQ(std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(r1.data(), a[0].data(), r1.size() * sizeof(float)), 0);
}

TEST(Denoise, RejectsMismatchedFrames) {
  Buffers a(16, 16), b(16, 8);
  const FeatureFrame frames[2] = {a.frame(), b.frame()};
  EXPECT_THROW(gt::denoise::denoise(std::span<const FeatureFrame>(frames, 2), 0, Options{}), std::invalid_argument);
}

}  // namespace

// --- The temporal blend (denoise::temporal_blend) ---

TEST(Denoise, ErrorEstimateTracksTheActualError) {
  // A smooth gradient with noise: the per-pixel error estimate, averaged over the image, is within a
  // factor 2 of the actual mean squared error of the output (it is the blend's scale for "alike").
  Buffers b(64, 48);
  const auto truth = [](int x, int y, int c) { return 0.3f + 0.003f * x * (c + 1) + 0.002f * y; };
  b.fill(truth, 0.08f, 5);
  const FeatureFrame f = b.frame();
  Options o;
  o.error_estimate = true;
  const gt::denoise::Result r = gt::denoise::denoise(std::span<const FeatureFrame>(&f, 1), 0, o);
  ASSERT_EQ(r.error.size(), static_cast<size_t>(b.w * b.h));
  double actual = 0, estimated = 0;
  for (int y = 0; y < b.h; ++y)
    for (int x = 0; x < b.w; ++x) {
      const size_t i = b.at(x, y);
      for (int c = 0; c < 3; ++c) actual += std::pow(r.color[3 * i + c] - truth(x, y, c), 2) / 3;
      estimated += r.error[i];
      EXPECT_GE(r.error[i], 0.0f);
    }
  std::printf("mean squared error actual %.3g estimated %.3g\n", actual / (b.w * b.h), estimated / (b.w * b.h));
  EXPECT_GT(estimated, 0.5 * actual);
  EXPECT_LT(estimated, 2.0 * actual);
}

// Frames of a still value 0.5 with independent noise of deviation sigma (error sigma^2), as the blend
// sees them; `changed(x, y)` pixels of the centre frame (index 1) hold 0.9 instead.
struct BlendSet {
  int w = 40, h = 30;
  float sigma = 0.01f;
  std::vector<std::vector<float>> color, error;
  std::vector<std::vector<uint32_t>> id;
  template <class F>
  BlendSet(int frames, F changed) {
    std::mt19937 rng(77);
    std::normal_distribution<float> g(0.0f, 1.0f);
    const size_t n = static_cast<size_t>(w) * h;
    for (int f = 0; f < frames; ++f) {
      color.emplace_back(3 * n);
      error.emplace_back(n, sigma * sigma);
      id.emplace_back(n, 1u);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < 3; ++c)
            color[f][3 * (static_cast<size_t>(y) * w + x) + c] = (f == 1 && changed(x, y) ? 0.9f : 0.5f) + sigma * g(rng);
    }
  }
  std::vector<float> blend(int threads = 0) const {
    std::vector<gt::denoise::BlendFrame> frames(color.size());
    for (size_t f = 0; f < color.size(); ++f) frames[f] = {w, h, color[f], error[f], id[f]};
    gt::denoise::BlendOptions o;
    o.threads = threads;
    return gt::denoise::temporal_blend(frames, 1, o);
  }
};

TEST(TemporalBlend, AveragesAlikeFramesAndLeavesAChangedRegionAlone) {
  // Three frames; in the centre frame the right half changed (a shadow moved away, a highlight arrived)
  // by 40 sigma. Where the frames agree the blend is their mean (variance about a third); where they do
  // not, the centre frame's own value comes back: nothing of the neighbours' 0.5 lags into it.
  const BlendSet s(3, [](int x, int) { return x >= 20; });
  const std::vector<float> out = s.blend();
  double var_in = 0, var_out = 0, worst_lag = 0;
  int n_left = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x)
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * (static_cast<size_t>(y) * s.w + x) + c;
        if (x < 18) {  // away from the change (the patch reaches 1 pixel)
          var_in += std::pow(s.color[1][i] - 0.5, 2);
          var_out += std::pow(out[i] - 0.5, 2);
          ++n_left;
        } else if (x >= 20) {
          worst_lag = std::max(worst_lag, std::abs(static_cast<double>(out[i]) - s.color[1][i]));
        }
      }
  std::printf("variance kept %.3f, largest pull of a changed pixel %.2g\n", var_out / var_in, worst_lag);
  EXPECT_LT(var_out / var_in, 0.45);
  EXPECT_GT(var_out / var_in, 0.25);  // three frames' mean, not more (the weights stay near 1)
  EXPECT_LT(worst_lag, 1e-6);
}

TEST(TemporalBlend, NeverCrossesAnIdChangeAndDoesNotDependOnThreads) {
  // A neighbour's pixels on another id (another bone, or a point that left the image) take no weight,
  // even where their colour agrees: the centre value comes back bit for bit.
  BlendSet s(3, [](int, int) { return false; });
  for (int f : {0, 2})
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 10; ++x) s.id[f][static_cast<size_t>(y) * s.w + x] = 2u;
  const std::vector<float> out = s.blend(1), two = s.blend(2);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x)
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * (static_cast<size_t>(y) * s.w + x) + c;
        EXPECT_EQ(out[i], s.color[1][i]) << x << "," << y;
      }
  ASSERT_EQ(out.size(), two.size());
  EXPECT_EQ(std::memcmp(out.data(), two.data(), out.size() * sizeof(float)), 0);
  // and elsewhere the neighbours did count
  const size_t from = 3 * 20 * static_cast<size_t>(s.w);
  size_t moved = 0;
  for (size_t i = from; i < out.size(); ++i) moved += out[i] != s.color[1][i];
  EXPECT_GT(moved, (out.size() - from) * 9 / 10);
}

TEST(TemporalBlend, RejectsFramesOfAnotherSize) {
  BlendSet s(2, [](int, int) { return false; });
  std::vector<gt::denoise::BlendFrame> frames = {{s.w, s.h, s.color[0], s.error[0], s.id[0]},
                                                 {s.w, s.h - 1, s.color[1], s.error[1], s.id[1]}};
  EXPECT_THROW(gt::denoise::temporal_blend(frames, 0, {}), std::invalid_argument);
}
