// Unidirectional path tracing with next-event estimation of the suns.
#pragma once

#include <cstdint>

#include "renderer/sampler.h"
#include "renderer/world.h"

namespace finray::render {

// A sun as the path loop samples it, worked out once per frame.
struct SunCone {
  Vec3f axis;        // unit direction toward the sun
  float cos_max;     // cosine of the sun's angular radius
  Vec3f irradiance;  // W/m^2 per channel
};

struct PreparedLights {
  std::vector<SunCone> suns;
  Sky sky;
};
PreparedLights prepare_lights(const Lights& lights);

// Radiance arriving along the ray from `origin` in unit direction `dir`.
// `rays` counts the rays traced (closest-hit and shadow).
Vec3f trace_radiance(const World& world, const PreparedLights& lights, Vec3f origin, Vec3f dir, int max_depth,
                     Sampler& sampler, std::uint64_t& rays);

}  // namespace finray::render
