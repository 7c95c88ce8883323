// Piecewise-constant distributions (pbrt-v4 section A.4.2 and A.5, PiecewiseConstant1D/2D).
#include "render/distribution.h"

#include <algorithm>
#include <cmath>

namespace gt::render {

Distribution1D::Distribution1D(const std::vector<float>& weights) : func_(weights) {
  const size_t n = func_.size();
  for (float& f : func_)
    if (!(f > 0) || !std::isfinite(f)) f = 0.0f;
  cdf_.assign(n + 1, 0.0f);
  double acc = 0;
  std::vector<double> c(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    acc += func_[i];
    c[i + 1] = acc;
  }
  if (n == 0) return;
  if (acc <= 0) {
    for (size_t i = 0; i < n; ++i) func_[i] = 1.0f;
    acc = static_cast<double>(n);
    for (size_t i = 0; i <= n; ++i) c[i] = static_cast<double>(i);
  }
  for (size_t i = 0; i <= n; ++i) cdf_[i] = static_cast<float>(c[i] / acc);
  cdf_[n] = 1.0f;
  total_ = static_cast<float>(acc / static_cast<double>(n));
  const int g = static_cast<int>(std::min<size_t>(n, kMaxGuide));
  guide_.resize(static_cast<size_t>(g) + 1);
  for (int k = 0; k <= g; ++k) {
    const float t = static_cast<float>(k) / static_cast<float>(g);
    guide_[k] = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), t) - cdf_.begin()) - 1;
  }
}

Distribution1D::Discrete Distribution1D::sample_discrete(float u) const {
  const int n = size();
  // Largest i with cdf[i] <= u: between the guide entries of u's cell (checked; else all bins).
  int i;
  const int g = static_cast<int>(guide_.size()) - 1;
  const int k = g > 0 ? std::clamp(static_cast<int>(u * static_cast<float>(g)), 0, g - 1) : 0;
  const int lo = g > 0 ? std::max(guide_[k], 0) : 0, hi = g > 0 ? std::min(guide_[k + 1] + 2, n + 1) : 0;
  if (g > 0 && cdf_[lo] <= u && (hi > n || cdf_[hi - 1] > u)) {
    i = static_cast<int>(std::upper_bound(cdf_.begin() + lo, cdf_.begin() + hi, u) - cdf_.begin()) - 1;
  } else {
    i = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1;
  }
  i = std::clamp(i, 0, n - 1);
  while (i > 0 && func_[i] == 0) --i;  // never return a zero-weight bin (u at a boundary)
  while (i < n - 1 && func_[i] == 0) ++i;
  const float width = cdf_[i + 1] - cdf_[i];
  return {i, width, width > 0 ? std::min((u - cdf_[i]) / width, 0.99999994f) : 0.0f};
}

float Distribution1D::pmf(int i) const { return (i < 0 || i >= size()) ? 0.0f : cdf_[i + 1] - cdf_[i]; }

Distribution1D::Continuous Distribution1D::sample_continuous(float u) const {
  const Discrete d = sample_discrete(u);
  const int i = d.index;
  return {std::min((static_cast<float>(i) + d.remapped) / static_cast<float>(size()), 0.99999994f),
          total_ > 0 ? func_[i] / total_ : 0.0f, i};
}

Distribution2D::Distribution2D(const std::vector<float>& values, int nu, int nv) : nu_(nu), nv_(nv) {
  rows_.reserve(nv);
  std::vector<float> marg(nv);
  for (int v = 0; v < nv; ++v) {
    rows_.emplace_back(
        std::vector<float>(values.begin() + static_cast<long>(v) * nu, values.begin() + static_cast<long>(v + 1) * nu));
    // Rows that were all zero became uniform inside Distribution1D; their marginal weight stays zero.
    double s = 0;
    for (int u = 0; u < nu; ++u) {
      const float f = values[static_cast<size_t>(v) * nu + u];
      if (f > 0 && std::isfinite(f)) s += f;
    }
    marg[v] = static_cast<float>(s / nu);
  }
  marginal_ = Distribution1D(marg);
}

Distribution2D::Sample Distribution2D::sample(const Imath::V2f& u) const {
  const Distribution1D::Continuous v = marginal_.sample_continuous(u.y);
  const Distribution1D::Continuous uu = rows_[v.bin].sample_continuous(u.x);
  return {{uu.x, v.x}, v.pdf * uu.pdf};
}

float Distribution2D::pdf(const Imath::V2f& uv) const {
  const int iu = std::clamp(static_cast<int>(uv.x * nu_), 0, nu_ - 1);
  const int iv = std::clamp(static_cast<int>(uv.y * nv_), 0, nv_ - 1);
  if (marginal_.total() <= 0) return 0.0f;
  const Distribution1D& row = rows_[iv];
  // p(v) * p(u | v) = (marg_v / marg_total) * (f / row_total), with row_total = marg_v.
  return row.func(iu) / marginal_.total() * (marginal_.func(iv) > 0 ? 1.0f : 0.0f);
}

}  // namespace gt::render
