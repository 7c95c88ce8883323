// FrameBuffers <-> denoiser (pipeline/frame_denoise.h).
#include "pipeline/frame_denoise.h"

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

render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads) {
  std::vector<denoise::FeatureFrame> frames;
  frames.reserve(window.size());
  for (const render::FrameBuffers* fb : window) frames.push_back(feature_frame(*fb));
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
