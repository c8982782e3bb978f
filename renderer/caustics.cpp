#include "renderer/caustics.h"

#include <cmath>

#include "renderer/environment.h"  // kWaterIor

namespace finray::render {
namespace {

constexpr float kGravity = 9.81f;  // m/s^2: deep-water dispersion, omega^2 = g k

// A wave of the surface: integer wave numbers (m, n) over the period keep the
// pattern periodic; amplitudes fall off as k^-1.5, roughly a wind sea's slope spectrum.
struct Wave {
  int m, n;
  float phase;
};
constexpr Wave kWaves[] = {{2, 0, 0.0f},  {1, 2, 1.7f},  {-2, 1, 4.1f},  {3, 1, 2.3f},
                           {-1, 3, 5.3f}, {4, -2, 0.9f}, {-3, -3, 3.3f}, {5, 2, 2.9f}};

}  // namespace

CausticPattern::CausticPattern(const Caustics& caustics, Vec3f toward_sun, float time)
    : c_(caustics), axis_(normalize(toward_sun)), period_(2 * caustics.wavelength) {
  const int n = kResolution;
  texels_.assign(std::size_t(n) * std::size_t(n), 0);
  // The sun above the surface: the ray leaving the water toward the sun,
  // refracted out into air (a sun past the critical angle is taken as grazing).
  Vec3f up_in_air;
  if (!refract(axis_, {0, -1, 0}, kWaterIor, up_in_air)) {
    const Vec3f h = normalize(Vec3f{axis_.x, 0, axis_.z});
    up_in_air = normalize(h + Vec3f{0, 1e-3f, 0});
  }
  const Vec3f incident = -up_in_air;
  const Vec3f mean_down = -axis_;

  float sum_amp2 = 0;
  for (const Wave& w : kWaves) sum_amp2 += std::pow(float(w.m * w.m + w.n * w.n), -1.5f);
  const float amp_scale = c_.wave_height / std::sqrt(0.5f * sum_amp2);

  // The surface is h = sum of a sin(kx x + kz z - omega t + phase); its slope
  // along x is a kx cos(...), along z a kz cos(...).
  struct Slope {
    float kx, kz, ax, az, phase;
  };
  std::vector<Slope> slopes;
  for (const Wave& w : kWaves) {
    const float kx = 2 * kPi / period_ * float(w.m), kz = 2 * kPi / period_ * float(w.n);
    const float a = amp_scale * std::pow(float(w.m * w.m + w.n * w.n), -0.75f);
    const float omega = std::sqrt(kGravity * std::sqrt(kx * kx + kz * kz));
    slopes.push_back({kx, kz, a * kx, a * kz, w.phase - omega * time});
  }

  // Photons from a regular grid on one period of the surface, three per texel side.
  const int photons = 3 * n;
  const float depth = c_.focus_depth;
  for (int j = 0; j < photons; ++j)
    for (int i = 0; i < photons; ++i) {
      const float x = (float(i) + 0.5f) / float(photons) * period_;
      const float z = (float(j) + 0.5f) / float(photons) * period_;
      float dhdx = 0, dhdz = 0;
      for (const Slope& w : slopes) {
        const float c = std::cos(w.kx * x + w.kz * z + w.phase);
        dhdx += c * w.ax, dhdz += c * w.az;
      }
      Vec3f down;
      if (!refract(incident, normalize(Vec3f{-dhdx, 1, -dhdz}), 1 / kWaterIor, down) || down.y >= 0) continue;
      // Where this photon lands at the focus depth, relative to the unperturbed ray.
      const float dx = (down.x / -down.y - mean_down.x / -mean_down.y) * depth;
      const float dz = (down.z / -down.y - mean_down.z / -mean_down.y) * depth;
      const float gx = (x + dx) / period_ * float(n) - 0.5f, gz = (z + dz) / period_ * float(n) - 0.5f;
      const float fx = std::floor(gx), fz = std::floor(gz);
      const float wx = gx - fx, wz = gz - fz;
      auto wrap = [n](int v) { return std::size_t(((v % n) + n) % n); };
      const int ix = int(fx), iz = int(fz);
      texels_[wrap(iz) * std::size_t(n) + wrap(ix)] += (1 - wx) * (1 - wz);
      texels_[wrap(iz) * std::size_t(n) + wrap(ix + 1)] += wx * (1 - wz);
      texels_[wrap(iz + 1) * std::size_t(n) + wrap(ix)] += (1 - wx) * wz;
      texels_[wrap(iz + 1) * std::size_t(n) + wrap(ix + 1)] += wx * wz;
    }
  // A small blur against photon noise, then mean 1.
  std::vector<float> blurred(texels_.size());
  double total = 0;
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      float s = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx)
          s += texels_[std::size_t((z + dz + n) % n) * std::size_t(n) + std::size_t((x + dx + n) % n)] *
               float((2 - std::abs(dx)) * (2 - std::abs(dz)));
      blurred[std::size_t(z) * std::size_t(n) + std::size_t(x)] = s / 16;
      total += s / 16;
    }
  const float mean = float(total / double(blurred.size()));
  for (float& v : blurred) v = mean > 0 ? v / mean : 1;
  texels_ = std::move(blurred);
}

float CausticPattern::at(Vec3f p) const {
  const float depth = c_.surface_height - p.y;
  if (depth <= 0) return 1;
  // Up the sun's ray to the surface.
  const float s = depth / std::max(axis_.y, 1e-3f);
  const float x = p.x + axis_.x * s, z = p.z + axis_.z * s;
  const int n = kResolution;
  const float gx = x / period_ * float(n) - 0.5f, gz = z / period_ * float(n) - 0.5f;
  const float fx = std::floor(gx), fz = std::floor(gz);
  const float wx = gx - fx, wz = gz - fz;
  // The four texels about the point, wrapped into the period once.
  const int x0 = ((int(fx) % n) + n) % n, z0 = ((int(fz) % n) + n) % n;
  const int x1 = x0 + 1 == n ? 0 : x0 + 1, z1 = z0 + 1 == n ? 0 : z0 + 1;
  const float* row0 = &texels_[std::size_t(z0) * std::size_t(n)];
  const float* row1 = &texels_[std::size_t(z1) * std::size_t(n)];
  const float v = (1 - wz) * ((1 - wx) * row0[x0] + wx * row0[x1]) + wz * ((1 - wx) * row1[x0] + wx * row1[x1]);
  const float focus = std::min(1.0f, depth / c_.focus_depth);
  return lerp(1.0f, v, c_.strength * focus);
}

}  // namespace finray::render
