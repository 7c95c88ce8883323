// The NFOR-family denoiser (denoise/denoiser.h). Collaborative output (Bitterli et al. 2016): windows
// are centred on a grid of every stride-th pixel; per window, (1) the NL-means patch distances of the
// two half buffers give four weights per neighbour (half 0 / 1 guided by the other half, bandwidth
// small / large); (2) four weighted affine regressions of the half colour on the features (one normal
// system each, Cholesky in double); (3) each fit is evaluated at every pixel of its window and added,
// with the window's weight for that pixel, to the pixel's sums, together with its leverage (for SURE).
// Tiles run in four phases (a 2 x 2 colouring) so that concurrently running tiles never add to the same
// pixel; pixels that the grid covers too little get a fit of their own; then the two bandwidths are
// blended per pixel by their box-averaged SURE. Every sum is formed in a fixed order, so threads never
// change the result.
#include "denoise/denoiser.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gt::denoise {

namespace {

constexpr int kFeatures = 7;       // albedo RGB, normal XYZ, inverse depth
constexpr int kX = kFeatures + 1;  // with the intercept
constexpr int kTile = 32;
constexpr int kMaxRadius = 16;  // window radius (the lanes of a row of neighbours)
constexpr int kMaxSide = 2 * kMaxRadius + 1;
constexpr int kMaxVec = (kMaxSide + 3) / 4;
constexpr int kLaneSlack = 4;  // extra padded columns: a row's last 4-lane vector may read past the window

// Four lanes (GCC / Clang vector extensions: plain IEEE operations lane by lane, as the scalar code).
typedef float v4f __attribute__((vector_size(16)));
typedef uint32_t v4u __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
inline v4f load4(const float* p) {
  v4f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline v4u load4(const uint32_t* p) {
  v4u v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
constexpr float kAlpha = 1.0f;  // NL-means variance cancellation (Rousselle et al. 2012)
constexpr float kEpsilon = 1e-10f;
constexpr double kRidge = 1e-7;  // relative to the total weight; on the feature terms only (affine_fit)
constexpr int kVarianceRadius = 2;
constexpr float kOwnFitBelow = 1.0f;  // coverage below which a pixel gets a fit of its own

// A large scratch array, not initialised (every element is written before it is read, or it is zeroed
// explicitly in parallel), 2 MiB aligned with transparent huge pages asked for: a 1080p frame's
// buffers are some 400 MB, and 4 KiB page faults on them cost about a tenth of the denoiser's time.
template <class T>
class Scratch {
 public:
  Scratch() = default;
  explicit Scratch(size_t n) : n_(n) {
    if (n == 0) return;  // empty: aligned_alloc needs a size that is a multiple of the alignment
    constexpr size_t kHuge = size_t{2} << 20;
    const size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    p_.reset(static_cast<T*>(std::aligned_alloc(kHuge, bytes)));
    if (!p_) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p_.get(), bytes, MADV_HUGEPAGE);  // a hint; without it the pages are ordinary ones
#endif
  }
  T* data() { return p_.get(); }
  const T* data() const { return p_.get(); }
  T& operator[](size_t i) { return p_[i]; }
  const T& operator[](size_t i) const { return p_[i]; }
  size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> p_;
  size_t n_ = 0;
};

// Runs f on `threads` worker threads (0 = all cores); the results of this file never depend on it.
template <class F>
void run_on_threads(int threads, F&& f) {
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(f);
  } else {
    f();
  }
}

struct Prepared {
  int width = 0, height = 0;
  const float* color[2] = {nullptr, nullptr};
  Scratch<float> variance;  // 3 per pixel: variance of one half buffer's mean (box-averaged, same id)
  Scratch<float> features;  // kFeatures per pixel
  const uint32_t* id = nullptr;
  // For the NL-means distances: planar copies (colour half 0 RGB, half 1 RGB, variance RGB) and the id,
  // padded by `pad` pixels on every side with the nearest edge pixel's value, so a patch that reaches
  // past the border reads the clamped pixel without a test, and a row of neighbours is contiguous.
  int pad = 0, padded_width = 0;
  size_t plane_size = 0;
  Scratch<float> planes;         // 9 planes of plane_size
  Scratch<uint32_t> padded_id;  // empty without ids
  const float* colour_plane(int half, int c) const { return planes.data() + static_cast<size_t>(3 * half + c) * plane_size; }
  const float* variance_plane(int c) const { return planes.data() + static_cast<size_t>(6 + c) * plane_size; }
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

// Box average of `channels` values per pixel over (2r+1)^2 pixels of the same id, rows in parallel.
Scratch<float> same_id_box(const Scratch<float>& raw, int channels, int w, int h, int r, const uint32_t* id) {
  Scratch<float> out(raw.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        double s[3] = {0, 0, 0};
        int count = 0;
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
            const size_t j = static_cast<size_t>(yy) * w + xx;
            if (id && id[j] != id[i]) continue;
            for (int c = 0; c < channels; ++c) s[c] += raw[channels * j + c];
            ++count;
          }
        for (int c = 0; c < channels; ++c) out[channels * i + c] = static_cast<float>(s[c] / count);
      }
  });
  return out;
}

