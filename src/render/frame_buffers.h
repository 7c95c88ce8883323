// What one rendered frame holds: linear beauty and the AOVs a compositor expects (depth, normal,
// albedo, per-bone id). The renderer fills it; io/ writes it as EXR layers or a view-transformed PNG.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gt::render {

struct FrameBuffers {
  int width = 0;
  int height = 0;
  // All row-major, top row first, interleaved per pixel.
  std::vector<float> rgba;        // 4 per pixel: linear scene-referred RGB (Rec.709 primaries), alpha coverage
  std::vector<float> depth;       // 1 per pixel: camera-space distance along the view axis, metres; finite
                                  // (background = large finite value kBackgroundDepth)
  std::vector<float> normal;      // 3 per pixel: world-space shading normal of the first hit, 0 for background
  std::vector<float> albedo;      // 3 per pixel: base colour of the first hit, 0 for background
  std::vector<uint32_t> bone_id;  // 1 per pixel: 0 = background/prop, 1 + WebXR joint index of the bone hit
  std::vector<float> variance;    // 3 per pixel: estimated variance of the pixel's RGB mean (sample variance / n)
  std::vector<uint32_t> samples;  // 1 per pixel: camera samples taken (spp unless adaptive sampling stopped early)
  // Denoiser input (RenderSettings::denoise_features; empty otherwise): the same means as rgba/albedo/
  // normal, over the even [0] and the odd [1] sample indices separately (two independent half buffers).
  std::vector<float> color_half[2];   // 3 per pixel
  std::vector<float> albedo_half[2];  // 3 per pixel
  std::vector<float> normal_half[2];  // 3 per pixel, normalised like normal
  // RenderSettings::motion_vectors (empty otherwise): 4 per pixel, the screen-space motion in pixels of
  // the surface point seen through the pixel centre (at the frame time) to the previous frame (x, y)
  // and to the next frame (x, y); +x right, +y down. 0 for the background and static geometry.
  std::vector<float> motion;
  // When rgba holds a denoised image: the raw (noisy) beauty RGB, 3 per pixel; empty otherwise.
  std::vector<float> noisy;

  static constexpr float kBackgroundDepth = 1.0e10f;

  void resize(int w, int h) {
    width = w;
    height = h;
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    rgba.assign(4 * n, 0.0f);
    depth.assign(n, kBackgroundDepth);
    normal.assign(3 * n, 0.0f);
    albedo.assign(3 * n, 0.0f);
    bone_id.assign(n, 0u);
    variance.assign(3 * n, 0.0f);
    samples.assign(n, 0u);
    for (int h = 0; h < 2; ++h) {
      color_half[h].clear();
      albedo_half[h].clear();
      normal_half[h].clear();
    }
    noisy.clear();
    motion.clear();
  }

  bool has_halves() const { return !color_half[0].empty(); }
  // Allocates the half buffers (after resize).
  void resize_halves() {
    const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
    for (int h = 0; h < 2; ++h) {
      color_half[h].assign(3 * n, 0.0f);
      albedo_half[h].assign(3 * n, 0.0f);
      normal_half[h].assign(3 * n, 0.0f);
    }
  }
};

}  // namespace gt::render
