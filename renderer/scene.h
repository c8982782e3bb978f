// What the renderer draws: camera, materials, lights and settings. It knows
// nothing of fish; meshes come in through Renderer (renderer/renderer.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/material.h"
#include "core/vecmath.h"

namespace finray::render {

struct Camera {
  Vec3f position = {0, 0, 3};  // metres
  Vec3f look_at = {0, 0, 0};   // metres
  Vec3f up = {0, 1, 0};        // world direction that appears upward
  float fov_deg = 40;          // vertical field of view, degrees
};

// A distant disc light: the sun as seen under water.
struct Sun {
  Vec3f direction = {0.3f, 1, 0.2f};      // toward the sun (normalised on use)
  Vec3f irradiance = {3, 3, 3};           // W/m^2 per channel on a surface facing it
  float angular_diameter_deg = 0.53f;     // apparent size; sets shadow softness
};

// Radiance of every direction that escapes the scene: a vertical gradient
// from the bright water surface above to the deep below.
struct Sky {
  Vec3f zenith = {0.35f, 0.75f, 0.95f};   // straight up, W/(m^2 sr)
  Vec3f horizon = {0.06f, 0.28f, 0.42f};  // level
  Vec3f nadir = {0.01f, 0.05f, 0.09f};    // straight down
};

struct Lights {
  std::vector<Sun> suns;  // distant disc lights, sampled by next-event estimation
  Sky sky;                // radiance of escaping rays
};

struct RenderSettings {
  int width = 640;            // pixels
  int height = 360;           // pixels
  int spp = 16;               // camera paths per pixel
  int max_depth = 4;          // surface bounces per path
  std::uint64_t seed = 1;     // sampler seed; with the frame index it fixes every random number
};

// The quadratic in the direction's y through nadir (-1), horizon (0) and
// zenith (+1): smooth everywhere, so open water shows no horizon line.
inline Vec3f eval_sky(const Sky& sky, Vec3f dir) {
  const float y = clamp(dir.y, -1.0f, 1.0f);
  const Vec3f c = sky.horizon + (sky.zenith - sky.nadir) * (0.5f * y) +
                  ((sky.zenith + sky.nadir) * 0.5f - sky.horizon) * (y * y);
  return max(c, Vec3f{});
}

}  // namespace finray::render