Prepared prepare(const FeatureFrame& f, int pad) {
  Prepared p;
  p.width = f.width;
  p.height = f.height;
  const int w = f.width, h = f.height;
  const size_t n = static_cast<size_t>(w) * h;
  p.color[0] = f.color[0].data();
  p.color[1] = f.color[1].data();
  p.id = f.id.empty() ? nullptr : f.id.data();
  p.features = Scratch<float>(kFeatures * n);
  Scratch<float> raw(3 * n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& b) {
    for (size_t i = b.begin(); i != b.end(); ++i) {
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
  });
  // One difference per pixel is a 1-degree-of-freedom estimate: average it over a small box of pixels
  // of the same id (in a fixed order).
  p.variance = same_id_box(raw, 3, w, h, kVarianceRadius, p.id);
  p.pad = pad;
  p.padded_width = w + 2 * pad + kLaneSlack;
  const int ph = h + 2 * pad;
  p.plane_size = static_cast<size_t>(p.padded_width) * ph;
  p.planes = Scratch<float>(9 * p.plane_size);
  if (p.id) p.padded_id = Scratch<uint32_t>(p.plane_size);
  tbb::parallel_for(tbb::blocked_range<int>(0, ph, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      const int sy = std::clamp(y - pad, 0, h - 1);
      for (int x = 0; x < p.padded_width; ++x) {
        const size_t i = static_cast<size_t>(sy) * w + static_cast<size_t>(std::clamp(x - pad, 0, w - 1));
        const size_t o = static_cast<size_t>(y) * p.padded_width + x;
        for (int c = 0; c < 3; ++c) {
          p.planes[static_cast<size_t>(c) * p.plane_size + o] = p.color[0][3 * i + c];
          p.planes[static_cast<size_t>(3 + c) * p.plane_size + o] = p.color[1][3 * i + c];
          p.planes[static_cast<size_t>(6 + c) * p.plane_size + o] = p.variance[3 * i + c];
        }
        if (p.id) p.padded_id[o] = p.id[i];
      }
    }
  });
  return p;
}

// Per pixel of the image and combo (half 0 small, half 0 large, half 1 small, half 1 large): the sums
// of the collaborative output, sum_p w_pq, sum_p w_pq yhat_p(q) (3), sum_p w_pq H_p(q, q).
constexpr int kAcc = 5;

struct Accumulator {
  Scratch<float> sums;  // kAcc x 4 per pixel
  float* at(size_t pixel, int combo) { return &sums[(pixel * 4 + static_cast<size_t>(combo)) * kAcc]; }
};

