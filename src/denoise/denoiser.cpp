// The NFOR-family denoiser (denoise/denoiser.h). Layout of the work, per tile of kTile x kTile output
// pixels: (1) for every neighbour offset (and neighbouring frame) the NL-means patch distance of the
// two half buffers, computed once per pixel pair and box-filtered over the patch, gives four weights per
// pixel and neighbour (half 0 / 1 guided by the other half, bandwidth small / large); (2) per pixel, four
// weighted affine regressions of the half colour on the features (one 8x8 normal system each), whose
// intercept is the filtered value and whose leverage gives a SURE estimate of its error; (3) after all
// tiles, the two bandwidths are blended per pixel by their box-averaged SURE. Every value is computed by
// one task in a fixed order, so threads never change the result.
#include "denoise/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gt::denoise {

namespace {

constexpr int kFeatures = 7;       // albedo RGB, normal XYZ, inverse depth
constexpr int kX = kFeatures + 1;  // with the intercept
constexpr int kTile = 32;
constexpr float kAlpha = 1.0f;  // NL-means variance cancellation (Rousselle et al. 2012)
constexpr float kEpsilon = 1e-10f;
constexpr double kRidge = 1e-7;  // relative to the total weight; on the feature terms only
constexpr int kVarianceRadius = 2;

struct Prepared {
  int width = 0, height = 0;
  const float* color[2] = {nullptr, nullptr};
  std::vector<float> variance;  // 3 per pixel: variance of one half buffer's mean (box-averaged, same id)
  std::vector<float> features;  // kFeatures per pixel
  const uint32_t* id = nullptr;
};

void check_frame(const FeatureFrame& f, int w, int h, size_t index) {
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  const auto bad = [&](const std::string& what) {
    throw std::invalid_argument("denoise: frame " + std::to_string(index) + ": " + what);
  };
  if (f.width != w || f.height != h) bad("size differs from the centre frame");
  for (int k = 0; k < 2; ++k) {
    if (f.color[k].size() != 3 * n) bad("colour half buffer has the wrong size");
    if (f.albedo[k].size() != 3 * n) bad("albedo buffer has the wrong size");
    if (f.normal[k].size() != 3 * n) bad("normal buffer has the wrong size");
  }
  if (f.depth.size() != n) bad("depth buffer has the wrong size");
  if (!f.id.empty() && f.id.size() != n) bad("id buffer has the wrong size");
}

Prepared prepare(const FeatureFrame& f) {
  Prepared p;
  p.width = f.width;
  p.height = f.height;
  const size_t n = static_cast<size_t>(f.width) * f.height;
  p.color[0] = f.color[0].data();
  p.color[1] = f.color[1].data();
  p.id = f.id.empty() ? nullptr : f.id.data();
  p.features.resize(kFeatures * n);
  std::vector<float> raw(3 * n);
  for (size_t i = 0; i < n; ++i) {
    float* ft = &p.features[kFeatures * i];
    for (int c = 0; c < 3; ++c) {
      ft[c] = 0.5f * (f.albedo[0][3 * i + c] + f.albedo[1][3 * i + c]);
      ft[3 + c] = 0.5f * (f.normal[0][3 * i + c] + f.normal[1][3 * i + c]);
      const float d = f.color[0][3 * i + c] - f.color[1][3 * i + c];
      raw[3 * i + c] = 0.5f * d * d;  // E[(A - B)^2] = 2 var(half mean)
    }
    const float depth = f.depth[i];
    ft[6] = std::isfinite(depth) && depth > 1e-3f ? 1.0f / depth : 0.0f;
  }
  // One difference per pixel is a 1-degree-of-freedom estimate: average it over a small box of pixels
  // of the same id (in a fixed order).
  p.variance.assign(3 * n, 0.0f);
  const int w = f.width, h = f.height, r = kVarianceRadius;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      double s[3] = {0, 0, 0};
      int count = 0;
      for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
        for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
          const size_t j = static_cast<size_t>(yy) * w + xx;
          if (p.id && p.id[j] != p.id[i]) continue;
          for (int c = 0; c < 3; ++c) s[c] += raw[3 * j + c];
          ++count;
        }
      for (int c = 0; c < 3; ++c) p.variance[3 * i + c] = static_cast<float>(s[c] / count);
    }
  return p;
}

