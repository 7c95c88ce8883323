// relMSE, SSIM and flicker (golden/image_metrics.h).
#include "golden/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gt::golden {

namespace {

Region resolve(Region r, int w, int h, size_t size_a, size_t size_b) {
  if (w <= 0 || h <= 0 || size_a != static_cast<size_t>(w) * h * 3 || size_b != size_a)
    throw std::invalid_argument("image_metrics: images are empty or their sizes differ");
  if (r.x1 < 0) r = {0, 0, w, h};
  if (r.x0 < 0 || r.y0 < 0 || r.x1 > w || r.y1 > h || r.x0 >= r.x1 || r.y0 >= r.y1)
    throw std::invalid_argument("image_metrics: region outside the image");
  return r;
}

double luminance(const float* c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

}  // namespace

double rel_mse(const std::vector<float>& x, const std::vector<float>& ref, int w, int h, Region r) {
  r = resolve(r, w, h, x.size(), ref.size());
  double s = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int xx = r.x0; xx < r.x1; ++xx)
      for (int c = 0; c < 3; ++c) {
        const size_t i = 3 * (static_cast<size_t>(y) * w + xx) + c;
        const double d = static_cast<double>(x[i]) - ref[i];
        s += d * d / (static_cast<double>(ref[i]) * ref[i] + 0.01);
      }
  return s / (3.0 * (r.x1 - r.x0) * (r.y1 - r.y0));
}

float display_value(float v) { return std::pow(std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f), 1.0f / 2.2f); }

double ssim(const std::vector<float>& x, const std::vector<float>& ref, int w, int h, Region r) {
  r = resolve(r, w, h, x.size(), ref.size());
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<double> a(n), b(n);
  for (size_t i = 0; i < n; ++i) {
    const float da[3] = {display_value(x[3 * i]), display_value(x[3 * i + 1]), display_value(x[3 * i + 2])};
    const float db[3] = {display_value(ref[3 * i]), display_value(ref[3 * i + 1]), display_value(ref[3 * i + 2])};
    a[i] = luminance(da);
    b[i] = luminance(db);
  }
  constexpr int kR = 5;
  double g[2 * kR + 1], gs = 0;
  for (int k = -kR; k <= kR; ++k) gs += g[k + kR] = std::exp(-k * k / (2 * 1.5 * 1.5));
  for (double& v : g) v /= gs;
  // Separable blur of a, b, a^2, b^2, ab with clamped borders.
  const auto blur = [&](const std::vector<double>& in) {
    std::vector<double> t(n), o(n);
    for (int y = 0; y < h; ++y)
      for (int xx = 0; xx < w; ++xx) {
        double s = 0;
        for (int k = -kR; k <= kR; ++k) s += g[k + kR] * in[static_cast<size_t>(y) * w + std::clamp(xx + k, 0, w - 1)];
        t[static_cast<size_t>(y) * w + xx] = s;
      }
    for (int y = 0; y < h; ++y)
      for (int xx = 0; xx < w; ++xx) {
        double s = 0;
        for (int k = -kR; k <= kR; ++k) s += g[k + kR] * t[static_cast<size_t>(std::clamp(y + k, 0, h - 1)) * w + xx];
        o[static_cast<size_t>(y) * w + xx] = s;
      }
    return o;
  };
  std::vector<double> aa(n), bb(n), ab(n);
  for (size_t i = 0; i < n; ++i) aa[i] = a[i] * a[i], bb[i] = b[i] * b[i], ab[i] = a[i] * b[i];
  const auto ma = blur(a), mb = blur(b), maa = blur(aa), mbb = blur(bb), mab = blur(ab);
  constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double s = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int xx = r.x0; xx < r.x1; ++xx) {
      const size_t i = static_cast<size_t>(y) * w + xx;
      const double va = maa[i] - ma[i] * ma[i], vb = mbb[i] - mb[i] * mb[i], cov = mab[i] - ma[i] * mb[i];
      s += (2 * ma[i] * mb[i] + c1) * (2 * cov + c2) / ((ma[i] * ma[i] + mb[i] * mb[i] + c1) * (va + vb + c2));
    }
  return s / ((r.x1 - r.x0) * static_cast<double>(r.y1 - r.y0));
}

double flicker(const std::vector<std::vector<float>>& frames, int w, int h, Region r) {
  if (frames.size() < 2) throw std::invalid_argument("image_metrics: flicker needs at least two frames");
  double s = 0;
  for (size_t f = 1; f < frames.size(); ++f) {
    r = resolve(r, w, h, frames[f].size(), frames[f - 1].size());
    for (int y = r.y0; y < r.y1; ++y)
      for (int xx = r.x0; xx < r.x1; ++xx)
        for (int c = 0; c < 3; ++c) {
          const size_t i = 3 * (static_cast<size_t>(y) * w + xx) + c;
          s += std::abs(static_cast<double>(display_value(frames[f][i])) - display_value(frames[f - 1][i]));
        }
  }
  return s / (3.0 * (r.x1 - r.x0) * (r.y1 - r.y0) * (frames.size() - 1));
}

}  // namespace gt::golden
