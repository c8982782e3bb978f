// The radiance of escaping rays as a light: the procedural sky or a
// latitude-longitude map, importance sampled by a piecewise-constant
// distribution over texels weighted by luminance and solid angle (pbrt-v3's
// InfiniteAreaLight; Pharr, Jakob & Humphreys, "Physically Based Rendering",
// 3rd ed., §14.2.4).
#pragma once

#include <vector>

#include "renderer/scene.h"

namespace finray::render {

// A piecewise-constant density on [0, 1)^2, sampled by inverting the marginal
// CDF of the rows and then the conditional CDF of the chosen row.
class Distribution2D {
 public:
  Distribution2D() = default;
  // `weights` is row-major, rows of `width`; every weight must be >= 0 and
  // at least one > 0.
  Distribution2D(std::vector<float> weights, int width, int height);
  // A point and its density with respect to area in [0, 1)^2.
  Vec2f sample(Vec2f u, float& pdf) const;
  float pdf(Vec2f p) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> weights_;     // normalised to average 1
  std::vector<float> row_cdf_;     // height_ + 1
  std::vector<float> column_cdf_;  // height_ * (width_ + 1)
  // Where each CDF's search starts (see find_interval in environment.cpp).
  std::vector<int> row_guide_;     // height_
  std::vector<int> column_guide_;  // height_ * width_
};

// Direction <-> map coordinates; see EnvironmentMap for the convention.
Vec2f direction_to_latlong(Vec3f dir, float rotation_deg);
Vec3f latlong_to_direction(Vec2f uv, float rotation_deg);

// Unpolarised Fresnel reflectance of a dielectric boundary, for light
// arriving at cos_i from the side of index eta_i into eta_t.
float fresnel_dielectric(float cos_i, float eta_i, float eta_t);

inline constexpr float kWaterIor = 1.333f;

class EnvironmentLight {
 public:
  // `under_water`: the camera is below a flat water surface, and the sky is
  // seen through it: squeezed into Snell's window (the cone of 48.6 degrees
  // about the zenith), its radiance times n^2 and the Fresnel transmittance,
  // with nothing outside the window.
  EnvironmentLight(const Sky& sky, const std::optional<EnvironmentMap>& map, bool under_water = false);

  Vec3f radiance(Vec3f dir) const { return !map_ && !under_water_ ? eval_sky(sky_, dir) : radiance_far(dir); }
  // The sky or map itself, as it is above the water.
  Vec3f radiance_above(Vec3f dir) const;
  // A direction toward the environment, with its solid-angle density.
  Vec3f sample(Vec2f u, float& pdf) const;
  float pdf(Vec3f dir) const;
  // Whether there is any light to sample at all (a black sky has none).
  bool emits() const { return emits_; }
  // Whether next-event estimation should sample it as a light: a map (it may
  // hold a small bright sun or window), or the sky squeezed into Snell's
  // window, whose rim is sharp. The procedural sky above water is a quadratic
  // in the elevation: a BSDF's own sampling finds it as well as the light
  // sampling would, so a path vertex spends no shadow ray on it.
  bool sampled_as_light() const { return emits_ && (map_ || under_water_); }
  // Whether its light is soft: no direction brighter than kSoftPeak times
  // the mean over the sphere (the procedural sky, seen through Snell's
  // window or not; an overcast map), unlike a map holding a sun, whose light
  // casts sharp shadows even on a matte surface.
  bool soft() const { return soft_; }
  static constexpr float kSoftPeak = 32;

 private:
  Sky sky_;
  std::shared_ptr<const Image> map_;
  float scale_ = 1, rotation_deg_ = 0;
  bool under_water_ = false;
  Distribution2D distribution_;
  bool emits_ = false, soft_ = false;
  // Under water without a map, the sky through Snell's window depends on the
  // elevation alone: kWindowSteps + 1 values over the cosine of the
  // refracted direction to the zenith, from the window's rim (0) to the
  // zenith (1), interpolated linearly. Over that cosine the Fresnel
  // transmittance is smooth up to the rim; over the direction's own it is not.
  static constexpr int kWindowSteps = 1024;
  std::vector<Vec3f> window_;

  Vec3f radiance_far(Vec3f dir) const;  // radiance() of a map, or through the water
};

}  // namespace finray::render