// NL-means weights of centre pixel (px, py) to every neighbour of its window (and neighbouring frame):
// w[nb * 4 + combo], 0 outside the image or across an id change. Per row of neighbours, the patch
// distances of all 2r + 1 neighbours are formed together (lanes; the padded planar copies make each
// lane's input contiguous), each lane summing its terms in the order (patch y, patch x, channel).
[[gnu::always_inline]] inline void centre_weights(const std::vector<Prepared>& frames, int centre, const Options& opt, int px,
                                                  int py, float* w) {
  const Prepared& C = frames[centre];
  const int W = C.width, H = C.height;
  const int r = opt.radius, pr = opt.patch_radius, side = 2 * r + 1, offsets = side * side;
  const float k2s = opt.k_small * opt.k_small, k2l = opt.k_large * opt.k_large;
  const float patch_norm = 1.0f / (3.0f * static_cast<float>((2 * pr + 1) * (2 * pr + 1)));
  const size_t pc = static_cast<size_t>(py) * W + px;
  const int P = C.pad;
  const size_t PW = static_cast<size_t>(C.padded_width);
  for (size_t f = 0; f < frames.size(); ++f) {
    const Prepared& F = frames[f];
    const bool use_id = C.id && F.id;
    const int nv = (side + 3) / 4;
    for (int dy = -r; dy <= r; ++dy) {
      v4f t0[kMaxVec], t1[kMaxVec];
      for (int v = 0; v < nv; ++v) t0[v] = t1[v] = v4f{0, 0, 0, 0};
      for (int sy = -pr; sy <= pr; ++sy)
        for (int sx = -pr; sx <= pr; ++sx) {
          const size_t pidx = static_cast<size_t>(py + sy + P) * PW + static_cast<size_t>(px + sx + P);
          const size_t qb = static_cast<size_t>(py + dy + sy + P) * PW + static_cast<size_t>(px - r + sx + P);
          const uint32_t ip = use_id ? C.padded_id[pidx] : 0;
          const uint32_t* iq = use_id ? F.padded_id.data() + qb : nullptr;
          for (int c = 0; c < 3; ++c) {
            const float va = C.variance_plane(c)[pidx];
            // Weights for filtering half h come from the other half.
            const float a0 = C.colour_plane(1, c)[pidx], a1 = C.colour_plane(0, c)[pidx];
            const float* vb = F.variance_plane(c) + qb;
            const float* b0 = F.colour_plane(1, c) + qb;
            const float* b1 = F.colour_plane(0, c) + qb;
            const v4f vva = v4f{va, va, va, va}, va0 = v4f{a0, a0, a0, a0}, va1 = v4f{a1, a1, a1, a1};
            for (int v = 0; v < nv; ++v) {
              const v4f vvb = load4(vb + 4 * v);
              const v4f lo = vvb < vva ? vvb : vva;  // std::min(va, vb)
              const v4f penalty = kAlpha * (vva + lo);
              const v4f inv = 1.0f / (kEpsilon + vva + vvb);  // the bandwidths k^2 are applied below
              const v4f d0 = va0 - load4(b0 + 4 * v), d1 = va1 - load4(b1 + 4 * v);
              v4f e0 = (d0 * d0 - penalty) * inv, e1 = (d1 * d1 - penalty) * inv;
              if (use_id) {
                // A patch pixel pair across an id change (the other bone, the backdrop) says nothing
                // about whether the centres are alike: it counts as similar (adds nothing), so edge
                // pixels are filtered too.
                const auto same = load4(iq + 4 * v) == ip;
                e0 = same ? e0 : v4f{0, 0, 0, 0};
                e1 = same ? e1 : v4f{0, 0, 0, 0};
              }
              t0[v] += e0;
              t1[v] += e1;
            }
          }
        }
      float tl0[4 * kMaxVec], tl1[4 * kMaxVec];
      std::memcpy(tl0, t0, sizeof(v4f) * nv);
      std::memcpy(tl1, t1, sizeof(v4f) * nv);
      for (int dx = -r; dx <= r; ++dx) {
        float* wo = w + (f * offsets + static_cast<size_t>((dy + r) * side + (dx + r))) * 4;
        const int qx = px + dx, qy = py + dy;
        wo[0] = wo[1] = wo[2] = wo[3] = 0.0f;
        if (qx < 0 || qy < 0 || qx >= W || qy >= H) continue;
        const size_t qc = static_cast<size_t>(qy) * W + qx;
        if (use_id && C.id[pc] != F.id[qc]) continue;
        const float t[2] = {tl0[dx + r], tl1[dx + r]};
        const float tk[4] = {t[0] / k2s, t[0] / k2l, t[1] / k2s, t[1] / k2l};
        for (int k = 0; k < 4; ++k) {
          const float d = std::max(0.0f, tk[k] * patch_norm);
          wo[k] = d > 30.0f ? 0.0f : std::exp(-d);
        }
      }
    }
  }
}

