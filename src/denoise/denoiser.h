// Feature-guided denoising of path-traced frames, of the NFOR family (Bitterli et al., EGSR 2016; see
// docs/denoising.md): per pixel, a weighted first-order (affine) regression of colour on the features
// (albedo, normal, inverse depth) over a window; the weights are non-local means on the *other* half
// buffer (the even / odd sample means), so each half is filtered with weights that never saw its own
// samples; two bandwidths, blended per pixel by an estimate of their error from the half buffers; a bone
// id (or any object id) marks edges exactly: no weight crosses an id change. Optionally over a window
// of neighbouring frames (temporal mode), at the same pixel or displaced by motion vectors.
//
// Reads buffers only (no renderer, no files). Deterministic: every output pixel is computed by one task
// in a fixed order from the inputs alone, so the result is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace gt::denoise {

// One frame's denoiser input; spans point into the caller's buffers (row-major, top row first).
struct FeatureFrame {
  int width = 0, height = 0;
  std::span<const float> color[2];   // 3 per pixel: mean colour over the even [0] / odd [1] samples
  std::span<const float> albedo[2];  // 3 per pixel, as colour (may be the same full mean for both)
  std::span<const float> normal[2];  // 3 per pixel
  std::span<const float> depth;      // 1 per pixel: camera depth, metres (huge = background)
  std::span<const uint32_t> id;      // 1 per pixel, or empty: weights never cross an id change
  // 4 per pixel or empty: screen-space motion (pixels) of the first hit to the previous frame (dx, dy)
  // and to the next frame (dx, dy), for the temporal mode.
  std::span<const float> motion;
};

struct Options {
  int radius = 5;        // window (2 radius + 1)^2 pixels; 0 .. 16
  int patch_radius = 1;  // NL-means patch (2 patch_radius + 1)^2
  float k_small = 0.5f;  // NL-means bandwidths (Rousselle et al. 2012 notation), blended per pixel
  float k_large = 1.0f;
  // Collaborative output: windows are fitted around every stride-th pixel (x and y) and each fit is
  // evaluated at every pixel of its window; a pixel's value is the weighted mean over the windows
  // covering it. stride 1 fits a window around every pixel.
  int stride = 3;
  int error_radius = 3;  // box over which the per-pixel error estimates are averaged
  // Ridge on the feature terms of the fits (relative to the window's total weight; features scaled to
  // their range in the window), for the small and the large bandwidth. The large bandwidth's fits shrink
  // toward the weighted mean (less variance where a pixel's features are unlike its window's: antialiased
  // silhouettes); the small one's stay unbiased, so SURE keeps exact fits where there is no noise.
  double ridge = 1e-7;
  double ridge_large = 1e-2;
  // Temporal mode (more than one frame): windows are centred on the grid of every frame, not only the
  // centre frame's, and all evaluated at the centre frame's pixels (as are the own fits of poorly
  // covered pixels), so consecutive frames of a held pose share most of their fits. false: windows on
  // the centre frame only (the neighbours enter the fits as more samples).
  bool space_time_windows = true;
  bool error_estimate = false;  // also fill Result::error (the temporal blend's input)
  int threads = 0;  // 0 = all cores; the result does not depend on it
};

// What came out, per pixel.
struct Result {
  std::vector<float> color;  // 3 per pixel: the denoised colour
  // 3 per pixel: half-buffer estimate of the variance of the noisy (full) mean, before filtering
  std::vector<float> noisy_variance;
  // 1 per pixel: estimated variance of `color` per channel (a half's variance times the filter's
  // leverage, at the colour's bandwidth blend, box-averaged over the same id; >= 0): what changes from
  // one rendering of the same image to the next. The temporal blend's scale for "alike". Empty unless
  // Options::error_estimate.
  std::vector<float> error;
};

// Denoises frames[centre] using frames[centre - n .. centre + n] (n = 0: a single frame). All frames
// must have the same size and the required buffers (throws std::invalid_argument otherwise).
Result denoise(std::span<const FeatureFrame> frames, int centre, const Options& options);

// The temporal blend, the second pass of the temporal mode: each frame's denoised colour is averaged with
// its neighbours' denoised colours, resampled onto its pixels along its motion vectors, where they are
// alike. A held pose (or a rigidly carried surface whose shading does not change) then shows the same
// residue in consecutive frames instead of a new one each frame; a neighbour whose point is another
// bone, or whose colour differs by more than the two frames' estimated errors allow (a moving shadow, a
// highlight that slides), takes no weight, so nothing lags.
struct BlendFrame {
  int width = 0, height = 0;
  std::span<const float> color;  // 3 per pixel: denoised colour (Result::color), on the centre's pixels
  std::span<const float> error;  // 1 per pixel: Result::error, resampled likewise
  std::span<const uint32_t> id;  // 1 per pixel, or empty; a neighbour's pixel counts only on the same id
};

struct BlendOptions {
  int patch_radius = 1;  // the colour distance is averaged over (2 patch_radius + 1)^2 pixels
  float k = 1.0f;        // bandwidth: weight exp(-max(0, d - 1) / k^2), d = patch distance / expected
  int threads = 0;       // 0 = all cores; the result does not depend on it
};

// Per pixel of frames[centre] (3 per pixel): sum_g w_g color_g / sum_g w_g, w_centre = 1. d is the mean
// over the patch and channels of (c_centre - c_g)^2 / (error_centre + error_g), about 1 or less for two
// estimates of the same value. Throws std::invalid_argument for frames of another size or buffers of the
// wrong length.
std::vector<float> temporal_blend(std::span<const BlendFrame> frames, int centre, const BlendOptions& options);

// Weighted least squares of values (3 per sample) on features (dims per sample), evaluated at `at`:
// the affine fit's value there. Features are centred on `at` and scaled by their range; a feature that
// does not vary is dropped; a small ridge keeps it defined. Exposed for tests.
void affine_fit(int dims, std::span<const float> features, std::span<const float> values,
                std::span<const float> weights, std::span<const float> at, float out[3]);

}  // namespace gt::denoise
