// Sampler stratification and determinism, filter importance sampling matching the filter profile, and
// camera geometry (field of view, thin-lens focus).
#include "render/camera.h"
#include "render/film.h"
#include "render/render_settings.h"
#include "render/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace gt::render {
namespace {

TEST(Sampler, IsPureFunctionOfItsInputs) {
  PixelSampler a(1, 2, 3, 4, 5), b(1, 2, 3, 4, 5), c(1, 2, 3, 4, 6), d(2, 2, 3, 4, 5);
  for (int k = 0; k < 8; ++k) {
    const Imath::V2f va = a.next_2d(), vb = b.next_2d(), vc = c.next_2d(), vd = d.next_2d();
    EXPECT_EQ(va, vb);
    EXPECT_NE(va, vc);
    EXPECT_NE(va, vd);
    EXPECT_GE(va.x, 0.0f);
    EXPECT_LT(va.x, 1.0f);
  }
}

// Precomputed per-pixel seeds give the same stream as hashing per sample, also past the cached pairs
// and after set_dimension jumps.
TEST(Sampler, PrecomputedPixelSeedsGiveTheSameValues) {
  const PixelSeeds seeds(9, 4, 123, 77, 5);
  for (uint32_t i = 0; i < 16; ++i) {
    PixelSampler hashed(9, 4, 123, 77, i), cached(seeds, i);
    for (int k = 0; k < 8; ++k) EXPECT_EQ(hashed.next_2d(), cached.next_2d()) << "sample " << i << " pair " << k;
    hashed.set_dimension(2);
    cached.set_dimension(2);
    EXPECT_EQ(hashed.next_2d(), cached.next_2d());
  }
  EXPECT_EQ(PixelSeeds(1, 0, 0, 0, 1000).count(), PixelSeeds::kMaxPairs);
  // The seeds are hashed on first use: the order in which pairs are first touched must not matter.
  const PixelSeeds backwards(9, 4, 123, 77, 5);
  for (uint32_t i = 0; i < 4; ++i)
    for (int k = 4; k >= 0; --k) {
      PixelSampler hashed(9, 4, 123, 77, i), cached(backwards, i);
      hashed.set_dimension(static_cast<uint32_t>(k));
      cached.set_dimension(static_cast<uint32_t>(k));
      EXPECT_EQ(hashed.next_2d(), cached.next_2d()) << "sample " << i << " pair " << k;
    }
}

// Owen-scrambled Sobol (0,2)-sequence: the first 2^m points of every dimension pair put exactly one
// point into each of the 2^m elementary intervals of every shape (here 1 x 2^m, 2^m x 1, 2^(m/2) square).
TEST(Sampler, FirstPowerOfTwoPointsAreStratified) {
  const int m = 6, n = 1 << m;
  for (uint32_t pair : {0u, 1u, 7u, 30u}) {
    std::set<int> rows, cols, cells;
    for (int i = 0; i < n; ++i) {
      PixelSampler s(9, 1, 17, 33, static_cast<uint32_t>(i));
      s.set_dimension(pair);
      const Imath::V2f u = s.next_2d();
      rows.insert(static_cast<int>(u.y * n));
      cols.insert(static_cast<int>(u.x * n));
      cells.insert(static_cast<int>(u.x * 8) * 8 + static_cast<int>(u.y * 8));
    }
    EXPECT_EQ(rows.size(), size_t(n)) << pair;
    EXPECT_EQ(cols.size(), size_t(n)) << pair;
    EXPECT_EQ(cells.size(), size_t(n)) << pair;
  }
}

// pair_at(p, j) is pair p of sample j's own stream, whatever the sampler's index and dimension; indices n i + k
// over i < spp, k < n are the first n spp points of the sequence, so they are stratified as one set (the camera
// vertex's sky samples, PathIntegrator), while the n points of one sample are not the same point.
TEST(Sampler, PairAtIsAnotherSamplesPairAndNSamplesOfEachAreOneStratifiedSet) {
  const PixelSeeds seeds(9, 1, 17, 33, 12);
  for (uint32_t pair : {3u, 5u, 40u}) {
    for (uint32_t j : {0u, 1u, 6u, 1000u}) {
      PixelSampler other(seeds, j);
      other.set_dimension(pair);
      const Imath::V2f want = other.next_2d();
      PixelSampler s(seeds, 3);
      s.set_dimension(7);
      const Imath::V2f got = s.pair_at(pair, j);
      EXPECT_EQ(got.x, want.x);
      EXPECT_EQ(got.y, want.y);
      EXPECT_EQ(s.next_2d().x, PixelSampler(seeds, 3).pair_at(7, 3).x);  // the dimension is untouched
      EXPECT_EQ(PixelSampler(seeds, j).sample_index(), j);
    }
    // 64 points: one in each elementary interval of every shape 2^a x 2^(6 - a), a = 0..6: a (0, 6, 2)-net.
    const int n = 4, spp = 16;
    std::vector<Imath::V2f> points;
    for (int i = 0; i < spp; ++i) {
      const PixelSampler s(seeds, static_cast<uint32_t>(i));
      for (int k = 0; k < n; ++k) points.push_back(s.pair_at(pair, static_cast<uint32_t>(n * i + k)));
    }
    for (int a = 0; a <= 6; ++a) {
      const int nx = 1 << a, ny = 1 << (6 - a);
      std::set<int> cells;
      for (const Imath::V2f& u : points) cells.insert(static_cast<int>(u.x * nx) * ny + static_cast<int>(u.y * ny));
      EXPECT_EQ(cells.size(), size_t(n * spp)) << "pair " << pair << ", intervals " << nx << " x " << ny;
    }
  }
}

TEST(Sampler, DimensionsAreDecorrelated) {
  // Correlation between pair 0's x and pair 1's x over 4096 samples is near zero.
  double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    PixelSampler s(1, 0, 5, 5, static_cast<uint32_t>(i));
    const double x = s.next_2d().x, y = s.next_2d().x;
    sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
  }
  const double cov = sxy / n - sx / n * sy / n;
  const double corr = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(corr), 0.05);
}

