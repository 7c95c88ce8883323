// Filter importance sampling and per-pixel accumulation into FrameBuffers (pbrt-v4 section 8.8.3).
#include "render/film.h"
#include "common/math.h"

#include "render/render_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gt::render {

namespace {
constexpr int kTableSize = 512;
constexpr int kInverseSize = 4096;
constexpr double kLumR = 0.2126, kLumG = 0.7152, kLumB = 0.0722;  // Rec.709 luminance

// Unbiased sample variance of n >= 2 values from their sum and sum of squares (never negative).
double sample_variance(double sum, double sum_sq, double n) {
  const double mean = sum / n;
  return std::max(0.0, (sum_sq - n * mean * mean) / (n - 1));
}
}  // namespace

int adaptive_min_samples(const RenderSettings& s) {
  if (!(s.adaptive_threshold > 0)) return s.spp;
  const int automatic = std::max(16, static_cast<int>(std::ceil(4.0 * std::sqrt(static_cast<double>(s.spp)))));
  return std::clamp(s.adaptive_min_spp > 0 ? s.adaptive_min_spp : automatic, 2, std::max(2, s.spp));
}

FilterSampler::FilterSampler(PixelFilter filter, float radius_px) : filter_(filter), radius_(radius_px) {
  // Tabulate the CDF of the profile with the trapezoid rule; inverse is linear within a cell, which
  // matches the profile to well under 0.1% at 512 cells.
  cdf_.assign(kTableSize + 1, 0.0f);
  double acc = 0;
  std::vector<double> c(kTableSize + 1, 0.0);
  for (int i = 0; i < kTableSize; ++i) {
    const float x0 = -radius_ + 2 * radius_ * static_cast<float>(i) / kTableSize;
    const float x1 = -radius_ + 2 * radius_ * static_cast<float>(i + 1) / kTableSize;
    acc += 0.5 * (std::max(profile(x0), 0.0f) + std::max(profile(x1), 0.0f));
    c[i + 1] = acc;
  }
  for (int i = 0; i <= kTableSize; ++i) cdf_[i] = static_cast<float>(c[i] / acc);
  inverse_.resize(kInverseSize + 1);
  for (int i = 0; i <= kInverseSize; ++i) inverse_[i] = invert_cdf(static_cast<float>(i) / kInverseSize);
}

float FilterSampler::profile(float x) const {
  if (std::abs(x) > radius_) return 0.0f;
  if (filter_ == PixelFilter::Gaussian) {
    const float sigma = radius_ / 3.0f;
    auto g = [&](float v) { return std::exp(-v * v / (2 * sigma * sigma)); };
    return std::max(0.0f, g(x) - g(radius_));
  }
  // Blackman-Harris window over [-radius, radius].
  const float t = (x + radius_) / (2 * radius_);
  return 0.35875f - 0.48829f * std::cos(2 * kPiF * t) + 0.14128f * std::cos(4 * kPiF * t) -
         0.01168f * std::cos(6 * kPiF * t);
}

float FilterSampler::sample_1d(float u) const {
  const float f = u * kInverseSize;
  const int i = std::min(static_cast<int>(f), kInverseSize - 1);
  const float t = f - static_cast<float>(i);
  return inverse_[i] + (inverse_[i + 1] - inverse_[i]) * t;
}

float FilterSampler::invert_cdf(float u) const {
  const int i =
      std::clamp(static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1, 0, kTableSize - 1);
  const float w = cdf_[i + 1] - cdf_[i];
  const float t = w > 0 ? (u - cdf_[i]) / w : 0.5f;
  return -radius_ + 2 * radius_ * (static_cast<float>(i) + t) / kTableSize;
}

namespace {
// A first hit's normal and albedo into per-parity sums (the pixel's, the half buffers', the feature samples').
void add_first_hit(double* nrm, double* alb, const Imath::V3f& normal_w, const Imath::V3f& albedo_c) {
  nrm[0] += normal_w.x;
  nrm[1] += normal_w.y;
  nrm[2] += normal_w.z;
  alb[0] += albedo_c.x;
  alb[1] += albedo_c.y;
  alb[2] += albedo_c.z;
}
}  // namespace

