// Light in a homogeneous medium: where a ray crosses it, how much gets
// through (Beer-Lambert), and the Henyey-Greenstein phase function.
#pragma once

#include <cmath>
#include <limits>

#include "core/vecmath.h"
#include "renderer/scene.h"

namespace finray::render {

inline Vec3f extinction(const Medium& m) { return m.absorption + m.scattering; }

// The part [t0, t1] of the ray o + t d, t in [tmin, tmax], inside the box
// (slab method; infinite faces are allowed). False when it misses.
inline bool clip_to_box(const Bounds3f& box, Vec3f o, Vec3f d, float tmin, float tmax, float& t0, float& t1) {
  t0 = tmin, t1 = tmax;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < box.lo[k] || o[k] > box.hi[k]) return false;
      continue;
    }
    const float inv = 1 / d[k];
    float a = (box.lo[k] - o[k]) * inv, b = (box.hi[k] - o[k]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

// Length of the ray o + t d, t in [0, tmax], that lies in the medium (d unit).
inline float length_in_medium(const Medium& m, Vec3f o, Vec3f d, float tmax) {
  float t0, t1;
  return clip_to_box(m.region, o, d, 0, tmax, t0, t1) ? t1 - t0 : 0.0f;
}

// exp(-sigma_t * length) per channel; an infinite length in a channel with
// no extinction passes everything.
inline Vec3f transmittance(const Medium& m, float length) {
  const Vec3f s = extinction(m);
  auto one = [&](float sigma) { return sigma > 0 ? std::exp(-sigma * length) : 1.0f; };
  return {one(s.x), one(s.y), one(s.z)};
}

// Henyey-Greenstein density over solid angle of scattering by an angle whose
// cosine is cos_theta (between the travel directions before and after).
inline float hg_phase(float g, float cos_theta) {
  const float denom = 1 + g * g - 2 * g * cos_theta;
  return (1 - g * g) / (4 * kPi * denom * std::sqrt(denom));
}

// A direction after scattering, drawn from hg_phase around the travel direction `dir`.
inline Vec3f sample_hg(float g, Vec3f dir, Vec2f u) {
  float cos_theta;
  if (std::abs(g) < 1e-3f) {
    cos_theta = 1 - 2 * u.x;
  } else {
    const float s = (1 - g * g) / (1 - g + 2 * g * u.x);
    cos_theta = clamp((1 + g * g - s * s) / (2 * g), -1, 1);
  }
  const float sin_theta = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
  const float phi = 2 * kPi * u.y;
  Vec3f t, b;
  make_basis(dir, t, b);
  return normalize(t * (sin_theta * std::cos(phi)) + b * (sin_theta * std::sin(phi)) + dir * cos_theta);
}

}  // namespace finray::render
