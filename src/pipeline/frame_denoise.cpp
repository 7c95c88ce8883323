// FrameBuffers <-> denoiser (pipeline/frame_denoise.h).
#include "pipeline/frame_denoise.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace gt::pipeline {

denoise::FeatureFrame feature_frame(const render::FrameBuffers& fb) {
  if (!fb.has_halves()) throw std::invalid_argument("denoise: the frame has no half buffers");
  denoise::FeatureFrame f;
  f.width = fb.width;
  f.height = fb.height;
  for (int h = 0; h < 2; ++h) {
    f.color[h] = fb.color_half[h];
    f.albedo[h] = fb.albedo_half[h];
    f.normal[h] = fb.normal_half[h];
  }
  f.depth = fb.depth;
  f.id = fb.bone_id;
  return f;
}

namespace {

// Frame `src`, `distance` frames from `centre` (negative = earlier), resampled onto the centre frame's
// pixels along the centre frame's motion vectors (nearest pixel; motion scaled by |distance|). A pixel
// whose surface point leaves the image gets an id no other pixel has, so it takes no weight.
render::FrameBuffers warped(const render::FrameBuffers& src, const render::FrameBuffers& centre, int distance) {
  render::FrameBuffers out = src;
  const int w = centre.width, h = centre.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      const float* mv = &centre.motion[4 * p + (distance < 0 ? 0 : 2)];
      const float k = static_cast<float>(std::abs(distance));
      const int qx = static_cast<int>(std::floor(x + 0.5f + k * mv[0])),
                qy = static_cast<int>(std::floor(y + 0.5f + k * mv[1]));
      if (qx < 0 || qy < 0 || qx >= w || qy >= h) {
        out.bone_id[p] = 0xFFFFFFFFu;
        continue;
      }
      const size_t q = static_cast<size_t>(qy) * w + qx;
      for (int hh = 0; hh < 2; ++hh)
        for (int c = 0; c < 3; ++c) {
          out.color_half[hh][3 * p + c] = src.color_half[hh][3 * q + c];
          out.albedo_half[hh][3 * p + c] = src.albedo_half[hh][3 * q + c];
          out.normal_half[hh][3 * p + c] = src.normal_half[hh][3 * q + c];
        }
      out.depth[p] = src.depth[q];
      out.bone_id[p] = src.bone_id[q];
    }
  return out;
}

}  // namespace

render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads) {
  // Neighbouring frames (consecutive) follow the centre frame's motion vectors when it has them.
  std::vector<render::FrameBuffers> moved;
  moved.reserve(window.size());
  const render::FrameBuffers& c = *window[centre];
  const bool has_motion = !c.motion.empty();
  for (size_t i = 0; i < window.size(); ++i)
    if (has_motion && static_cast<int>(i) != centre)
      moved.push_back(warped(*window[i], c, static_cast<int>(i) - centre));
  std::vector<denoise::FeatureFrame> frames;
  frames.reserve(window.size());
  size_t next_moved = 0;
  for (size_t i = 0; i < window.size(); ++i)
    frames.push_back(feature_frame(has_motion && static_cast<int>(i) != centre ? moved[next_moved++] : *window[i]));
  denoise::Options opt;
  opt.threads = threads;
  const denoise::Result r = denoise::denoise(frames, centre, opt);
  render::FrameBuffers out = *window[centre];
  const size_t n = static_cast<size_t>(out.width) * out.height;
  if (out.noisy.empty()) {
    out.noisy.resize(3 * n);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) out.noisy[3 * i + c] = out.rgba[4 * i + c];
  }
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.rgba[4 * i + c] = r.color[3 * i + c];
  return out;
}

}  // namespace gt::pipeline