void PixelAccumulator::add(const Imath::V3f& radiance, float coverage, bool hit, const Imath::V3f& normal_w,
                           const Imath::V3f& albedo_c, float depth_m, uint32_t bone, float offset2) {
  rgb[0] += radiance.x;
  rgb[1] += radiance.y;
  rgb[2] += radiance.z;
  rgb_sq[0] += static_cast<double>(radiance.x) * radiance.x;
  rgb_sq[1] += static_cast<double>(radiance.y) * radiance.y;
  rgb_sq[2] += static_cast<double>(radiance.z) * radiance.z;
  const double y = kLumR * radiance.x + kLumG * radiance.y + kLumB * radiance.z;
  lum_sq += y * y;
  alpha += coverage;
  if (hit) add_first_hit(normal, albedo, normal_w, albedo_c);
  if (offset2 < best_offset2) {
    best_offset2 = offset2;
    depth = hit ? depth_m : FrameBuffers::kBackgroundDepth;
    bone_id = hit ? bone : 0;
  }
  ++samples;
}

void PixelAccumulator::add_half(int parity, const Imath::V3f& radiance, bool hit, const Imath::V3f& normal_w,
                                const Imath::V3f& albedo_c) {
  double* c = half_rgb[parity];
  c[0] += radiance.x;
  c[1] += radiance.y;
  c[2] += radiance.z;
  if (hit) add_first_hit(half_normal[parity], half_albedo[parity], normal_w, albedo_c);
  ++half_samples[parity];
}

void PixelAccumulator::add_feature(int parity, bool hit, const Imath::V3f& normal_w, const Imath::V3f& albedo_c) {
  if (hit) add_first_hit(feature_normal[parity], feature_albedo[parity], normal_w, albedo_c);
  ++feature_samples[parity];
}

void PixelAccumulator::write_halves(FrameBuffers& fb, int x, int y) const {
  const size_t p = static_cast<size_t>(y) * fb.width + x;
  const bool features = feature_samples[0] > 0 && feature_samples[1] > 0;
  for (int h = 0; h < 2; ++h) {
    const double inv = half_samples[h] > 0 ? 1.0 / half_samples[h] : 0.0;
    const double finv = features ? 1.0 / feature_samples[h] : inv;
    const double* nrm = features ? feature_normal[h] : half_normal[h];
    const double* alb = features ? feature_albedo[h] : half_albedo[h];
    const double nl = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    for (int c = 0; c < 3; ++c) {
      fb.color_half[h][3 * p + c] = static_cast<float>(half_rgb[h][c] * inv);
      fb.albedo_half[h][3 * p + c] = static_cast<float>(alb[c] * finv);
      fb.normal_half[h][3 * p + c] = nl > 0 ? static_cast<float>(nrm[c] / nl) : 0.0f;
    }
  }
}

double PixelAccumulator::display_standard_error() const {
  if (samples < 2) return std::numeric_limits<double>::infinity();
  const double n = samples;
  const double sum = kLumR * rgb[0] + kLumG * rgb[1] + kLumB * rgb[2];
  const double mean = sum / n;
  const double var = sample_variance(sum, lum_sq, n);
  const double slope = (1.0 / 2.2) * std::pow(std::max(mean, 1e-3), 1.0 / 2.2 - 1.0);
  return slope * std::sqrt(var / n);
}

void PixelAccumulator::write(FrameBuffers& fb, int x, int y, bool opaque_alpha) const {
  const size_t p = static_cast<size_t>(y) * fb.width + x;
  const double inv = samples > 0 ? 1.0 / samples : 0.0;
  for (int c = 0; c < 3; ++c) fb.rgba[4 * p + c] = static_cast<float>(rgb[c] * inv);
  fb.rgba[4 * p + 3] = opaque_alpha ? 1.0f : static_cast<float>(alpha * inv);
  const double nl = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  for (int c = 0; c < 3; ++c) {
    fb.normal[3 * p + c] = nl > 0 ? static_cast<float>(normal[c] / nl) : 0.0f;
    fb.albedo[3 * p + c] = static_cast<float>(albedo[c] * inv);
  }
  fb.depth[p] = depth;
  fb.bone_id[p] = bone_id;
  fb.samples[p] = static_cast<uint32_t>(samples);
  for (int c = 0; c < 3; ++c)
    fb.variance[3 * p + c] =
        samples > 1 ? static_cast<float>(sample_variance(rgb[c], rgb_sq[c], samples) / samples) : 0.0f;
}

}  // namespace gt::render
