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
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// Owen scrambling of the bits of a fraction x / 2^32 (Burley 2020, listing 3,
// with the Laine-Karras-style hash of his listing 2 improved constants).
constexpr std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

// The first two Sobol dimensions: van der Corput, and the second with
// direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1).
constexpr void sobol2(std::uint32_t i, std::uint32_t& x, std::uint32_t& y) {
  x = reverse_bits(i);
  y = 0;
  for (std::uint32_t v = 0x80000000u; i != 0; i >>= 1, v ^= v >> 1)
    if (i & 1) y ^= v;
}

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel, std::uint32_t sample)
      : key_(mix64(mix64(mix64(seed) ^ frame) ^ pixel)), sample_(sample) {}

  // Uniform in [0, 1)^2, stratified over the pixel's samples.
  Vec2f next2() {
    const std::uint64_t h = mix64(key_ + 0x9e3779b97f4a7c15ull * ++dimension_);
    std::uint32_t x, y;
    sobol2(owen_scramble(sample_, std::uint32_t(h)), x, y);
    x = owen_scramble(x, std::uint32_t(h >> 32));
    y = owen_scramble(y, std::uint32_t(h >> 32) ^ 0x5bd1e995u);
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