// The four fits of a window at once, one lane per combo (affine_fit uses one lane): Cholesky of the
// normal matrix (upper triangle `tri`) plus ridge_rel x tri[0] on the feature terms, the coefficients
// for `rhs` (forward and back substitution), and the inverse's columns (the same substitutions of e_j).
// ok[k] false where combo k's matrix is not positive definite (its outputs are then zero).
[[gnu::always_inline]] inline void solve_fits(const v4d* tri, const v4d (*rhs)[3], int n, bool ok[4], v4f (*beta)[kX], v4f (*inv)[kX],
                                              const v4d& ridge_rel) {
  int index[kX][kX];
  for (int i = 0, t = 0; i < n; ++i)
    for (int j = i; j < n; ++j, ++t) index[i][j] = index[j][i] = t;
  v4d ridge;
  for (int k = 0; k < 4; ++k) ridge[k] = ridge_rel[k] * std::max(tri[0][k], 1e-30);
  v4d l[kX][kX];
  bool good[4] = {true, true, true, true};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      v4d s = tri[index[i][j]] + (i == j && i > 0 ? ridge : v4d{0, 0, 0, 0});
      for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      if (i == j) {
        for (int k = 0; k < 4; ++k) {
          if (!(s[k] > 0)) good[k] = false;
          l[i][i][k] = good[k] ? std::sqrt(s[k]) : 1.0;
        }
      } else {
        l[i][j] = s / l[j][j];
      }
    }
  v4d b[kX][3];
  for (int c = 0; c < 3; ++c) {
    v4d z[kX];
    for (int i = 0; i < n; ++i) {
      v4d s = rhs[i][c];
      for (int k = 0; k < i; ++k) s -= l[i][k] * z[k];
      z[i] = s / l[i][i];
    }
    for (int i = n - 1; i >= 0; --i) {
      v4d s = z[i];
      for (int k = i + 1; k < n; ++k) s -= l[k][i] * b[k][c];
      b[i][c] = s / l[i][i];
    }
  }
  const v4d lane_ok = {good[0] ? 1.0 : 0.0, good[1] ? 1.0 : 0.0, good[2] ? 1.0 : 0.0, good[3] ? 1.0 : 0.0};
  const auto keep = [&](v4d v) {
    for (int k = 0; k < 4; ++k) v[k] = lane_ok[k] != 0 ? v[k] : 0.0;
    return __builtin_convertvector(v, v4f);
  };
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) beta[c][i] = keep(b[i][c]);
  for (int j = 0; j < n; ++j) {
    // column j of the inverse: apply_inverse(e_j)
    v4d z[kX], col[kX];
    for (int i = 0; i < n; ++i) {
      v4d s = i == j ? v4d{1, 1, 1, 1} : v4d{0, 0, 0, 0};
      for (int k = 0; k < i; ++k) s -= l[i][k] * z[k];
      z[i] = s / l[i][i];
    }
    for (int i = n - 1; i >= 0; --i) {
      v4d s = z[i];
      for (int k = i + 1; k < n; ++k) s -= l[k][i] * col[k];
      col[i] = s / l[i][i];
    }
    for (int i = 0; i < n; ++i) inv[i][j] = keep(col[i]);
  }
  for (int k = 0; k < 4; ++k) ok[k] = good[k];
}

