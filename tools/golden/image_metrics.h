// Image agreement measures for denoising and sampling benchmarks (docs/denoising.md "How it is
// measured"; ../shared/reference/denoising.md): relMSE on linear values, SSIM on display values, and a
// flicker figure over a frame sequence. Images are linear RGB, 3 floats per pixel, row-major.
#pragma once

#include <cstddef>
#include <vector>

namespace gt::golden {

struct Region {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // x0 <= x < x1, y0 <= y < y1; x1 < 0 = whole image
};

// mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01), linear values.
double rel_mse(const std::vector<float>& x, const std::vector<float>& ref, int width, int height, Region r = {});

// Display value of a linear value: clamp to [0, 1], then the 2.2 power law (v^(1/2.2)).
float display_value(float linear);

// Mean SSIM (Wang et al. 2004: Gaussian window sigma 1.5 truncated at 5 px, C1 = 0.01^2, C2 = 0.03^2)
// of the display-value Rec.709 luminance of x against ref; over the region's pixels.
double ssim(const std::vector<float>& x, const std::vector<float>& ref, int width, int height, Region r = {});

// Flicker of a sequence: mean over consecutive frame pairs, pixels and channels of the absolute
// difference of display values (so a held pose, where nothing moves, ideally has 0; the noise of the
// frames is what remains). At least two frames, all width x height.
double flicker(const std::vector<std::vector<float>>& frames, int width, int height, Region r = {});

}  // namespace gt::golden
