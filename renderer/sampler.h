// Low-discrepancy samples: Owen-scrambled Sobol points (Burley 2020,
// "Practical Hash-based Owen Scrambling", JCGT 9(4)), one scrambled 2D Sobol
// (0,2)-sequence per pair of dimensions, shuffled and scrambled by a hash of
// (seed, frame, pixel, dimension). Every value is a pure function of
// (seed, frame, pixel, sample index, dimension), so an image is the same
// whatever the thread count or tile order (style.md, after Embree's
// RandomSampler_init(x, y, frame*spp + i)), and the spp samples of a pixel
// are stratified in every pair of dimensions.
#pragma once

#include <cstdint>

#include "core/vecmath.h"

namespace finray::render {

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = __builtin_bswap32(x);
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  return ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
}

// The Laine-Karras-style hash of Burley 2020 (listing 2, with his improved
// constants): applied to bit-reversed values it is an Owen scrambling, each
// bit flipped by a hash of the bits above it.
constexpr std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// Owen scrambling of the bits of a fraction x / 2^32 (Burley 2020, listing 3).
constexpr std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

// The first two Sobol dimensions of point i, bit-reversed (the forms the
// scrambling works on): van der Corput reversed is i itself, and the second
// dimension's direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1) become
// r_k = r_{k-1} ^ (r_{k-1} << 1) from r_0 = 1.
constexpr void sobol2_reversed(std::uint32_t i, std::uint32_t& x, std::uint32_t& y) {
  x = i;
  y = 0;
  for (std::uint32_t r = 1; i != 0; i >>= 1, r ^= r << 1)
    if (i & 1) y ^= r;
}

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel, std::uint32_t sample)
      : key_(mix64(mix64(mix64(seed) ^ frame) ^ pixel)), sample_(sample) {}

  // Uniform in [0, 1)^2, stratified over the pixel's samples.
  Vec2f next2() {
    const std::uint64_t h = mix64(key_ + 0x9e3779b97f4a7c15ull * ++dimension_);
    // The sample index, shuffled by this dimension's own Owen scrambling.
    const std::uint32_t index = owen_scramble(sample_, std::uint32_t(h));
    std::uint32_t x, y;
    sobol2_reversed(index, x, y);
    x = reverse_bits(laine_karras(x, std::uint32_t(h >> 32)));
    y = reverse_bits(laine_karras(y, std::uint32_t(h >> 32) ^ 0x5bd1e995u));
    return {to_unit(x), to_unit(y)};
  }
  // Uniform in [0, 1), stratified over the pixel's samples.
  float next() { return next2().x; }

 private:
  static float to_unit(std::uint32_t bits) { return float(bits >> 8) * 0x1.0p-24f; }

  std::uint64_t key_;
  std::uint32_t sample_;
  std::uint64_t dimension_ = 0;
};

}  // namespace finray::render
