// Golden comparison: identical images pass with zero error, a changed pixel is found and located,
// too many failing pixels fail the image, diff images appear only on failure, the z-test passes
// noise and catches bias.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <OpenImageIO/imagebufalgo.h>

#include "golden/golden_compare.h"

namespace fs = std::filesystem;
using namespace gt::golden;

namespace {
OIIO::ImageBuf ramp(int w = 64, int h = 64) {
  OIIO::ImageBuf img(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v[3] = {x / float(w), y / float(h), 0.5f};
      img.setpixel(x, y, v);
    }
  return img;
}
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(GT_BINARY_DIR) / "test-tmp" / ("golden-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(GoldenCompare, IdenticalPasses) {
  const auto r = compare_images(ramp(), ramp());
  EXPECT_TRUE(r.comparable);
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_EQ(r.pixels_failed, 0u);
  EXPECT_EQ(r.pixels, 64u * 64u);
}

TEST(GoldenCompare, FindsOneChangedPixel) {
  OIIO::ImageBuf b = ramp();
  float v[3];
  b.getpixel(10, 20, v);
  v[1] += 0.5f;
  v[2] += 0.25f;  // two channels of one pixel: still one failing pixel
  b.setpixel(10, 20, v);
  CompareThresholds strict;
  strict.fail_fraction = 0.0;
  const auto r = compare_images(b, ramp(), strict);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.pixels_failed, 1u);
  EXPECT_NEAR(r.max_error, 0.5, 1e-6);
  EXPECT_EQ(r.max_x, 10);
  EXPECT_EQ(r.max_y, 20);
  EXPECT_EQ(r.max_channel, "G");
  EXPECT_NE(r.summary().find("fail"), std::string::npos);
  // Cycles' rule tolerates one pixel in 4096 (< 1%), by design for fireflies.
  EXPECT_TRUE(compare_images(b, ramp()).passed);
}

TEST(GoldenCompare, TooManyPixelsFailAndDiffWritten) {
  const fs::path d = fresh_dir("diff");
  OIIO::ImageBuf b = ramp();
  for (int x = 0; x < 64; ++x) {  // one full row = 1.56% of pixels
    float v[3];
    b.getpixel(x, 5, v);
    v[0] += 0.1f;
    b.setpixel(x, 5, v);
  }
  ASSERT_TRUE(ramp().write((d / "ref.exr").string()));
  ASSERT_TRUE(b.write((d / "test.exr").string()));
  const auto pass = compare_image_files(d / "ref.exr", d / "ref.exr", {}, d / "diff-pass.png");
  EXPECT_TRUE(pass.passed);
  EXPECT_FALSE(fs::exists(d / "diff-pass.png"));
  const auto r = compare_image_files(d / "test.exr", d / "ref.exr", {}, d / "diff.png");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.pixels_failed, 64u);
  ASSERT_TRUE(fs::exists(d / "diff.png"));
  OIIO::ImageBuf diff((d / "diff.png").string());
  float v[3];
  diff.getpixel(7, 5, v);
  EXPECT_NEAR(v[0], 1.0f, 0.01f) << "0.1 difference * scale 10";
  diff.getpixel(7, 6, v);
  EXPECT_EQ(v[0], 0.0f);
}

TEST(GoldenCompare, SizeAndChannelProblemsNeverPass) {
  const auto r = compare_images(ramp(64, 64), ramp(64, 32));
  EXPECT_FALSE(r.comparable);
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.summary().find("size mismatch"), std::string::npos);
  CompareThresholds t;
  t.channels = {"R", "Z"};
  const auto m = compare_images(ramp(), ramp(), t);
  EXPECT_FALSE(m.passed);
  EXPECT_NE(m.problem.find("\"Z\""), std::string::npos);
}

TEST(GoldenCompare, ChannelsMatchedByName) {
  // Same data, channels stored in a different order (as OpenEXR's sorted storage does).
  OIIO::ImageBuf a = ramp();
  OIIO::ImageBuf b = OIIO::ImageBufAlgo::channels(a, 3, {2, 0, 1}, {}, {"B", "R", "G"});
  EXPECT_TRUE(compare_images(a, b).passed);
  EXPECT_EQ(compare_images(a, b).max_error, 0.0);
}

TEST(GoldenCompare, ZTestPassesNoiseAndCatchesBias) {
  const int w = 64, h = 64, spp = 16;
  const float var = 0.04f;  // per-sample variance
  OIIO::ImageBuf ref(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)), variance(ref.spec()), noisy(ref.spec()),
      biased(ref.spec());
  OIIO::ImageBufAlgo::fill(ref, {0.5f, 0.5f, 0.5f});
  OIIO::ImageBufAlgo::fill(variance, {var, var, var});
  const float sd = std::sqrt(var / spp);
  uint32_t state = 12345u;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / 16777216.0f + 1e-7f;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float n[3], b[3];
      for (int c = 0; c < 3; ++c) {
        const float g = std::sqrt(-2.0f * std::log(uniform())) * std::cos(6.2831853f * uniform());
        n[c] = 0.5f + sd * g;
        b[c] = n[c] + 8.0f * sd;  // bias of 8 standard deviations
      }
      noisy.setpixel(x, y, n);
      biased.setpixel(x, y, b);
    }
  const auto ok = z_test(noisy, spp, ref, variance);
  EXPECT_TRUE(ok.comparable);
  EXPECT_TRUE(ok.passed) << ok.fraction_passed;
  EXPECT_GT(ok.alpha_sidak, 0.0);
  const auto bad = z_test(biased, spp, ref, variance);
  EXPECT_FALSE(bad.passed);
  EXPECT_LT(bad.fraction_passed, 0.01);
  // The plain metric would call the noisy image a failure at this noise level (sd 0.05 > 0.016):
  EXPECT_FALSE(compare_images(noisy, ref).passed);
}