// Solves (M + ridge) beta = R by Cholesky (M symmetric kX x kX, R kX x 3); returns the intercept row
// and [M^-1]_00 (for the leverage). false if M is not positive definite.
bool solve_intercept(const double (&m)[kX][kX], const double (&rhs)[kX][3], float out[3], double& inv00) {
  double a[kX][kX];
  const double ridge = kRidge * std::max(static_cast<double>(m[0][0]), 1e-30);
  for (int i = 0; i < kX; ++i)
    for (int j = 0; j < kX; ++j) a[i][j] = m[i][j] + (i == j && i > 0 ? ridge : 0.0);
  double l[kX][kX] = {};
  for (int i = 0; i < kX; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = a[i][j];
      for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      if (i == j) {
        if (!(s > 0)) return false;
        l[i][i] = std::sqrt(s);
      } else {
        l[i][j] = s / l[j][j];
      }
    }
  }
  // beta = L^-T L^-1 R; we need row 0 of beta and e0^T A^-1 e0.
  for (int c = 0; c <= 3; ++c) {
    double z[kX];
    for (int i = 0; i < kX; ++i) {
      double s = c < 3 ? rhs[i][c] : (i == 0 ? 1.0 : 0.0);
      for (int k = 0; k < i; ++k) s -= l[i][k] * z[k];
      z[i] = s / l[i][i];
    }
    double b[kX];
    for (int i = kX - 1; i >= 0; --i) {
      double s = z[i];
      for (int k = i + 1; k < kX; ++k) s -= l[k][i] * b[k];
      b[i] = s / l[i][i];
    }
    if (c < 3)
      out[c] = static_cast<float>(b[0]);
    else
      inv00 = b[0];
  }
  return true;
}

struct TileOutput {
  // Per pixel of the image: 4 combos (half 0 small, half 0 large, half 1 small, half 1 large) x 3.
  std::vector<float> filtered;
  std::vector<float> leverage;  // 4 per pixel
};

