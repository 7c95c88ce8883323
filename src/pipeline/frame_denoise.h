// The bridge from rendered frames (render::FrameBuffers with half buffers) to the denoiser
// (denoise/denoiser.h), shared by `render --denoise` and `gesturetrace denoise FOLDER`.
#pragma once

#include "denoise/denoiser.h"
#include "render/frame_buffers.h"

#include <span>
#include <vector>

namespace gt::pipeline {

// The denoiser's view of a frame (spans into fb; fb must have half buffers).
denoise::FeatureFrame feature_frame(const render::FrameBuffers& fb);

// Denoises window[centre] using the frames of `window` (consecutive frames, all the same size, with half
// buffers; neighbours are resampled along the centre frame's motion vectors when it has them) and
// returns its buffers with rgba RGB replaced by the denoised colour and `noisy` holding the raw beauty
// (the frame's own `noisy` if it already had one). Alpha and every AOV are copied unchanged.
render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads);

// The first pass of the temporal mode as the blend needs it: the denoised colour of window[centre], the
// denoiser's error estimate and the frame's ids (about 20 bytes a pixel, not a whole frame's buffers).
struct DenoisedFrame {
  std::vector<float> color;   // 3 per pixel
  std::vector<float> error;   // 1 per pixel (denoise::Result::error)
  std::vector<uint32_t> id;   // the frame's bone ids (empty if it has none)
};
DenoisedFrame denoised_colour(std::span<const render::FrameBuffers* const> window, int centre, int threads);

// The temporal blend (denoise::temporal_blend) of window[centre], whose rendered buffers are `raw`, with
// its neighbours (consecutive first-pass frames, resampled along raw's motion vectors when it has them):
// raw with rgba RGB replaced by the blend and `noisy` the raw beauty; alpha and every AOV unchanged.
render::FrameBuffers blended_frame(const render::FrameBuffers& raw, std::span<const DenoisedFrame* const> window,
                                   int centre, int threads);

}  // namespace gt::pipeline