// One window: the four weighted affine fits of centre pixel (px, py) on its window's neighbours, whose
// predictions are added to every pixel q of the centre frame in the window (collaborative output,
// Bitterli et al. 2016 section 4): weight w_pq, value w_pq yhat_p(q), leverage w_pq H_p(q, q).
// self_only: add to the centre pixel alone (a pixel that no window of the grid covers enough).
// Compiled twice (GCC function multi-versioning, chosen at load time by the CPU): for AVX2 (8 floats, 4
// doubles per instruction) and for baseline x86-64. Neither uses fused multiply-add, so both give the
// same bits.
[[gnu::target_clones("avx2", "default")]]
void fit_window(const std::vector<Prepared>& frames, int centre, int window_frame, const Options& opt, int px, int py,
                bool self_only,
                std::vector<float>& wbuf, Accumulator& acc) {
  // The window is centred on pixel (px, py) of frame window_frame; its fits are evaluated at the pixels
  // of the output frame `centre` (the same frame, or in the temporal mode also a neighbour).
  const Prepared& C = frames[centre];
  const Prepared& G = frames[window_frame];
  const int W = C.width;
  const int r = opt.radius, side = 2 * r + 1, offsets = side * side;
  const int nf = static_cast<int>(frames.size());
  centre_weights(frames, window_frame, opt, px, py, wbuf.data());
  const float* wp = wbuf.data();
  const size_t pi = static_cast<size_t>(py) * W + px;
  const float* fp = &G.features[kFeatures * pi];
  float range[kFeatures] = {};
  for (int f = 0; f < nf; ++f)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const float* w = wp + (f * offsets + (dy + r) * side + (dx + r)) * 4;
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
  const auto regressors = [&](const float* fq, double* x) {
    x[0] = 1.0;
    for (int d = 1; d < dims; ++d) x[d] = (fq[active[d - 1]] - fp[active[d - 1]]) * scale[d - 1];
  };
  constexpr int kTri = kX * (kX + 1) / 2;
  // Upper triangle of the four normal matrices and the right-hand sides, one lane per combo (each
  // combo's sums formed in the neighbours' order, as four scalar sums would be).
  const int ntri = dims * (dims + 1) / 2;
  v4d tri[kTri], rhs[kX][3];
  for (int t = 0; t < ntri; ++t) tri[t] = v4d{0, 0, 0, 0};
  for (int i = 0; i < dims; ++i)
    for (int c = 0; c < 3; ++c) rhs[i][c] = v4d{0, 0, 0, 0};
  for (int f = 0; f < nf; ++f) {
    const Prepared& F = frames[f];
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const float* w = wp + (f * offsets + (dy + r) * side + (dx + r)) * 4;
        if (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) continue;
        const size_t qi = static_cast<size_t>(py + dy) * W + (px + dx);
        double x[kX];
        regressors(&F.features[kFeatures * qi], x);
        const v4d wd = {w[0], w[1], w[2], w[3]};
        int t = 0;
        for (int i = 0; i < dims; ++i)
          for (int j = i; j < dims; ++j, ++t) tri[t] += wd * (x[i] * x[j]);
        const float* y0 = &F.color[0][3 * qi];
        const float* y1 = &F.color[1][3 * qi];
        v4d yv[3];
        for (int c = 0; c < 3; ++c) yv[c] = v4d{y0[c], y0[c], y1[c], y1[c]};
        for (int i = 0; i < dims; ++i) {
          const v4d wx = wd * x[i];
          for (int c = 0; c < 3; ++c) rhs[i][c] += wx * yv[c];
        }
      }
  }
  bool ok[4];
  alignas(16) v4f beta[3][kX], inv[kX][kX];
  solve_fits(tri, rhs, dims, ok, beta, inv, v4d{opt.ridge, opt.ridge_large, opt.ridge, opt.ridge_large});
  const int rr = self_only ? 0 : r;
  for (int dy = -rr; dy <= rr; ++dy)
    for (int dx = -rr; dx <= rr; ++dx) {
      const float* w = wp + (centre * offsets + (dy + r) * side + (dx + r)) * 4;
      if (w[0] == 0 && w[1] == 0 && w[2] == 0 && w[3] == 0) continue;
      const size_t qi = static_cast<size_t>(py + dy) * W + (px + dx);
      const float* fq = &C.features[kFeatures * qi];
      float x[kX];
      x[0] = 1.0f;
      for (int d = 1; d < dims; ++d) x[d] = (fq[active[d - 1]] - fp[active[d - 1]]) * scale[d - 1];
      // Value beta^T x and leverage x^T (M + ridge)^-1 x per combo (lane); the terms beyond dims, which
      // the padded scalar form had, would add exact zeros.
      v4f y[3] = {}, quad = {};
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < dims; ++i) y[c] += beta[c][i] * x[i];
      for (int i = 0; i < dims; ++i) {
        v4f v = {};
        for (int j = 0; j < dims; ++j) v += inv[i][j] * x[j];
        quad += v * x[i];
      }
      for (int k = 0; k < 4; ++k) {
        if (w[k] == 0) continue;
        float* a = acc.at(qi, k);
        if (!ok[k]) {  // cannot happen with the ridge and w_pp = 1; the noisy value, leverage 1
          if (dx != 0 || dy != 0 || window_frame != centre) continue;
          a[0] += 1.0f;
          for (int c = 0; c < 3; ++c) a[1 + c] += C.color[k / 2][3 * qi + c];
          a[4] += 1.0f;
          continue;
        }
        const float lev = std::clamp(w[k] * quad[k], 0.0f, 1.0f);
        a[0] += w[k];
        for (int c = 0; c < 3; ++c) a[1 + c] += w[k] * y[c][k];
        a[4] += w[k] * lev;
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
  // The window fits' solver, every lane the same fit.
  v4d tri[kX * (kX + 1) / 2], r[kX][3];
  for (int i = 0, t = 0; i < kX; ++i)
    for (int j = i; j < kX; ++j, ++t) tri[t] = v4d{1, 1, 1, 1} * m[j][i];
  for (int i = 0; i < kX; ++i)
    for (int c = 0; c < 3; ++c) r[i][c] = v4d{1, 1, 1, 1} * rhs[i][c];
  bool ok[4];
  v4f beta[3][kX], inv[kX][kX];
  solve_fits(tri, r, kX, ok, beta, inv, v4d{kRidge, kRidge, kRidge, kRidge});
  if (!ok[0]) throw std::invalid_argument("affine_fit: no positive weight");
  for (int c = 0; c < 3; ++c) out[c] = beta[c][0][0];
}

