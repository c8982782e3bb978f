// Unidirectional path tracing through surfaces and a homogeneous medium, with
// next-event estimation of the suns and the environment combined with BSDF
// and phase-function sampling by multiple importance sampling (Veach 1997,
// the power heuristic with beta = 2), and Russian roulette.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "renderer/lights.h"
#include "renderer/sampler.h"
#include "renderer/world.h"

namespace finray::render {

struct Ray {
  Vec3f origin;
  Vec3f dir;       // unit
  float time = 0;  // in the shutter interval, [0, 1]
  // The ray's footprint as a cone (Akenine-Möller et al. 2019, "Texture Level
  // of Detail Strategies for Real-Time Ray Tracing"): its width at the
  // origin, metres, and how fast it widens, radians. It picks texture mip levels.
  float cone_width = 0;
  float cone_spread = 0;
};

// What a camera ray's first surface shows, for the image's extra layers.
struct FirstSurface {
  bool hit = false;
  float distance = 0;      // along the ray, metres
  Vec3f albedo;            // base colour times vertex colour
  Vec3f normal;            // unit shading normal, world space, facing the ray
  std::uint32_t part = 0;  // scene-wide part id (World::first_part)
  // The share of the brightest sun's irradiance the surface receives,
  // unshadowed: the cosine to its shading normal, times the caustic pattern
  // and the water's transmittance up toward the sun (their luminance).
  float sun = 0;
};

// A ray's closest hit found beforehand (a camera ray traced in a batch).
struct KnownHit {
  const Hit* hit = nullptr;  // null: the ray meets nothing
};

// The path tracer itself: trace_radiance's long way.
Vec3f trace_path(const World& world, const PreparedLights& lights, const Ray& ray, const RenderSettings& settings,
                 Sampler& sampler, std::uint64_t& rays, FirstSurface* first, const KnownHit* known, Vec3f* smooth);

// Radiance arriving along the ray. `rays` counts the rays traced (closest-hit
// and shadow); `first`, when given, receives the first surface the ray meets;
// `known`, when given, is the ray's own closest hit, not traced again (nor
// counted); `smooth`, when given, receives the part of the radiance that
// varies smoothly across the picture, for the denoiser (LightSplit): what
// passed two or more scattering vertices (after RenderSettings::
// clamp_indirect), and the environment's light after one vertex, through
// the lobes that blur it (the water's phase function; a surface's lobes but
// its near-mirror ones, BsdfValue::sharp), where the environment holds no
// concentrated light (EnvironmentLight::soft). A
// ray known to meet nothing, through no water (most camera rays of a fish in
// open water), takes the short way: no path, no MIS weights.
inline Vec3f trace_radiance(const World& world, const PreparedLights& lights, const Ray& ray,
                            const RenderSettings& settings, Sampler& sampler, std::uint64_t& rays,
                            FirstSurface* first = nullptr, const KnownHit* known = nullptr, Vec3f* smooth = nullptr) {
  if (known && !known->hit && !world.medium) {
    if (smooth) *smooth = {};
    return escaped_light(lights, ray.origin, ray.dir, false, [](auto) { return 1.0f; }).sum();
  }
  return trace_path(world, lights, ray, settings, sampler, rays, first, known, smooth);
}

}  // namespace finray::render
