// Deterministic low-discrepancy samples: the shuffled, Owen-scrambled 2-D Sobol (0,2)-sequence of Burley,
// "Practical Hash-based Owen Scrambling" (JCGT 2020), with Laine-Karras style hashing (Vegdahl's
// constants). Every value is a pure function of (seed, frame, pixel, sample index, dimension): no global
// state, so output is identical for any thread count or frame range.
#pragma once

#include <Imath/ImathVec.h>

#include <cstdint>

namespace gt::render {

inline uint32_t hash_u32(uint32_t x) {  // lowbias32 (Chris Wellons)
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
inline uint32_t hash_combine(uint32_t seed, uint32_t v) {
  return hash_u32(seed ^ (v + 0x9e3779b9U + (seed << 6) + (seed >> 2)));
}

// Byte swap plus three swap steps inside the bytes (the sampler's hot path reverses 3 times per pair).
inline uint32_t reverse_bits_inline(uint32_t x) {
  x = __builtin_bswap32(x);
  x = ((x >> 1) & 0x55555555U) | ((x & 0x55555555U) << 1);
  x = ((x >> 2) & 0x33333333U) | ((x & 0x33333333U) << 2);
  return ((x >> 4) & 0x0F0F0F0FU) | ((x & 0x0F0F0F0FU) << 4);
}
uint32_t reverse_bits(uint32_t x);
uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed);  // Owen scramble of a base-2 fixed-point value
uint32_t sobol_dim1(uint32_t index);                          // second Sobol dimension (first = bit reversal)

inline uint32_t pixel_seed(uint32_t seed, uint32_t frame, uint32_t pixel_x, uint32_t pixel_y) {
  return hash_combine(hash_combine(hash_combine(hash_u32(seed), frame), pixel_x), pixel_y);
}
// Pair k's shuffle, x and y scramble seeds in a pixel's stream: PixelSeeds caches them, PixelSampler hashes
// the pairs past the cache; both call this, so the values are the same either way.
inline void pair_seeds(uint32_t pixel, uint32_t k, uint32_t out[3]) {
  out[0] = hash_combine(pixel, k);
  out[1] = hash_combine(out[0], 1);
  out[2] = hash_combine(out[0], 2);
}

// The per-pair scramble seeds of one pixel: they do not depend on the sample index, so the renderer
// computes them once per pixel instead of once per sample (3 hashes per pair). Each pair's seeds are hashed
// on its first use: a path that ends at its second vertex touches about a third of the pixel's pairs, and
// hashing all of them up front was 4-5% of a 1-spp frame. Pairs past `pairs` are hashed on every use. The
// values are the same either way. Not thread-safe: one pixel's seeds belong to the thread rendering it.
class PixelSeeds {
 public:
  static constexpr uint32_t kMaxPairs = 32;
  PixelSeeds(uint32_t seed, uint32_t frame, uint32_t pixel_x, uint32_t pixel_y, uint32_t pairs);
  uint32_t pixel() const { return pixel_; }
  uint32_t count() const { return count_; }
  // Shuffle, x and y scramble seeds of pair k < count().
  const uint32_t* pair(uint32_t k) const {
    if (!(ready_ & (1u << k))) fill(k);
    return s_[k];
  }

 private:
  void fill(uint32_t k) const;
  uint32_t pixel_;
  uint32_t count_;
  mutable uint32_t ready_ = 0;  // bit k: s_[k] is hashed
  mutable uint32_t s_[kMaxPairs][3];
};
static_assert(PixelSeeds::kMaxPairs <= 32, "PixelSeeds::ready_ has one bit per pair");

// One path's sample stream. Dimensions are consumed in pairs; each pair has its own shuffle and scramble.
class PixelSampler {
 public:
  PixelSampler(uint32_t seed, uint32_t frame, uint32_t pixel_x, uint32_t pixel_y, uint32_t sample_index)
      : pixel_seed_(pixel_seed(seed, frame, pixel_x, pixel_y)), reversed_index_(reverse_bits_inline(sample_index)) {}
  // The same stream with the pixel's seeds precomputed (seeds must outlive the sampler).
  PixelSampler(const PixelSeeds& seeds, uint32_t sample_index)
      : pixel_seed_(seeds.pixel()), reversed_index_(reverse_bits_inline(sample_index)), seeds_(&seeds) {}

  // Jump to a fixed dimension (e.g. per bounce) so later dimensions do not depend on earlier branches.
  void set_dimension(uint32_t pair) { pair_ = pair; }
  Imath::V2f next_2d();
  float next_1d() { return next_2d().x; }
  // Pair `pair` at another sample index of the same pixel sequence; this sampler's own dimension is left as
  // it is. Drawing index n * i + k (k < n) for each sample i gives one path n points of one stratified set:
  // over the pixel's first spp samples, n * spp points of the (0, 2)-sequence.
  Imath::V2f pair_at(uint32_t pair, uint32_t sample_index) const;
  uint32_t sample_index() const { return reverse_bits_inline(reversed_index_); }

 private:
  uint32_t pixel_seed_;
  uint32_t reversed_index_;  // reverse_bits(sample index): the shuffle scrambles the reversed index
  uint32_t pair_ = 0;
  const PixelSeeds* seeds_ = nullptr;
};

}  // namespace gt::render
