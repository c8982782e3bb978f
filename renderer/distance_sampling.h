// Distances along a ray segment drawn in proportion to the light that
// crosses it (Beer-Lambert): one exponential truncated to the segment, and an
// equal mixture of one per colour channel (Pharr, Jakob & Humphreys,
// "Physically Based Rendering", 4th ed., §14.1: spectral MIS over the
// channels, the balance heuristic). What the path tracer samples a medium
// point with (integrator.cpp); tested in tests/renderer/distance_sampling_test.cpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vecmath.h"

namespace finray::render {

// The density proportional to exp(-rate (t - t0)) on [t0, t0 + length]
// (length may be infinite when rate > 0). A negative rate grows along the
// segment: it is sampled from the far end, so that nothing overflows.
class TruncatedExponential {
 public:
  TruncatedExponential() = default;
  TruncatedExponential(float t0, float length, float rate) : t0_(t0), length_(length), rate_(rate) {
    uniform_ = std::isfinite(length) && std::abs(rate * length) < 1e-4f;
    mass_ = uniform_ ? length : -std::expm1(-std::abs(rate) * length);  // 1 - exp(-|rate| length)
  }
  // Whether it is a density at all: an endless segment needs a positive rate.
  bool valid() const { return length_ > 0 && (std::isfinite(length_) ? mass_ > 0 : rate_ > 0); }
  float sample(float u) const {
    if (uniform_) return t0_ + u * length_;
    const float s = -std::log1p(-u * mass_) / std::abs(rate_);  // from the near end (rate > 0) or the far one
    return rate_ > 0 ? t0_ + s : t0_ + length_ - s;
  }
  float pdf(float t) const {
    if (uniform_) return 1 / length_;
    const float s = rate_ > 0 ? t - t0_ : t0_ + length_ - t;
    return std::abs(rate_) * std::exp(-std::abs(rate_) * s) / mass_;
  }

 private:
  float t0_ = 0, length_ = 0, rate_ = 0, mass_ = 0;
  bool uniform_ = false;
};

// An equal mixture of one truncated exponential per colour channel over the
// segment [t0, t1], of rate rates[c] (channels whose exponential is no
// density, an endless segment of rate 0, are left out). Drawing a channel
// and then a distance from it, the density is the mixture's: the balance
// heuristic over the channels, so that a channel the water absorbs fast does
// not make noise in the others.
class ChannelMixture {
 public:
  ChannelMixture(float t0, float t1, Vec3f rates) {
    for (int c = 0; c < 3; ++c)
      if (const TruncatedExponential d(t0, t1 - t0, rates[c]); d.valid()) parts_[count_++] = d;
  }
  int count() const { return count_; }
  const TruncatedExponential& part(int i) const { return parts_[i]; }
  float pdf(float t) const {
    float sum = 0;
    for (int i = 0; i < count_; ++i) sum += parts_[i].pdf(t);
    return count_ > 0 ? sum / float(count_) : 0.0f;
  }
  // A distance from the channel std::min(count - 1, u_channel * count).
  float sample(float u_channel, float u) const {
    return parts_[std::min(count_ - 1, int(u_channel * float(count_)))].sample(u);
  }

 private:
  TruncatedExponential parts_[3];
  int count_ = 0;
};

}  // namespace finray::render
