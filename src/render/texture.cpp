// Texture lookup (bilinear, glTF default REPEAT wrap, uv origin at the image's top-left, glTF 2.0 spec
// section 3.8) and conversion of decoded 8/16-bit images to linear float texels (sRGB decode per
// IEC 61966-2-1 for base colour and emissive maps).
#include "render/texture.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace gt::render {

float srgb_to_linear(float c) {
  if (c <= 0.04045f) return c / 12.92f;
  return std::pow((c + 0.055f) / 1.055f, 2.4f);
}

namespace {
int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}
}  // namespace

Imath::V4f Texture::sample(const Imath::V2f& uv) const {
  Imath::V4f out(0, 0, 0, 1);
  if (width <= 0 || height <= 0 || channels <= 0) return out;
  float u = std::isfinite(uv.x) ? uv.x : 0.0f;
  float v = std::isfinite(uv.y) ? uv.y : 0.0f;
  // Keep the float texel coordinate small so large uv (tiling) does not lose precision.
  u -= std::floor(u);
  v -= std::floor(v);
  const float x = u * width - 0.5f, y = v * height - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int x0 = wrap(static_cast<int>(fx0), width), x1 = wrap(static_cast<int>(fx0) + 1, width);
  const int y0 = wrap(static_cast<int>(fy0), height), y1 = wrap(static_cast<int>(fy0) + 1, height);
  const int nc = channels < 4 ? channels : 4;
  const auto texel = [&](int xi, int yi, int c) {
    return texels[(static_cast<size_t>(yi) * width + xi) * channels + c];
  };
  for (int c = 0; c < nc; ++c) {
    out[c] = (1 - fy) * ((1 - fx) * texel(x0, y0, c) + fx * texel(x1, y0, c)) +
             fy * ((1 - fx) * texel(x0, y1, c) + fx * texel(x1, y1, c));
  }
  return out;
}

Texture texture_from_pixels(int width, int height, int channels, int bits, const unsigned char* data, size_t size_bytes,
                            bool srgb) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || (bits != 8 && bits != 16))
    throw std::invalid_argument("texture_from_pixels: unsupported image layout");
  const size_t count = static_cast<size_t>(width) * height * channels;
  if (size_bytes < count * (bits / 8)) throw std::invalid_argument("texture_from_pixels: pixel data too short");
  Texture t;
  t.width = width;
  t.height = height;
  t.channels = channels;
  t.texels.resize(count);
  // Grey-alpha images keep alpha in channel 1; only colour channels are sRGB-encoded.
  const int colour_channels = channels == 2 ? 1 : (channels == 4 ? 3 : channels);
  std::array<float, 256> lut8{};
  for (int i = 0; i < 256; ++i) lut8[i] = srgb ? srgb_to_linear(i / 255.0f) : i / 255.0f;
  for (size_t i = 0; i < count; ++i) {
    const bool colour = static_cast<int>(i % channels) < colour_channels;
    if (bits == 8) {
      t.texels[i] = colour ? lut8[data[i]] : data[i] / 255.0f;
    } else {
      uint16_t v;
      std::memcpy(&v, data + 2 * i, 2);
      const float f = v / 65535.0f;
      t.texels[i] = colour && srgb ? srgb_to_linear(f) : f;
    }
  }
  return t;
}

}  // namespace gt::render
