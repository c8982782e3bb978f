// The lights as the path loop samples them, worked out once per frame from
// the scene's (renderer/scene.h): the suns' cones with their caustics, the
// environment; what a ray that meets nothing receives from them.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "renderer/caustics.h"
#include "renderer/environment.h"
#include "renderer/scene.h"

namespace finray::render {

// A sun as the path loop samples it, worked out once per frame.
struct SunCone {
  Vec3f axis;                // unit direction toward the sun
  Vec3f tangent, bitangent;  // completing an orthonormal basis with the axis
  float cos_max;             // cosine of the sun's angular radius
  float solid_angle;         // steradians
  Vec3f irradiance;          // W/m^2 per channel
  std::optional<CausticPattern> caustics;
};

struct PreparedLights {
  std::vector<SunCone> suns;
  EnvironmentLight environment;
};
// `water`: the scene's medium; a camera under its surface sees the sky through it.
PreparedLights prepare_lights(const Lights& lights, const std::optional<Medium>& water);

// Uniform direction in the sun's cone.
inline Vec3f sample_cone(const SunCone& sun, Vec2f u) {
  const float cos_t = lerp(1.0f, sun.cos_max, u.x);
  const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
  const float phi = 2 * kPi * u.y;
  return normalize(sun.tangent * (sin_t * std::cos(phi)) + sun.bitangent * (sin_t * std::sin(phi)) + sun.axis * cos_t);
}

// Light arriving from a sun along a direction within its disc, at p.
inline Vec3f sun_radiance(const SunCone& sun, Vec3f p) {
  const float c = sun.caustics ? sun.caustics->at(p) : 1.0f;
  return sun.irradiance * (c / sun.solid_angle);
}

// Light by where it comes from.
struct LightParts {
  Vec3f lights;       // the suns and the emissive triangles
  Vec3f environment;  // the sky or its map
  Vec3f sum() const { return lights + environment; }
};

// What the environment and the suns' discs send along a ray from `origin`
// that meets nothing. Each light's share is multiplied by weight(light_pdf),
// its MIS weight given a function that returns the density with which light
// sampling would have found it; the environment's only when `sampled`, when
// next-event estimation samples it.
// `suns` false leaves the suns' discs out (their light along this ray was
// estimated another way).
template <class Weight>
LightParts escaped_light(const PreparedLights& lights, Vec3f origin, Vec3f dir, bool sampled, Weight weight,
                         bool suns = true) {
  const EnvironmentLight& env = lights.environment;
  LightParts out{{}, env.radiance(dir)};
  if (sampled) out.environment *= weight([&] { return env.pdf(dir); });
  if (suns)
    for (const SunCone& sun : lights.suns)
      if (dot(dir, sun.axis) >= sun.cos_max)
        out.lights += sun_radiance(sun, origin) * weight([&] { return 1 / sun.solid_angle; });
  return out;
}

}  // namespace finray::render