TEST(Film, FilterSamplesFollowTheProfile) {
  for (PixelFilter f : {PixelFilter::BlackmanHarris, PixelFilter::Gaussian}) {
    FilterSampler fs(f, 1.5f);
    const int bins = 12, n = 1 << 16;
    std::vector<double> hist(bins, 0);
    for (int i = 0; i < n; ++i) {
      PixelSampler s(1, 0, 0, 0, static_cast<uint32_t>(i));
      const Imath::V2f o = fs.sample(s.next_2d());
      ASSERT_LE(std::abs(o.x), 1.5f);
      hist[std::min(bins - 1, static_cast<int>((o.x + 1.5f) / 3.0f * bins))] += 1.0 / n;
    }
    // Expected bin mass by numerical integration of the profile.
    double total = 0;
    std::vector<double> expect(bins, 0);
    for (int k = 0; k < 12000; ++k) {
      const float x = -1.5f + 3.0f * (k + 0.5f) / 12000;
      expect[k * bins / 12000] += fs.profile(x);
      total += fs.profile(x);
    }
    for (int b = 0; b < bins; ++b) EXPECT_NEAR(hist[b], expect[b] / total, 0.003) << b;
  }
}

TEST(Camera, FieldOfViewAndFocus) {
  CameraDesc d;
  d.position = {0, 0, 1};
  d.look_at = {0, 0, 0};
  d.fov_deg = 40;
  Camera cam(d, 200, 100);
  Imath::V3f o, dir;
  cam.generate_ray(100, 50, {0.5f, 0.5f}, o, dir);
  EXPECT_NEAR(dir.z, -1.0f, 1e-6f);
  cam.generate_ray(100, 0, {0.5f, 0.5f}, o, dir);  // top edge: 20 degrees up
  EXPECT_NEAR(std::atan2(dir.y, -dir.z), 20.0 * M_PI / 180, 1e-5);
  cam.generate_ray(200, 50, {0.5f, 0.5f}, o, dir);  // right edge
  EXPECT_NEAR(std::tan(std::atan2(dir.x, -dir.z)), 2 * std::tan(20.0 * M_PI / 180), 1e-5);

  // f/2 at 40 degrees on a 24 mm film back: f = 12 mm / tan(20 deg), aperture radius f / 4.
  d.f_stop = 2;
  d.focus_m = 0.7;
  Camera lens(d, 200, 100);
  EXPECT_NEAR(lens.focal_length_m(), 0.012 / std::tan(20.0 * M_PI / 180), 1e-6);
  EXPECT_NEAR(lens.aperture_radius_m(), lens.focal_length_m() / 4, 1e-7);
  // Rays through one pixel from different lens points meet on the focus plane (z = 1 - 0.7).
  Imath::V3f o1, d1, o2, d2;
  lens.generate_ray(130, 20, {0.1f, 0.2f}, o1, d1);
  lens.generate_ray(130, 20, {0.9f, 0.7f}, o2, d2);
  EXPECT_GT((o1 - o2).length(), 0.001f);
  const Imath::V3f p1 = o1 + d1 * ((0.3f - o1.z) / d1.z), p2 = o2 + d2 * ((0.3f - o2.z) / d2.z);
  EXPECT_NEAR((p1 - p2).length(), 0.0f, 1e-5f);
}

}  // namespace
}  // namespace gt::render