void filter_tile(const std::vector<Prepared>& frames, int centre, const Options& opt, int x0, int y0, int x1, int y1,
                 TileOutput& out) {
  const Prepared& C = frames[centre];
  const int W = C.width, H = C.height;
  const int r = opt.radius, pr = opt.patch_radius;
  const int side = 2 * r + 1, offsets = side * side;
  const int nf = static_cast<int>(frames.size());
  const int neighbours = nf * offsets;
  const int tw = x1 - x0, th = y1 - y0, ew = tw + 2 * pr, eh = th + 2 * pr;
  const float k2s = opt.k_small * opt.k_small, k2l = opt.k_large * opt.k_large;
  const float patch_norm = 1.0f / (3.0f * static_cast<float>((2 * pr + 1) * (2 * pr + 1)));
  const auto clampi = [](int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); };

  std::vector<float> weights(static_cast<size_t>(tw) * th * neighbours * 4, 0.0f);  // [pixel][neighbour][combo]
  std::vector<float> term(static_cast<size_t>(ew) * eh * 4), vsum(static_cast<size_t>(ew) * th * 4);
  for (int f = 0; f < nf; ++f) {
    const Prepared& F = frames[f];
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int nb = f * offsets + (dy + r) * side + (dx + r);
        // (1) per-pixel-pair terms over the tile extended by the patch radius
        for (int ey = 0; ey < eh; ++ey) {
          const int uy = y0 - pr + ey;
          const int py = clampi(uy, 0, H - 1), qy = clampi(uy + dy, 0, H - 1);
          for (int ex = 0; ex < ew; ++ex) {
            const int ux = x0 - pr + ex;
            const int px = clampi(ux, 0, W - 1), qx = clampi(ux + dx, 0, W - 1);
            const size_t pi = static_cast<size_t>(py) * W + px, qi = static_cast<size_t>(qy) * W + qx;
            float t[4] = {0, 0, 0, 0};
            // A patch pixel pair across an id change (the other bone, the backdrop) says nothing about
            // whether the centres are alike: it counts as similar, so edge pixels are filtered too.
            const bool comparable = !C.id || !F.id || C.id[pi] == F.id[qi];
            for (int c = 0; comparable && c < 3; ++c) {
              const float va = C.variance[3 * pi + c], vb = F.variance[3 * qi + c];
              const float penalty = kAlpha * (va + std::min(va, vb));
              const float inv_s = 1.0f / (kEpsilon + k2s * (va + vb));
              const float inv_l = 1.0f / (kEpsilon + k2l * (va + vb));
              for (int h = 0; h < 2; ++h) {
                // Weights for filtering half h come from the other half.
                const float d = C.color[1 - h][3 * pi + c] - F.color[1 - h][3 * qi + c];
                const float num = d * d - penalty;
                t[2 * h] += num * inv_s;
                t[2 * h + 1] += num * inv_l;
              }
            }
            float* o = &term[(static_cast<size_t>(ey) * ew + ex) * 4];
            for (int k = 0; k < 4; ++k) o[k] = t[k];
          }
        }
        // (2) box over the patch: vertical, then horizontal
        for (int ty = 0; ty < th; ++ty)
          for (int ex = 0; ex < ew; ++ex) {
            float s[4] = {0, 0, 0, 0};
            for (int k = -pr; k <= pr; ++k) {
              const float* t = &term[(static_cast<size_t>(ty + pr + k) * ew + ex) * 4];
              for (int c = 0; c < 4; ++c) s[c] += t[c];
            }
            float* o = &vsum[(static_cast<size_t>(ty) * ew + ex) * 4];
            for (int c = 0; c < 4; ++c) o[c] = s[c];
          }
        for (int ty = 0; ty < th; ++ty) {
          const int py = y0 + ty, qy = py + dy;
          for (int tx = 0; tx < tw; ++tx) {
            const int px = x0 + tx, qx = px + dx;
            float* wo = &weights[((static_cast<size_t>(ty) * tw + tx) * neighbours + nb) * 4];
            if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;  // stays 0
            const size_t pi = static_cast<size_t>(py) * W + px, qi = static_cast<size_t>(qy) * W + qx;
            if (C.id && F.id && C.id[pi] != F.id[qi]) continue;
            float s[4] = {0, 0, 0, 0};
            for (int k = -pr; k <= pr; ++k) {
              const float* t = &vsum[(static_cast<size_t>(ty) * ew + tx + pr + k) * 4];
              for (int c = 0; c < 4; ++c) s[c] += t[c];
            }
            for (int c = 0; c < 4; ++c) {
              const float d = std::max(0.0f, s[c] * patch_norm);
              wo[c] = d > 30.0f ? 0.0f : std::exp(-d);
            }
          }
        }
      }
  }

  // (3) per pixel: feature ranges, four normal systems, intercepts and leverages
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      const int px = x0 + tx, py = y0 + ty;
      const size_t pi = static_cast<size_t>(py) * W + px;
      const float* fp = &C.features[kFeatures * pi];
      const float* wp = &weights[(static_cast<size_t>(ty) * tw + tx) * neighbours * 4];
      float range[kFeatures] = {};
      for (int f = 0; f < nf; ++f)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int nb = f * offsets + (dy + r) * side + (dx + r);
            const float* w = wp + nb * 4;
            if (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) continue;
            const size_t qi = static_cast<size_t>(py + dy) * W + (px + dx);
            const float* fq = &frames[f].features[kFeatures * qi];
            for (int j = 0; j < kFeatures; ++j) range[j] = std::max(range[j], std::abs(fq[j] - fp[j]));
          }
      // Only the features that vary in the window enter the fit (x[0] = 1, then the active ones).
      int active[kFeatures], dims = 1;
      float scale[kFeatures];
      for (int j = 0; j < kFeatures; ++j)
        if (range[j] > 1e-4f) {
          active[dims - 1] = j;
          scale[dims - 1] = 1.0f / range[j];
          ++dims;
        }
      constexpr int kTri = kX * (kX + 1) / 2;
      double tri[kTri][4] = {};  // upper triangle of the four normal matrices, combos innermost
      double rhs[4][kX][3] = {};
      for (int f = 0; f < nf; ++f) {
        const Prepared& F = frames[f];
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int nb = f * offsets + (dy + r) * side + (dx + r);
            const float* w = wp + nb * 4;
            if (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) continue;
            const size_t qi = static_cast<size_t>(py + dy) * W + (px + dx);
            const float* fq = &F.features[kFeatures * qi];
            double x[kX];
            x[0] = 1.0;
            for (int d = 1; d < dims; ++d) x[d] = (fq[active[d - 1]] - fp[active[d - 1]]) * scale[d - 1];
            const double wd[4] = {w[0], w[1], w[2], w[3]};
            int t = 0;
            for (int i = 0; i < dims; ++i)
              for (int j = i; j < dims; ++j, ++t) {
                const double xx = x[i] * x[j];
                for (int k = 0; k < 4; ++k) tri[t][k] += wd[k] * xx;
              }
            const float* y0 = &F.color[0][3 * qi];
            const float* y1 = &F.color[1][3 * qi];
            for (int k = 0; k < 4; ++k) {
              const float* y = k < 2 ? y0 : y1;
              for (int i = 0; i < dims; ++i) {
                const double wx = wd[k] * x[i];
                for (int c = 0; c < 3; ++c) rhs[k][i][c] += wx * y[c];
              }
            }
          }
      }
      double m[4][kX][kX] = {};
      for (int k = 0; k < 4; ++k) {
        int t = 0;
        for (int i = 0; i < dims; ++i)
          for (int j = i; j < dims; ++j, ++t) m[k][i][j] = m[k][j][i] = tri[t][k];
      }
      const float self[2] = {1.0f, 1.0f};  // the centre pixel's own weight (distance <= 0)
      for (int k = 0; k < 4; ++k) {
        float value[3];
        double inv00 = 0;
        if (solve_intercept(m[k], rhs[k], value, inv00)) {
          for (int c = 0; c < 3; ++c) out.filtered[(pi * 4 + k) * 3 + c] = value[c];
          out.leverage[pi * 4 + k] = static_cast<float>(std::clamp(self[k / 2] * inv00, 0.0, 1.0));
        } else {  // cannot happen with the ridge and w_pp = 1; keep the noisy value
          for (int c = 0; c < 3; ++c) out.filtered[(pi * 4 + k) * 3 + c] = C.color[k / 2][3 * pi + c];
          out.leverage[pi * 4 + k] = 1.0f;
        }
      }
    }
}

}  // namespace

