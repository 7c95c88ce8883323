// The bridge from rendered frames (render::FrameBuffers with half buffers) to the denoiser
// (denoise/denoiser.h), shared by `render --denoise` and `gesturetrace denoise FOLDER`.
#pragma once

#include "denoise/denoiser.h"
#include "render/frame_buffers.h"

#include <span>

namespace gt::pipeline {

// The denoiser's view of a frame (spans into fb; fb must have half buffers).
denoise::FeatureFrame feature_frame(const render::FrameBuffers& fb);

// Denoises window[centre] using the frames of `window` (consecutive frames, all the same size, with half
// buffers; neighbours are resampled along the centre frame's motion vectors when it has them) and
// returns its buffers with rgba RGB replaced by the denoised colour and `noisy` holding the raw beauty
// (the frame's own `noisy` if it already had one). Alpha and every AOV are copied unchanged.
render::FrameBuffers denoised_frame(std::span<const render::FrameBuffers* const> window, int centre, int threads);

}  // namespace gt::pipeline