Result denoise(std::span<const FeatureFrame> frames, int centre, const Options& opt) {
  if (frames.empty() || centre < 0 || centre >= static_cast<int>(frames.size()))
    throw std::invalid_argument("denoise: no centre frame");
  if (opt.radius < 0 || opt.radius > kMaxRadius || opt.patch_radius < 0 || opt.error_radius < 0 || opt.stride < 1 ||
      !(opt.k_small > 0) || !(opt.k_large > 0))
    throw std::invalid_argument("denoise: radius must be 0 .. 16, the other radii >= 0, stride >= 1 and bandwidths > 0");
  const int W = frames[centre].width, H = frames[centre].height;
  if (W <= 0 || H <= 0) throw std::invalid_argument("denoise: empty frame");
  for (size_t i = 0; i < frames.size(); ++i) check_frame(frames[i], W, H, i);
  const size_t n = static_cast<size_t>(W) * H;

  std::vector<Prepared> prepared(frames.size());
  const int stride = opt.stride;
  const int tile = std::max(kTile, 2 * opt.radius);  // same-phase tiles' windows never overlap
  const int tiles_x = (W + tile - 1) / tile, tiles_y = (H + tile - 1) / tile;
  const size_t weights_per_window = frames.size() * static_cast<size_t>((2 * opt.radius + 1) * (2 * opt.radius + 1)) * 4;
  Accumulator acc;
  acc.sums = Scratch<float>(n * 4 * kAcc);
  Result result;
  result.color.resize(3 * n);
  result.noisy_variance.resize(3 * n);
  if (opt.error_estimate) result.error.resize(n);

  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, acc.sums.size(), size_t{1} << 18),
                      [&](const tbb::blocked_range<size_t>& b) {
                        std::fill(acc.sums.data() + b.begin(), acc.sums.data() + b.end(), 0.0f);
                      });
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frames.size(), 1), [&](const tbb::blocked_range<size_t>& b) {
      for (size_t i = b.begin(); i != b.end(); ++i) prepared[i] = prepare(frames[i], opt.radius + opt.patch_radius);
    });
    // Windows centred on a grid of every stride-th pixel add their fits to all pixels they cover. The
    // tiles are run in four phases (a 2 x 2 colouring), so the windows of tiles that run at the same
    // time never touch the same pixel, and every pixel receives its sums in a fixed order.
    // Temporal mode: windows centred on the grid of every frame of the window (space-time collaborative
    // output), all evaluated at the centre frame's pixels.
    const bool space_time = opt.space_time_windows && frames.size() > 1;
    const int window_frames = space_time ? static_cast<int>(frames.size()) : 1;
    // A pixel's coverage grows with the number of frames whose windows reach it.
    const float own_fit_below = kOwnFitBelow * static_cast<float>(window_frames);
    for (int phase = 0; phase < 4; ++phase) {
      const int px0 = phase % 2, py0 = phase / 2;
      const int ntx = (tiles_x - px0 + 1) / 2, nty = (tiles_y - py0 + 1) / 2;
      if (ntx <= 0 || nty <= 0) continue;
      tbb::parallel_for(
          tbb::blocked_range<int>(0, ntx * nty, 1),
          [&](const tbb::blocked_range<int>& b) {
            std::vector<float> wbuf(weights_per_window);
            for (int t = b.begin(); t != b.end(); ++t) {
              const int x0 = (px0 + 2 * (t % ntx)) * tile, y0 = (py0 + 2 * (t / ntx)) * tile;
              const int x1 = std::min(W, x0 + tile), y1 = std::min(H, y0 + tile);
              for (int y = (y0 + stride - 1) / stride * stride; y < y1; y += stride)
                for (int x = (x0 + stride - 1) / stride * stride; x < x1; x += stride)
                  for (int g = 0; g < window_frames; ++g)
                    fit_window(prepared, centre, space_time ? g : centre, opt, x, y, false, wbuf, acc);
            }
          },
          tbb::simple_partitioner());
    }
    // A pixel that the grid's windows cover with less total weight than a window gives its own centre
    // (a thin bone between grid points, a pixel unlike its neighbours) gets a fit of its own.
    tbb::parallel_for(tbb::blocked_range<int>(0, H, 1), [&](const tbb::blocked_range<int>& b) {
      std::vector<float> wbuf(weights_per_window);
      for (int y = b.begin(); y != b.end(); ++y)
        for (int x = 0; x < W; ++x) {
          const size_t i = static_cast<size_t>(y) * W + x;
          bool thin = false;
          for (int k = 0; k < 4; ++k) thin = thin || acc.at(i, k)[0] < own_fit_below;
          if (thin) {
            fit_window(prepared, centre, centre, opt, x, y, true, wbuf, acc);
            // Temporal mode: and the windows centred on the same pixel of the other frames.
            if (space_time)
              for (int g = 0; g < window_frames; ++g)
                if (g != centre) fit_window(prepared, centre, g, opt, x, y, true, wbuf, acc);
          }
        }
    });
    // The filtered value and the leverage of pixel i and combo k, from its sums.
    const auto filtered = [&](size_t i, int k, int c) {
      const float* a = acc.at(i, k);
      return a[1 + c] / a[0];
    };
    const auto leverage = [&](size_t i, int k) {
      const float* a = acc.at(i, k);
      return std::clamp(a[4] / a[0], 0.0f, 1.0f);
    };

    // SURE per half and bandwidth (the filter of half h is linear in half h: its weights come from the
    // other half), E|F - mu|^2 = |F - y_h|^2 - var_h + 2 var_h dF/dy_h, then the two halves' mean.
    const Prepared& C = prepared[centre];
    Scratch<float> sure(2 * n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& b) {
      for (size_t i = b.begin(); i != b.end(); ++i)
        for (int k = 0; k < 2; ++k) {
          double s = 0;
          for (int h = 0; h < 2; ++h) {
            const int combo = 2 * h + k;
            const float lev = leverage(i, combo);
            for (int c = 0; c < 3; ++c) {
              const double v = C.variance[3 * i + c];
              const double d = filtered(i, combo, c) - C.color[h][3 * i + c];
              s += d * d - v + 2.0 * v * lev;
            }
          }
          sure[2 * i + k] = static_cast<float>(0.5 * s);
        }
    });
    const int er = opt.error_radius;
    Scratch<float> output_variance(opt.error_estimate ? n : 0);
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
          // Both estimates at or below the floor (no measurable error): the small bandwidth, whose fits
          // carry no ridge (an affine colour comes back exactly).
          const double ws = e[0] <= floor && e[1] <= floor ? 1.0 : a / (a + bl);
          for (int c = 0; c < 3; ++c) {
            const double fs = 0.5 * (filtered(i, 0, c) + filtered(i, 2, c));
            const double fl = 0.5 * (filtered(i, 1, c) + filtered(i, 3, c));
            result.color[3 * i + c] = static_cast<float>(ws * fs + (1.0 - ws) * fl);
            result.noisy_variance[3 * i + c] = 0.5f * C.variance[3 * i + c];
          }
          // The variance of the output (what changes from one rendering of the same image to the next;
          // a bias stays): each half's filter is linear in that half, of variance about v x leverage
          // (v a half's variance, the leverage the filter's weight on the pixel's own value), and the
          // output is the halves' mean. The two filtered halves share their windows and features, so
          // their residues are strongly correlated: the mean keeps about a half's variance, not half of
          // it (Denoise.ErrorEstimateTracksTheActualError).
          if (!opt.error_estimate) continue;
          const double lev = 0.5 * (ws * (leverage(i, 0) + leverage(i, 2)) + (1.0 - ws) * (leverage(i, 1) + leverage(i, 3)));
          double v = 0;
          for (int c = 0; c < 3; ++c) v += C.variance[3 * i + c];
          output_variance[i] = static_cast<float>(v / 3.0 * lev);
        }
    });
    if (opt.error_estimate) {
      const Scratch<float> box = same_id_box(output_variance, 1, W, H, er, C.id);
      for (size_t i = 0; i < n; ++i) result.error[i] = std::max(0.0f, box[i]);
    }
  };
  run_on_threads(opt.threads, run);
  return result;
}

