// A texture as linear float texels (sRGB-encoded colour textures are decoded on load), sampled
// bilinearly with glTF's default repeat wrap. Used for glTF base colour, metallic-roughness,
// normal and emissive maps, and for the lat-long environment.
#pragma once

#include <Imath/ImathVec.h>

#include <vector>

namespace gt::render {

struct Texture {
  int width = 0;
  int height = 0;
  int channels = 0;            // 1..4
  std::vector<float> texels;   // row-major, top row first, `channels` floats per texel, linear

  // Bilinear lookup at glTF uv (origin top-left, repeat wrap). Missing channels read as (0,0,0,1).
  Imath::V4f sample(const Imath::V2f& uv) const;
};

}  // namespace gt::render