void affine_fit(int dims, std::span<const float> features, std::span<const float> values,
                std::span<const float> weights, std::span<const float> at, float out[3]) {
  if (dims < 0 || dims > kFeatures || at.size() != static_cast<size_t>(dims) ||
      features.size() != weights.size() * dims || values.size() != weights.size() * 3)
    throw std::invalid_argument("affine_fit: inconsistent sizes");
  float range[kFeatures] = {};
  for (size_t q = 0; q < weights.size(); ++q)
    for (int j = 0; j < dims; ++j) range[j] = std::max(range[j], std::abs(features[q * dims + j] - at[j]));
  double m[kX][kX] = {}, rhs[kX][3] = {};
  for (size_t q = 0; q < weights.size(); ++q) {
    float x[kX] = {1.0f};
    for (int j = 0; j < dims; ++j) x[j + 1] = range[j] > 1e-4f ? (features[q * dims + j] - at[j]) / range[j] : 0.0f;
    for (int i = 0; i < kX; ++i) {
      const double wx = static_cast<double>(weights[q]) * x[i];
      for (int j = 0; j < kX; ++j) m[i][j] += wx * x[j];
      for (int c = 0; c < 3; ++c) rhs[i][c] += wx * values[q * 3 + c];
    }
  }
  double inv00 = 0;
  if (!solve_intercept(m, rhs, out, inv00)) throw std::invalid_argument("affine_fit: no positive weight");
}

