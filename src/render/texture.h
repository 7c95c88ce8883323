// A texture as linear float texels (sRGB-encoded colour textures are decoded on load), sampled
// bilinearly with glTF's default repeat wrap. Used for glTF base colour, metallic-roughness,
// normal and emissive maps, and for the lat-long environment.
#pragma once

#include <Imath/ImathVec.h>

#include <cstddef>
#include <vector>

namespace gt::render {

struct Texture {
  int width = 0;
  int height = 0;
  int channels = 0;           // 1..4
  std::vector<float> texels;  // row-major, top row first, `channels` floats per texel, linear

  // Bilinear lookup at glTF uv (origin top-left, repeat wrap). Missing channels read as (0,0,0,1).
  Imath::V4f sample(const Imath::V2f& uv) const;
};

// IEC 61966-2-1 sRGB transfer function, encoded [0,1] -> linear [0,1].
float srgb_to_linear(float encoded);

// Linear float texture from unsigned 8- or 16-bit (native-endian) interleaved pixels, top row first.
// srgb: decode the colour channels (the first three; never alpha) with srgb_to_linear.
Texture texture_from_pixels(int width, int height, int channels, int bits, const unsigned char* data, size_t size_bytes,
                            bool srgb);

}  // namespace gt::render
