// What the renderer draws: camera, materials, lights, water and settings. It
// knows nothing of fish; meshes come in through Renderer (renderer/renderer.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/material.h"
#include "core/mesh.h"
#include "core/vecmath.h"
#include "renderer/image.h"

namespace finray::render {

enum class Projection { perspective, orthographic };

struct Camera {
  Vec3f position = {0, 0, 3};  // metres
  Vec3f look_at = {0, 0, 0};   // metres
  Vec3f up = {0, 1, 0};        // world direction that appears upward
  float fov_deg = 40;          // vertical field of view, degrees (perspective)
  Projection projection = Projection::perspective;
  float ortho_height = 1;     // metres the image spans vertically (orthographic)
  float aperture_radius = 0;  // lens radius, metres; 0 is a pinhole (perspective)
  float focus_distance = 0;   // metres along the view axis in focus; 0: the distance to look_at
  // How far the camera moves while the shutter is open (a camera that follows
  // a fish); rays at shutter time s in [0, 1] start from position + s * this.
  Vec3f shutter_travel = {};
};

// A projected caustic pattern at the sun: the light a wavy water surface
// focuses onto everything below it, computed by refracting the sun through a
// sum of travelling waves (renderer/caustics.h).
struct Caustics {
  float surface_height = 2;   // y of the mean water surface, metres
  float wave_height = 0.02f;  // metres, root-mean-square of the surface waves
  float wavelength = 0.6f;    // metres, of the longest wave; the pattern repeats every 2 of them
  float focus_depth = 1.5f;   // metres below the surface where the pattern is computed
  float strength = 1;         // 0: uniform light, 1: the full pattern
};

// A distant disc light: the sun as seen under water.
struct Sun {
  Vec3f direction = {0.3f, 1, 0.2f};   // toward the sun (normalised on use)
  Vec3f irradiance = {3, 3, 3};        // W/m^2 per channel on a surface facing it
  float angular_diameter_deg = 0.53f;  // apparent size; sets shadow softness
  std::optional<Caustics> caustics;    // when set, the light arrives through a wavy surface
};

// Radiance of every direction that escapes the scene: a vertical gradient
// from the bright water surface above to the deep below.
struct Sky {
  Vec3f zenith = {0.35f, 0.75f, 0.95f};   // straight up, W/(m^2 sr)
  Vec3f horizon = {0.06f, 0.28f, 0.42f};  // level
  Vec3f nadir = {0.01f, 0.05f, 0.09f};    // straight down
};

// A latitude-longitude radiance map in place of the sky. Column u covers the
// azimuth (the image centre looks along -z, u increasing toward +x), row v the
// angle from the zenith (+y) at the top to the nadir at the bottom.
struct EnvironmentMap {
  std::shared_ptr<const Image> radiance;  // linear, W/(m^2 sr)
  float scale = 1;                        // multiplies every texel
  float rotation_deg = 0;                 // turns the map about +y
};

struct Lights {
  std::vector<Sun> suns;                      // distant disc lights
  Sky sky;                                    // radiance of escaping rays...
  std::optional<EnvironmentMap> environment;  // ...unless a map replaces it
  float time = 0;                             // seconds into the shot: animates the caustics
};

// A homogeneous participating medium: water. It fills `region` (all space by
// default); the suns and the sky shine in through its top, y = region.hi.y,
// so their light is attenuated by the water above a point.
struct Medium {
  Vec3f absorption = {};    // sigma_a per channel, 1/m
  Vec3f scattering = {};    // sigma_s per channel, 1/m
  float anisotropy = 0.9f;  // Henyey-Greenstein g in (-1, 1); ocean particles scatter forward
  Bounds3f region = {{-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                      -std::numeric_limits<float>::infinity()},
                     {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                      std::numeric_limits<float>::infinity()}};
};

// How the path tracer estimates direct light. Multiple importance sampling is
// the product; the other two exist so tests can show all three agree.
enum class LightSampling { mis, lights_only, bsdf_only };

enum class PixelFilter { box, gaussian };

// Adaptive sampling (as Cycles' is): a pixel stops taking samples once the
// standard error of its mean, estimated from its samples, is below
// noise_threshold times its value, or times `floor` where it is darker than
// that (the eye judges noise in the dark absolutely, not relatively).
// The variance of the mean of n samples summing to `sum`, their squares to
// `sum2`: the sample variance s^2 over n (an upper bound for stratified
// samples); zero for fewer than two.
inline Vec3f variance_of_mean(Vec3f sum, Vec3f sum2, int n) {
  if (n < 2) return {};
  const float fn = float(n);
  const Vec3f mean = sum / fn;
  return max((sum2 - mean * mean * fn) / (fn - 1), Vec3f{}) / fn;
}

struct AdaptiveSampling {
  float noise_threshold = 0;  // 0: off, every pixel takes spp samples
  // Taken by every pixel before it may stop: the noise estimate of fewer
  // samples stops pixels early and dark.
  int min_spp = 32;
  float floor = 0.02f;  // radiance, W/(m^2 sr)

  // Whether n samples summing to `sum`, their squares to `sum2`, are enough.
  bool converged(Vec3f sum, Vec3f sum2, int n) const {
    if (n < 2) return false;
    const Vec3f v = variance_of_mean(sum, sum2, n), mean = sum / float(n);
    const float error = std::sqrt((v.x + v.y + v.z) / 3);
    return error <= noise_threshold * std::max((mean.x + mean.y + mean.z) / 3, floor);
  }
};

struct RenderSettings {
  int width = 640;         // pixels
  int height = 360;        // pixels
  int spp = 16;            // camera paths per pixel
  int max_depth = 4;       // scattering events (surface or medium) per path
  std::uint64_t seed = 1;  // sampler seed; with the frame index it fixes every random number
  LightSampling light_sampling = LightSampling::mis;
  PixelFilter filter = PixelFilter::gaussian;  // gaussian: standard deviation 0.5 pixel
  // When > 0, a camera path's light from two or more scattering events is
  // scaled down so that no channel exceeds this (Cycles' "clamp indirect"):
  // it trades a little energy for far fewer fireflies. 0: unbiased.
  float clamp_indirect = 0;
  // `spp` is then the most samples a pixel takes.
  AdaptiveSampling adaptive;
};

// The quadratic in the direction's y through nadir (-1), horizon (0) and
// zenith (+1): smooth everywhere, so open water shows no horizon line.
inline Vec3f eval_sky(const Sky& sky, Vec3f dir) {
  const float y = clamp(dir.y, -1.0f, 1.0f);
  const Vec3f c =
      sky.horizon + (sky.zenith - sky.nadir) * (0.5f * y) + ((sky.zenith + sky.nadir) * 0.5f - sky.horizon) * (y * y);
  return max(c, Vec3f{});
}

}  // namespace finray::render