Result denoise(std::span<const FeatureFrame> frames, int centre, const Options& opt) {
  if (frames.empty() || centre < 0 || centre >= static_cast<int>(frames.size()))
    throw std::invalid_argument("denoise: no centre frame");
  if (opt.radius < 0 || opt.patch_radius < 0 || opt.error_radius < 0 || !(opt.k_small > 0) || !(opt.k_large > 0))
    throw std::invalid_argument("denoise: radii must be >= 0 and bandwidths > 0");
  const int W = frames[centre].width, H = frames[centre].height;
  if (W <= 0 || H <= 0) throw std::invalid_argument("denoise: empty frame");
  for (size_t i = 0; i < frames.size(); ++i) check_frame(frames[i], W, H, i);
  const size_t n = static_cast<size_t>(W) * H;

  std::vector<Prepared> prepared(frames.size());
  TileOutput tiles;
  tiles.filtered.assign(n * 4 * 3, 0.0f);
  tiles.leverage.assign(n * 4, 0.0f);
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  Result result;
  result.color.assign(3 * n, 0.0f);
  result.noisy_variance.assign(3 * n, 0.0f);

  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frames.size(), 1), [&](const tbb::blocked_range<size_t>& b) {
      for (size_t i = b.begin(); i != b.end(); ++i) prepared[i] = prepare(frames[i]);
    });
    tbb::parallel_for(
        tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
        [&](const tbb::blocked_range<int>& b) {
          for (int t = b.begin(); t != b.end(); ++t) {
            const int x0 = (t % tiles_x) * kTile, y0 = (t / tiles_x) * kTile;
            filter_tile(prepared, centre, opt, x0, y0, std::min(W, x0 + kTile), std::min(H, y0 + kTile), tiles);
          }
        },
        tbb::simple_partitioner());

    // SURE per half and bandwidth (the filter of half h is linear in half h: its weights come from the
    // other half), E|F - mu|^2 = |F - y_h|^2 - var_h + 2 var_h dF/dy_h, then the two halves' mean.
    const Prepared& C = prepared[centre];
    std::vector<float> sure(2 * n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& b) {
      for (size_t i = b.begin(); i != b.end(); ++i)
        for (int k = 0; k < 2; ++k) {
          double s = 0;
          for (int h = 0; h < 2; ++h) {
            const int combo = 2 * h + k;
            const float lev = tiles.leverage[i * 4 + combo];
            for (int c = 0; c < 3; ++c) {
              const double v = C.variance[3 * i + c];
              const double d = tiles.filtered[(i * 4 + combo) * 3 + c] - C.color[h][3 * i + c];
              s += d * d - v + 2.0 * v * lev;
            }
          }
          sure[2 * i + k] = static_cast<float>(0.5 * s);
        }
    });
    const int er = opt.error_radius;
    tbb::parallel_for(tbb::blocked_range<int>(0, H, 1), [&](const tbb::blocked_range<int>& b) {
      for (int y = b.begin(); y != b.end(); ++y)
        for (int x = 0; x < W; ++x) {
          const size_t i = static_cast<size_t>(y) * W + x;
          double e[2] = {0, 0};
          for (int yy = std::max(0, y - er); yy <= std::min(H - 1, y + er); ++yy)
            for (int xx = std::max(0, x - er); xx <= std::min(W - 1, x + er); ++xx) {
              const size_t j = static_cast<size_t>(yy) * W + xx;
              e[0] += sure[2 * j];
              e[1] += sure[2 * j + 1];
            }
          // Weights inversely proportional to the estimated error (floored: SURE can be <= 0).
          const double floor = 1e-12;
          const double a = 1.0 / std::max(e[0], floor), bl = 1.0 / std::max(e[1], floor);
          const double ws = a / (a + bl);
          for (int c = 0; c < 3; ++c) {
            const double fs = 0.5 * (tiles.filtered[(i * 4 + 0) * 3 + c] + tiles.filtered[(i * 4 + 2) * 3 + c]);
            const double fl = 0.5 * (tiles.filtered[(i * 4 + 1) * 3 + c] + tiles.filtered[(i * 4 + 3) * 3 + c]);
            result.color[3 * i + c] = static_cast<float>(ws * fs + (1.0 - ws) * fl);
            result.noisy_variance[3 * i + c] = 0.5f * C.variance[3 * i + c];
          }
        }
    });
  };
  if (opt.threads > 0) {
    tbb::task_arena arena(opt.threads);
    arena.execute(run);
  } else {
    run();
  }
  return result;
}

}  // namespace gt::denoise
