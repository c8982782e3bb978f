// Counter-based random numbers: every sample is a pure function of
// (seed, frame, pixel, sample index, dimension), so an image is the same
// whatever the thread count or tile order (style.md, after Embree's
// RandomSampler_init(x, y, frame*spp + i)).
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

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel, std::uint32_t sample)
      : key_(mix64(mix64(mix64(seed) ^ frame) ^ (std::uint64_t(pixel) << 32 | sample))) {}

  // Uniform in [0, 1).
  float next() {
    const std::uint64_t bits = mix64(key_ + 0x9e3779b97f4a7c15ull * ++dimension_);
    return float(bits >> 40) * 0x1.0p-24f;
  }
  Vec2f next2() {
    const float a = next();
    return {a, next()};
  }

 private:
  std::uint64_t key_;
  std::uint64_t dimension_ = 0;
};

}  // namespace finray::render
