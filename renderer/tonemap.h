// Display transform for 8-bit output: exposure, a filmic curve, sRGB encoding.
#pragma once

#include <cmath>

#include "core/vecmath.h"

namespace finray::render {

// Narkowicz's fit of the ACES reference rendering transform (2015,
// "ACES Filmic Tone Mapping Curve"): maps [0, inf) to [0, 1), near-linear at the toe.
inline float filmic(float x) {
  x = std::max(0.0f, x);
  return clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

// IEC 61966-2-1 sRGB transfer function, linear [0, 1] to encoded [0, 1].
inline float srgb_encode(float c) {
  c = clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// Linear scene radiance to display sRGB in [0, 1]; exposure in stops.
inline Vec3f tonemap(Vec3f linear, float exposure_stops) {
  const float k = std::exp2(exposure_stops);
  return {srgb_encode(filmic(linear.x * k)), srgb_encode(filmic(linear.y * k)), srgb_encode(filmic(linear.z * k))};
}

}  // namespace finray::render
