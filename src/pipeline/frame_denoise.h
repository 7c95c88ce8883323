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
// error (if given) receives the denoiser's per-pixel error estimate (denoise::Result::error).
render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads,
                                    std::vector<float>* error = nullptr);

// A denoised frame (denoised_frame's output) and its error estimate: the temporal blend's input.
struct DenoisedFrame {
  render::FrameBuffers film;
  std::vector<float> error;  // 1 per pixel
};

// The temporal blend (denoise::temporal_blend) of window[centre] with its neighbours (consecutive
// denoised frames, resampled along the centre frame's motion vectors when it has them): the centre's
// buffers with rgba RGB replaced by the blend; `noisy`, alpha and every AOV unchanged.
render::FrameBuffers blended_frame(std::span<const DenoisedFrame* const> window, int centre, int threads);

}  // namespace gt::pipeline
