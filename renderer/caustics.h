// The caustic pattern a wavy water surface casts: the sun refracted through a
// sum of travelling waves, its photons splatted into a periodic irradiance
// map at a focus depth. The map has mean 1; the sun's irradiance at a point
// is multiplied by it, looked up where the point projects up the sun's ray
// onto the surface. Above the focus depth the pattern fades toward uniform
// (it has not yet focused); below it, it is used as it is.
#pragma once

#include <vector>

#include "renderer/scene.h"

namespace finray::render {

class CausticPattern {
 public:
  // `toward_sun`: unit, under water; `time`: seconds (the waves travel).
  CausticPattern(const Caustics& caustics, Vec3f toward_sun, float time);
  // Irradiance factor at p (mean 1 over a horizontal plane).
  float at(Vec3f p) const;
  // The map itself, for tests: resolution x resolution texels over one period.
  const std::vector<float>& texels() const { return texels_; }
  int resolution() const { return kResolution; }

  static constexpr int kResolution = 192;

 private:
  Caustics c_;
  Vec3f axis_;
  float period_ = 1;
  std::vector<float> texels_;
};

}  // namespace finray::render