std::vector<float> temporal_blend(std::span<const BlendFrame> frames, int centre, const BlendOptions& opt) {
  if (frames.empty() || centre < 0 || centre >= static_cast<int>(frames.size()))
    throw std::invalid_argument("temporal_blend: no centre frame");
  if (opt.patch_radius < 0 || !(opt.k > 0)) throw std::invalid_argument("temporal_blend: patch radius >= 0, k > 0");
  const int W = frames[centre].width, H = frames[centre].height;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  const bool ids = !frames[centre].id.empty();
  for (size_t g = 0; g < frames.size(); ++g) {
    const BlendFrame& f = frames[g];
    const std::string at = "temporal_blend: frame " + std::to_string(g) + ": ";
    if (f.width != W || f.height != H) throw std::invalid_argument(at + "size differs from the centre frame");
    if (f.color.size() != 3 * n || f.error.size() != n) throw std::invalid_argument(at + "colour or error has the wrong size");
    if (ids && f.id.size() != n) throw std::invalid_argument(at + "id buffer has the wrong size");
  }
  const BlendFrame& C = frames[centre];
  const int pr = opt.patch_radius;
  const float inv_k2 = 1.0f / (opt.k * opt.k);
  std::vector<float> out(3 * n);
  auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y != rows.end(); ++y)
        for (int x = 0; x < W; ++x) {
          const size_t p = static_cast<size_t>(y) * W + x;
          double sum[3] = {C.color[3 * p], C.color[3 * p + 1], C.color[3 * p + 2]};
          double wsum = 1.0;
          for (size_t g = 0; g < frames.size(); ++g) {
            if (static_cast<int>(g) == centre) continue;
            const BlendFrame& F = frames[g];
            if (ids && F.id[p] != C.id[p]) continue;
            // Patch distance over the pixels of the centre pixel's id in both frames.
            double d = 0;
            int terms = 0;
            for (int yy = std::max(0, y - pr); yy <= std::min(H - 1, y + pr); ++yy)
              for (int xx = std::max(0, x - pr); xx <= std::min(W - 1, x + pr); ++xx) {
                const size_t q = static_cast<size_t>(yy) * W + xx;
                if (ids && (C.id[q] != C.id[p] || F.id[q] != C.id[p])) continue;
                const double expected = static_cast<double>(C.error[q]) + F.error[q] + 1e-12;
                for (int c = 0; c < 3; ++c) {
                  const double diff = static_cast<double>(C.color[3 * q + c]) - F.color[3 * q + c];
                  d += diff * diff / expected;
                }
                terms += 3;
              }
            const double excess = std::max(0.0, d / terms - 1.0) * inv_k2;
            if (excess > 30.0) continue;
            const double w = std::exp(-excess);
            for (int c = 0; c < 3; ++c) sum[c] += w * F.color[3 * p + c];
            wsum += w;
          }
          for (int c = 0; c < 3; ++c) out[3 * p + c] = static_cast<float>(sum[c] / wsum);
        }
    });
  };
  run_on_threads(opt.threads, run);
  return out;
}

}  // namespace gt::denoise
