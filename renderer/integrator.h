// Unidirectional path tracing with next-event estimation of the suns.
#pragma once

#include <cstdint>

#include "renderer/sampler.h"
#include "renderer/world.h"

namespace finray::render {

// Radiance arriving along the ray from `origin` in unit direction `dir`.
// `rays` counts the rays traced (closest-hit and shadow).
Vec3f trace_radiance(const World& world, const Lights& lights, Vec3f origin, Vec3f dir, int max_depth,
                     Sampler& sampler, std::uint64_t& rays);

}  // namespace finray::render
