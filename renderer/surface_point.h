// Where a ray hit, ready for shading: the point, its normals (the shading
// normal bent by a normal map or a pattern's slopes), the material's inputs
// there (textures sampled over the ray cone's footprint, the pattern
// evaluated) and its emission. What the path tracer shades (integrator.cpp).
#pragma once

#include <cstdint>

#include "renderer/bsdf.h"
#include "renderer/integrator.h"
#include "renderer/world.h"

namespace finray::render {

// Where the ray hit, ready for shading.
struct SurfacePoint {
  Vec3f p;   // position
  Vec3f ng;  // unit geometric normal, facing the incoming ray
  Vec3f ns;  // unit shading normal, on the same side as ng
  // The interpolated vertex colour times the base colour texture and the
  // pattern; the multipliers of textures and patterns; the side arrived from.
  SurfaceInputs in;
  Vec3f emission;  // emitted radiance (the material's, times its texture)
  const Material* material = nullptr;
  std::uint32_t part = 0;  // scene-wide part id
};

// The surface point where `ray` met `hit`; `footprint` is the ray cone's
// width there, metres (it picks the textures' mip levels).
SurfacePoint make_surface_point(const World& world, const Ray& ray, const Hit& hit, float footprint);

}  // namespace finray::render
