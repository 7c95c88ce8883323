// Shuffled Owen-scrambled Sobol pairs (Burley 2020, listings 2-4).
#include "render/sampler.h"

namespace gt::render {

uint32_t reverse_bits(uint32_t x) { return reverse_bits_inline(x); }

namespace {
uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeaU;
  x += seed;
  x *= (seed >> 16) | 1U;
  x ^= x * 0x05526c56U;
  x ^= x * 0x53a22864U;
  return x;
}
}  // namespace

uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits_inline(laine_karras_permutation(reverse_bits_inline(x), seed));
}

namespace {
// Byte tables of the second Sobol dimension's generator matrix: the product with a 32-bit index is
// the XOR of four lookups (the shuffled index uses all 32 bits, so the bit loop would run 32 times).
// `rev` holds the same tables bit-reversed: reversal is linear over XOR, so reverse(sobol_dim1(i)) is the
// XOR of four reversed entries, which saves next_2d one reversal.
struct SobolDim1Tables {
  uint32_t t[4][256];
  uint32_t rev[4][256];
  SobolDim1Tables() {
    uint32_t dir[32];
    uint32_t v = 1U << 31;
    for (int b = 0; b < 32; ++b, v ^= v >> 1) dir[b] = v;
    for (int byte = 0; byte < 4; ++byte)
      for (uint32_t x = 0; x < 256; ++x) {
        uint32_t r = 0;
        for (int b = 0; b < 8; ++b)
          if (x & (1U << b)) r ^= dir[8 * byte + b];
        t[byte][x] = r;
        rev[byte][x] = reverse_bits_inline(r);
      }
  }
};
const SobolDim1Tables kSobolDim1;
}  // namespace

uint32_t sobol_dim1(uint32_t index) {
  return kSobolDim1.t[0][index & 0xFFU] ^ kSobolDim1.t[1][(index >> 8) & 0xFFU] ^
         kSobolDim1.t[2][(index >> 16) & 0xFFU] ^ kSobolDim1.t[3][index >> 24];
}

static uint32_t sobol_dim1_reversed(uint32_t index) {
  return kSobolDim1.rev[0][index & 0xFFU] ^ kSobolDim1.rev[1][(index >> 8) & 0xFFU] ^
         kSobolDim1.rev[2][(index >> 16) & 0xFFU] ^ kSobolDim1.rev[3][index >> 24];
}

PixelSeeds::PixelSeeds(uint32_t seed, uint32_t frame, uint32_t pixel_x, uint32_t pixel_y, uint32_t pairs)
    : pixel_(pixel_seed(seed, frame, pixel_x, pixel_y)), count_(pairs < kMaxPairs ? pairs : kMaxPairs) {}

void PixelSeeds::fill(uint32_t k) const {
  pair_seeds(pixel_, k, s_[k]);
  ready_ |= 1u << k;
}

Imath::V2f PixelSampler::next_2d() {
  // Same values as nested_uniform_scramble(index_, seed), nested_uniform_scramble(reverse_bits(shuffled),
  // seed_1), nested_uniform_scramble(sobol_dim1(shuffled), seed_2) (Burley listing 4) with the
  // reversals that cancel removed: reversed_index_ is reverse_bits(index_), fixed per sample.
  uint32_t hashed[3];
  const uint32_t* ks = hashed;
  if (seeds_ && pair_ < seeds_->count())
    ks = seeds_->pair(pair_);
  else
    pair_seeds(pixel_seed_, pair_, hashed);
  const uint32_t seed = ks[0], seed_x = ks[1], seed_y = ks[2];
  ++pair_;
  const uint32_t shuffled = reverse_bits_inline(laine_karras_permutation(reversed_index_, seed));
  const uint32_t x = reverse_bits_inline(laine_karras_permutation(shuffled, seed_x));
  const uint32_t y = reverse_bits_inline(laine_karras_permutation(sobol_dim1_reversed(shuffled), seed_y));
  // 24 bits so the float is exactly representable and strictly below 1.
  constexpr float k = 1.0f / 16777216.0f;
  return {static_cast<float>(x >> 8) * k, static_cast<float>(y >> 8) * k};
}

Imath::V2f PixelSampler::pair_at(uint32_t pair, uint32_t sample_index) const {
  PixelSampler other = *this;
  other.reversed_index_ = reverse_bits_inline(sample_index);
  other.pair_ = pair;
  return other.next_2d();
}

}  // namespace gt::render
