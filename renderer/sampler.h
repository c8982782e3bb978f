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
#include <span>

#include "core/hash.h"
#include "core/vecmath.h"

namespace finray::render {

// In shifts and masks alone, so that loops of it vectorise (PixelPositions);
// the compiler still finds the byte swap in the last two steps.
constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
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
// The index is a full 32-bit scrambled value, so the second dimension is
// applied a byte at a time: table k holds, for every byte b, the XOR of the
// direction numbers r_{8k+j} of b's set bits j.
struct SobolTables {
  std::uint32_t t[4][256] = {};
  constexpr SobolTables() {
    std::uint32_t r[32] = {};
    r[0] = 1;
    for (int k = 1; k < 32; ++k) r[k] = r[k - 1] ^ (r[k - 1] << 1);
    for (int k = 0; k < 4; ++k)
      for (int b = 0; b < 256; ++b)
        for (int j = 0; j < 8; ++j)
          if (b & (1 << j)) t[k][b] ^= r[8 * k + j];
  }
};
inline constexpr SobolTables kSobolTables{};

constexpr void sobol2_reversed(std::uint32_t i, std::uint32_t& x, std::uint32_t& y) {
  x = i;
  const auto& t = kSobolTables.t;
  y = t[0][i & 0xff] ^ t[1][(i >> 8) & 0xff] ^ t[2][(i >> 16) & 0xff] ^ t[3][i >> 24];
}

// The scrambling seeds of a dimension pair's two coordinates, from its hash.
constexpr std::uint32_t x_seed(std::uint64_t h) { return std::uint32_t(h >> 32); }
constexpr std::uint32_t y_seed(std::uint64_t h) { return std::uint32_t(h >> 32) ^ 0x5bd1e995u; }

// A coordinate in [0, 1) from its bit-reversed Sobol value, Owen-scrambled by `seed`.
inline float scrambled_unit(std::uint32_t reversed, std::uint32_t seed) {
  return float(reverse_bits(laine_karras(reversed, seed)) >> 8) * 0x1.0p-24f;
}

// The per-pixel part of the hashing, shared by all of a pixel's samples: the
// pixel's key and the hashes of its first dimensions.
class PixelSeed {
 public:
  static constexpr int kCached = 12;
  PixelSeed(std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel)
      : key_(mix64(mix64(mix64(seed) ^ frame) ^ pixel)) {
    for (int d = 0; d < kCached; ++d) hash_[d] = hash_of(std::uint64_t(d) + 1);
  }
  // The hash of dimension pair d (1-based).
  std::uint64_t dimension_hash(std::uint64_t d) const { return d <= kCached ? hash_[d - 1] : hash_of(d); }

 private:
  std::uint64_t hash_of(std::uint64_t d) const { return mix64(key_ + 0x9e3779b97f4a7c15ull * d); }
  std::uint64_t key_;
  std::uint64_t hash_[kCached];
};

class Sampler {
 public:
  // `pixel` must outlive the sampler. `drawn` dimension pairs are taken as
  // drawn already (by PixelPositions).
  Sampler(const PixelSeed& pixel, std::uint32_t sample, std::uint64_t drawn = 0)
      : pixel_(&pixel), sample_(sample), dimension_(drawn) {}

  // Uniform in [0, 1)^2, stratified over the pixel's samples.
  Vec2f next2() {
    const std::uint64_t h = pixel_->dimension_hash(++dimension_);
    std::uint32_t x, y;
    sobol2_reversed(index(h), x, y);
    return {scrambled_unit(x, x_seed(h)), scrambled_unit(y, y_seed(h))};
  }
  // Uniform in [0, 1), stratified over the pixel's samples: next2().x,
  // without working out the second coordinate.
  float next() {
    const std::uint64_t h = pixel_->dimension_hash(++dimension_);
    return scrambled_unit(index(h), x_seed(h));  // the first Sobol dimension, bit-reversed, is the index itself
  }

 private:
  // The sample index, shuffled by this dimension pair's own Owen scrambling,
  // which decorrelates the pairs. The first pair (the position in the pixel,
  // drawn for every camera ray) keeps the index as it is: the others are
  // decorrelated from it by their own shuffles.
  std::uint32_t index(std::uint64_t h) const {
    return dimension_ == 1 ? sample_ : owen_scramble(sample_, std::uint32_t(h));
  }

  const PixelSeed* pixel_;
  std::uint32_t sample_;
  std::uint64_t dimension_ = 0;
};

// The first dimension pair (the position in the pixel) of a row of pixels,
// one sample index at a time: what each pixel's first Sampler::next2() would
// return, bit for bit. That pair leaves the sample index unshuffled, so its
// Sobol point is the same for every pixel and only the scrambling differs:
// a plain loop over the pixels' seeds, which the compiler vectorises. The
// pixels' samplers then start at their second pair (Sampler(pixel, s, 1)).
class PixelPositions {
 public:
  static constexpr int kMax = 16;
  explicit PixelPositions(std::span<const PixelSeed> pixels) : n_(int(pixels.size())) {
    for (int i = 0; i < n_; ++i) {
      const std::uint64_t h = pixels[std::size_t(i)].dimension_hash(1);
      seed_x_[i] = x_seed(h), seed_y_[i] = y_seed(h);
    }
  }
  // The positions of sample `sample` in [0, 1)^2, one per pixel.
  void draw(std::uint32_t sample, float* u, float* v) const {
    std::uint32_t x, y;
    sobol2_reversed(sample, x, y);
    for (int i = 0; i < n_; ++i) {
      u[i] = scrambled_unit(x, seed_x_[i]);
      v[i] = scrambled_unit(y, seed_y_[i]);
    }
  }

 private:
  int n_;
  std::uint32_t seed_x_[kMax], seed_y_[kMax];
};

}  // namespace finray::render
