// Photographs shared by the photo fish's tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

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
        photo.rgb[i] =
            Vec3f{0.01f, 0.012f, 0.02f} * (1 + float(x) / float(photo.width)) + Vec3f{1, 1, 1} * std::abs(noise(rng));
    }
}

// `photo` with `margin` pixels more of its background colour `fill` on each side.
inline fish::PhotoImage with_margin(const fish::PhotoImage& photo, int margin, Vec3f fill = {1, 1, 1}) {
  fish::PhotoImage out{photo.width + 2 * margin, photo.height + 2 * margin, {}, {}, photo.name};
  out.rgb.assign(std::size_t(out.width) * std::size_t(out.height), fill);
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x)
      out.rgb[std::size_t(y + margin) * std::size_t(out.width) + std::size_t(x + margin)] =
          photo.rgb[std::size_t(y) * std::size_t(photo.width) + std::size_t(x)];
  return out;
}

// `photo` with its background replaced by a mid-grey gradient, 90 to 200
// of 255 in sRGB from left to right, with noise of 3 (seeded): the grey a
// barramundi's lilac throat and bright gill line come near in places.
inline void put_on_grey_gradient(fish::PhotoImage& photo, const fish::Cutout& cut) {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0, 3.0f / 255);
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(photo.width) + std::size_t(x);
      if (cut.mask[i]) continue;
      const float grey = (90 + 110 * float(x) / float(photo.width)) / 255;
      for (int k = 0; k < 3; ++k) photo.rgb[i][k] = std::pow(std::clamp(grey + noise(rng), 0.0f, 1.0f), 2.2f);
    }
}

// `photo` with a catalogue photograph's soft drop shadow on its background:
// the fish's mask `cut` moved by (dx, dy) pixels, blurred (three box blurs of
// radius `blur`, about a Gaussian of 1.4 blur), darkening the background by
// `darkening` of its light where it lies whole.
inline void put_drop_shadow(fish::PhotoImage& photo, const fish::Cutout& cut, int dx, int dy, int blur,
                            float darkening) {
  const int w = photo.width, h = photo.height;
  std::vector<float> shade(std::size_t(w) * std::size_t(h), 0.0f), next(shade.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x - dx >= 0 && y - dy >= 0 && x - dx < w && y - dy < h)
        shade[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
            cut.mask[std::size_t(y - dy) * std::size_t(w) + std::size_t(x - dx)];
  auto box = [&](int along_x) {  // one box blur, rows or columns, edges clamped
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float sum = 0;
        for (int k = -blur; k <= blur; ++k) {
          const int u = along_x ? std::clamp(x + k, 0, w - 1) : x, v = along_x ? y : std::clamp(y + k, 0, h - 1);
          sum += shade[std::size_t(v) * std::size_t(w) + std::size_t(u)];
        }
        next[std::size_t(y) * std::size_t(w) + std::size_t(x)] = sum / float(2 * blur + 1);
      }
    shade.swap(next);
  };
  for (int pass = 0; pass < 3; ++pass) box(1), box(0);
  for (std::size_t i = 0; i < shade.size(); ++i)
    if (!cut.mask[i]) photo.rgb[i] = photo.rgb[i] * (1 - darkening * shade[i]);
}

// `photo`'s background replaced by a light grey gradient, from 0.70 to 0.94
// of white (sRGB) left to right: the barramundi's pale pelvic fin is nearly
// its grey, as a shadow would be.
inline void put_on_light_gradient(fish::PhotoImage& photo, const fish::Cutout& cut) {
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(photo.width) + std::size_t(x);
      if (!cut.mask[i]) photo.rgb[i] = Vec3f{1, 1, 1} * std::pow(0.70f + 0.24f * float(x) / float(photo.width), 2.2f);
    }
}

}  // namespace finray::testing
