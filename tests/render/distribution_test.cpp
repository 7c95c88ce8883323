// Distribution1D's guide table (render/distribution.h) must not change which bin a u picks: for every u
// tried, sample_discrete equals the search of the whole CDF (the largest i with cdf[i] <= u, skipping
// zero-weight bins), on a peaked "sun" row, a row with runs of empty bins, and a uniform one.
#include "render/distribution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gt::render {
namespace {

int reference_bin(const std::vector<float>& w, float u) {
  double sum = 0;
  for (float x : w) sum += x > 0 ? x : 0;
  std::vector<float> cdf(w.size() + 1, 0.0f);
  double acc = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    acc += w[i] > 0 ? w[i] : 0;
    cdf[i + 1] = static_cast<float>(acc / sum);
  }
  cdf.back() = 1.0f;
  const int n = static_cast<int>(w.size());
  int i = std::clamp(static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()) - 1, 0, n - 1);
  while (i > 0 && !(w[i] > 0)) --i;
  while (i < n - 1 && !(w[i] > 0)) ++i;
  return i;
}

TEST(Distribution1D, GuideTablePicksTheBinsOfAFullSearch) {
  std::vector<std::vector<float>> rows;
  std::vector<float> sun(1024, 0.01f);
  for (int i = 500; i < 504; ++i) sun[i] = 5000.0f;
  rows.push_back(sun);
  std::vector<float> gaps(777);
  uint32_t h = 12345;
  for (float& x : gaps) {
    h = h * 1664525u + 1013904223u;
    x = (h >> 28) < 6 ? 0.0f : static_cast<float>(h >> 8) / 16777216.0f;
  }
  rows.push_back(gaps);
  rows.push_back(std::vector<float>(64, 1.0f));
  for (const auto& w : rows) {
    const Distribution1D d(w);
    int checked = 0;
    for (int k = 0; k < 200000; ++k) {
      const float u = std::min(static_cast<float>(k) / 200000.0f, 0.99999994f);
      ASSERT_EQ(d.sample_discrete(u).index, reference_bin(w, u)) << "u " << u << " bins " << w.size();
      ++checked;
    }
    // Exactly at and next to every CDF value, where a cell boundary and a bin boundary can meet.
    double acc = 0, sum = 0;
    for (float x : w) sum += x > 0 ? x : 0;
    for (size_t i = 0; i < w.size(); ++i) {
      acc += w[i] > 0 ? w[i] : 0;
      const float c = static_cast<float>(acc / sum);
      for (const float u : {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)}) {
        if (!(u < 1.0f)) continue;
        ASSERT_EQ(d.sample_discrete(u).index, reference_bin(w, u)) << "u " << u;
        ++checked;
      }
    }
    EXPECT_GT(checked, 200000);
  }
}

}  // namespace
}  // namespace gt::render
