// Photographs shared by the photo fish's tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>

#include "fish/photo.h"

namespace finray::testing {

// `photo` with its background (where `cut` is not the fish) replaced by a
// dark, noisy gradient: near-black blue, brightening to the right, with
// half-normal noise of 0.004 (seeded: the same every run).
inline void put_on_dark_gradient(fish::PhotoImage& photo, const fish::Cutout& cut) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0, 0.004f);
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(photo.width) + std::size_t(x);
      if (!cut.mask[i])
        photo.rgb[i] = Vec3f{0.01f, 0.012f, 0.02f} * (1 + float(x) / float(photo.width)) +
                       Vec3f{1, 1, 1} * std::abs(noise(rng));
    }
}

}  // namespace finray::testing
