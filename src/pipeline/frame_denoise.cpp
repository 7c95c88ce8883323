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

// For each pixel of `centre`, the pixel of the frame `distance` frames away (negative = earlier) that
// its surface point lands on along the centre frame's motion vectors (nearest pixel; motion scaled by
// |distance|), or -1 where the point leaves the image.
std::vector<long> warp_sources(const render::FrameBuffers& centre, int distance) {
  const int w = centre.width, h = centre.height;
  std::vector<long> src(static_cast<size_t>(w) * h);
  const float k = static_cast<float>(std::abs(distance));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      const float* mv = &centre.motion[4 * p + (distance < 0 ? 0 : 2)];
      const int qx = static_cast<int>(std::floor(x + 0.5f + k * mv[0])),
                qy = static_cast<int>(std::floor(y + 0.5f + k * mv[1]));
      src[p] = qx < 0 || qy < 0 || qx >= w || qy >= h ? -1 : static_cast<long>(qy) * w + qx;
    }
  return src;
}

constexpr uint32_t kLeftImage = 0xFFFFFFFFu;  // the id of a point that left the image: no pixel has it

// Frame `src`, `distance` frames from `centre`, resampled onto the centre frame's pixels (warp_sources).
// A pixel whose surface point leaves the image gets an id no other pixel has, so it takes no weight.
render::FrameBuffers warped(const render::FrameBuffers& src, const render::FrameBuffers& centre, int distance) {
  render::FrameBuffers out = src;
  const std::vector<long> from = warp_sources(centre, distance);
  for (size_t p = 0; p < from.size(); ++p) {
    if (from[p] < 0) {
      out.bone_id[p] = kLeftImage;
      continue;
    }
    const size_t q = static_cast<size_t>(from[p]);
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

// The denoiser's result for window[centre] (neighbours resampled along its motion vectors).
denoise::Result denoise_window(std::span<const render::FrameBuffers* const> window, int centre, int threads,
                               bool error_estimate) {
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
  opt.error_estimate = error_estimate;
  return denoise::denoise(frames, centre, opt);
}

// raw with rgba RGB replaced by `color` (3 per pixel) and the raw beauty kept as `noisy`.
render::FrameBuffers with_denoised_colour(const render::FrameBuffers& raw, std::span<const float> color) {
  render::FrameBuffers out = raw;
  const size_t n = static_cast<size_t>(out.width) * out.height;
  if (color.size() != 3 * n) throw std::invalid_argument("denoise: colour of the wrong size");
  if (out.noisy.empty()) {
    out.noisy.resize(3 * n);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) out.noisy[3 * i + c] = out.rgba[4 * i + c];
  }
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.rgba[4 * i + c] = color[3 * i + c];
  return out;
}

}  // namespace

render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads) {
  return with_denoised_colour(*window[centre], denoise_window(window, centre, threads, false).color);
}

DenoisedFrame denoised_colour(std::span<const render::FrameBuffers* const> window, int centre, int threads) {
  denoise::Result r = denoise_window(window, centre, threads, true);
  DenoisedFrame d;
  d.color = std::move(r.color);
  d.error = std::move(r.error);
  d.id = window[centre]->bone_id;
  return d;
}

render::FrameBuffers blended_frame(const render::FrameBuffers& raw, std::span<const DenoisedFrame* const> window,
                                   int centre, int threads) {
  const render::FrameBuffers& c = raw;
  const size_t n = static_cast<size_t>(c.width) * c.height;
  const bool has_motion = !c.motion.empty();
  const bool has_id = !c.bone_id.empty();
  // Colour, error and id of every frame on the centre frame's pixels.
  struct Moved {
    std::vector<float> color, error;
    std::vector<uint32_t> id;
  };
  std::vector<Moved> moved(window.size());
  std::vector<denoise::BlendFrame> frames(window.size());
  for (size_t i = 0; i < window.size(); ++i) {
    const DenoisedFrame& f = *window[i];
    if (f.color.size() != 3 * n || f.error.size() != n || (has_id && f.id.size() != n))
      throw std::invalid_argument("temporal blend: frames of different sizes");
    Moved& m = moved[i];
    const std::vector<long> from =
        has_motion && static_cast<int>(i) != centre ? warp_sources(c, static_cast<int>(i) - centre) : std::vector<long>{};
    m.color.resize(3 * n);
    m.error.resize(n);
    m.id.resize(n);
    for (size_t p = 0; p < n; ++p) {
      const long q = from.empty() ? static_cast<long>(p) : from[p];
      if (q < 0) {  // the point left the image: an id no pixel has, so no weight
        m.error[p] = 0;
        for (int k = 0; k < 3; ++k) m.color[3 * p + k] = 0;
        m.id[p] = kLeftImage;
        continue;
      }
      for (int k = 0; k < 3; ++k) m.color[3 * p + k] = f.color[3 * q + k];
      m.error[p] = f.error[q];
      m.id[p] = has_id ? f.id[q] : 0;  // without ids every pixel that stays in the image counts
    }
    denoise::BlendFrame& b = frames[i];
    b.width = c.width;
    b.height = c.height;
    b.color = m.color;
    b.error = m.error;
    b.id = m.id;
  }
  denoise::BlendOptions opt;
  opt.threads = threads;
  return with_denoised_colour(raw, denoise::temporal_blend(frames, centre, opt));
}

}  // namespace gt::pipeline
