// View transforms for PNG output (see view_transform.h). ACES fit after Stephen Hill (MJP's
// BakingLab, ACES.hlsl, MIT): sRGB -> AP1-ish input matrix, RRT+ODT rational fit, output matrix.
#include "formats/view_transform.h"

#include <algorithm>
#include <cmath>

#include "render/sampler.h"  // render::hash_u32, the one integer hash of the project

namespace gt::formats {

float srgb_oetf(float x) {
  if (!(x > 0.0f)) return 0.0f;  // also maps NaN to 0
  if (x >= 1.0f) return 1.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

void aces_fitted(float c[3]) {
  // sRGB => XYZ => D65_2_D60 => AP1 => RRT_SAT (row-major, applied as M * c)
  static constexpr float kIn[3][3] = {
      {0.59719f, 0.35458f, 0.04823f}, {0.07600f, 0.90834f, 0.01566f}, {0.02840f, 0.13383f, 0.83777f}};
  // ODT_SAT => XYZ => D60_2_D65 => sRGB
  static constexpr float kOut[3][3] = {
      {1.60475f, -0.53108f, -0.07367f}, {-0.10208f, 1.10813f, -0.00605f}, {-0.00327f, -0.07276f, 1.07602f}};
  float a[3];
  for (int i = 0; i < 3; ++i) a[i] = kIn[i][0] * c[0] + kIn[i][1] * c[1] + kIn[i][2] * c[2];
  for (float& v : a) {
    v = std::max(v, 0.0f);
    v = (v * (v + 0.0245786f) - 0.000090537f) / (v * (0.983729f * v + 0.4329510f) + 0.238081f);
  }
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(kOut[i][0] * a[0] + kOut[i][1] * a[1] + kOut[i][2] * a[2], 0.0f, 1.0f);
}

void apply_view_transform(ViewTransform v, float exposure_stops, const float in[3], float out[3]) {
  const float scale = std::exp2(exposure_stops);
  float c[3];
  for (int i = 0; i < 3; ++i) c[i] = std::isfinite(in[i]) ? in[i] * scale : 0.0f;
  if (v == ViewTransform::kFilmic) aces_fitted(c);
  for (int i = 0; i < 3; ++i) out[i] = srgb_oetf(c[i]);
}

uint16_t quantize16(float v) {
  return static_cast<uint16_t>(std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 65535.0f));
}

uint8_t quantize8(float v) {
  return static_cast<uint8_t>(std::lround(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) * 255.0f));
}

uint8_t quantize8_dithered(float v, int x, int y, int channel) {
  const float c = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
  const uint32_t h =
      render::hash_u32(static_cast<uint32_t>(x) * 0x9E3779B1U ^
                       render::hash_u32(static_cast<uint32_t>(y) * 0x85EBCA77U + static_cast<uint32_t>(channel)));
  // Two uniforms from one hash -> triangular distribution on (-1, 1) LSB.
  const float u1 = static_cast<float>(h & 0xFFFFu) / 65536.0f;
  const float u2 = static_cast<float>(h >> 16) / 65536.0f;
  const float noise = u1 - u2;
  // Endpoints stay exact: 0 and 1 are not dithered, so black stays black and white stays white.
  if (c <= 0.0f) return 0;
  if (c >= 1.0f) return 255;
  return static_cast<uint8_t>(std::clamp(std::lround(c * 255.0f + noise), 0L, 255L));
}

}  // namespace gt::formats
