// Pixel reconstruction by filter importance sampling (Ernst et al. 2006; pbrt-v4 section 8.8.3): each
// camera sample is offset from its pixel centre with density proportional to the (separable) filter and
// all samples weigh the same, so a pixel is the plain mean of its own samples. Blackman-Harris (as
// Cycles) or a truncated Gaussian (sigma = radius / 3, as pbrt-v4's default 1.5 px / 0.5), radius in px.
#pragma once

#include "render/frame_buffers.h"

#include <Imath/ImathVec.h>

#include <vector>

namespace gt::render {

enum class PixelFilter;

class FilterSampler {
 public:
  FilterSampler(PixelFilter filter, float radius_px);
  // Offset from the pixel centre in pixels, each component in [-radius, radius].
  Imath::V2f sample(const Imath::V2f& u) const { return {sample_1d(u.x), sample_1d(u.y)}; }
  float radius() const { return radius_; }
  // The filter's 1-D profile (unnormalised) at offset x, for tests.
  float profile(float x) const;

 private:
  float sample_1d(float u) const;
  float invert_cdf(float u) const;
  PixelFilter filter_;
  float radius_;
  std::vector<float> cdf_;      // tabulated CDF over [-radius, radius], piecewise linear inverse
  std::vector<float> inverse_;  // the inverse CDF at uniform u steps, interpolated linearly (O(1) sampling)
};

// Per-pixel accumulator for one pixel's samples (owned by the one task that renders the pixel).
struct PixelAccumulator {
  double rgb[3] = {0, 0, 0};
  double rgb_sq[3] = {0, 0, 0};  // sums of squares, for the variance of the mean
  double lum_sq = 0;             // sum of squared Rec.709 luminance (adaptive sampling)
  double alpha = 0;
  double normal[3] = {0, 0, 0};
  double albedo[3] = {0, 0, 0};
  float best_offset2 = 1e30f;  // squared filter offset of the sample nearest the pixel centre
  float depth = FrameBuffers::kBackgroundDepth;
  uint32_t bone_id = 0;
  int samples = 0;
  double half_rgb[2][3] = {};  // add_half: per parity sums
  double half_normal[2][3] = {};
  double half_albedo[2][3] = {};
  int half_samples[2] = {0, 0};
  // add_feature: the primary-only feature samples' sums per half (RenderSettings::feature_spp); when
  // there are any, write_halves writes their albedo and normal instead of the beauty samples'.
  double feature_normal[2][3] = {};
  double feature_albedo[2][3] = {};
  int feature_samples[2] = {0, 0};

  // One camera sample: radiance, coverage, first-hit data (hit false = background).
  void add(const Imath::V3f& radiance, float coverage, bool hit, const Imath::V3f& normal_w, const Imath::V3f& albedo_c,
           float depth_m, uint32_t bone, float offset2);
  // Also the sample's share of the half buffers (denoiser features): parity = sample index % 2.
  void add_half(int parity, const Imath::V3f& radiance, bool hit, const Imath::V3f& normal_w,
                const Imath::V3f& albedo_c);
  // One primary-only feature sample of half `parity` (first hit or background).
  void add_feature(int parity, bool hit, const Imath::V3f& normal_w, const Imath::V3f& albedo_c);
  // Standard error of the mean luminance, carried to display values by the slope of Y^(1/2.2) at the
  // mean (Y floored at 1e-3 so black pixels do not need infinite precision). Infinite below 2 samples.
  double display_standard_error() const;
  // Writes the mean into pixel (x, y) of fb (already sized).
  void write(FrameBuffers& fb, int x, int y, bool opaque_alpha) const;
  // Writes the half-buffer means into pixel (x, y) of fb's half buffers (fb.resize_halves() done).
  void write_halves(FrameBuffers& fb, int x, int y) const;
};

}  // namespace gt::render
