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
}

int Distribution1D::sample_discrete(float u, float* pmf, float* u_remapped) const {
  const int n = size();
  // Largest i with cdf[i] <= u.
  int i = static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()) - 1;
  i = std::clamp(i, 0, n - 1);
  while (i > 0 && func_[i] == 0) --i;  // never return a zero-weight bin (u at a boundary)
  while (i < n - 1 && func_[i] == 0) ++i;
  const float width = cdf_[i + 1] - cdf_[i];
  if (pmf) *pmf = width;
  if (u_remapped) *u_remapped = width > 0 ? std::min((u - cdf_[i]) / width, 0.99999994f) : 0.0f;
  return i;
}

float Distribution1D::pmf(int i) const { return (i < 0 || i >= size()) ? 0.0f : cdf_[i + 1] - cdf_[i]; }

float Distribution1D::sample_continuous(float u, float* pdf, int* bin) const {
  float pmf_i, du;
  const int i = sample_discrete(u, &pmf_i, &du);
  if (pdf) *pdf = total_ > 0 ? func_[i] / total_ : 0.0f;
  if (bin) *bin = i;
  return std::min((static_cast<float>(i) + du) / static_cast<float>(size()), 0.99999994f);
}

Distribution2D::Distribution2D(const std::vector<float>& values, int nu, int nv) : nu_(nu), nv_(nv) {
  rows_.reserve(nv);
  std::vector<float> marg(nv);
  for (int v = 0; v < nv; ++v) {
    rows_.emplace_back(std::vector<float>(values.begin() + static_cast<long>(v) * nu,
                                          values.begin() + static_cast<long>(v + 1) * nu));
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

Imath::V2f Distribution2D::sample(const Imath::V2f& u, float* pdf) const {
  float pdf_v, pdf_u;
  int v_bin;
  const float v = marginal_.sample_continuous(u.y, &pdf_v, &v_bin);
  const float uu = rows_[v_bin].sample_continuous(u.x, &pdf_u);
  if (pdf) *pdf = pdf_v * pdf_u;
  return {uu, v};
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
