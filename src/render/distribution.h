// Piecewise-constant 1-D and 2-D distributions for importance sampling (pbrt-v4 section A.4.2 / A.5):
// light selection by power and lat-long environment sampling by luminance * sin(theta).
#pragma once

#include <Imath/ImathVec.h>

#include <vector>

namespace gt::render {

class Distribution1D {
 public:
  Distribution1D() = default;
  // Negative or NaN weights count as zero. All-zero weights: uniform.
  explicit Distribution1D(const std::vector<float>& weights);

  int size() const { return static_cast<int>(func_.size()); }
  float total() const { return total_; }  // sum of weights * (1/size) (the integral over [0,1))
  float weight_sum() const { return total_ * static_cast<float>(func_.size()); }
  // Discrete: index with probability weight / sum; remapped is u rescaled within the bin.
  struct Discrete {
    int index = 0;
    float pmf = 0;
    float remapped = 0;
  };
  Discrete sample_discrete(float u) const;
  float pmf(int i) const;
  // Continuous on [0,1): x with density pdf with respect to x, from bin `bin`.
  struct Continuous {
    float x = 0;
    float pdf = 0;
    int bin = 0;
  };
  Continuous sample_continuous(float u) const;
  float func(int i) const { return func_[i]; }

 private:
  std::vector<float> func_;
  std::vector<float> cdf_;  // size + 1
  // Guide table (Chen & Wu's cutpoint method): guide_[k] = the bin of u = k / G, so the search for u in
  // [k / G, (k + 1) / G) runs over guide_[k] .. guide_[k + 1] only (same result as a search of all bins).
  std::vector<int> guide_;  // G + 1 entries, G = size (at most kMaxGuide)
  static constexpr int kMaxGuide = 1 << 16;
  float total_ = 0.0f;
};

class Distribution2D {
 public:
  Distribution2D() = default;
  // values: nv rows of nu, row-major (row = v).
  Distribution2D(const std::vector<float>& values, int nu, int nv);
  // (u, v) in [0,1)^2 with density pdf in the unit square.
  struct Sample {
    Imath::V2f uv{0, 0};
    float pdf = 0;
  };
  Sample sample(const Imath::V2f& u) const;
  float pdf(const Imath::V2f& uv) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
  int nu_ = 0, nv_ = 0;
};

}  // namespace gt::render
