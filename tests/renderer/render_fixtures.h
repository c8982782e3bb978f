// Small analytic scenes for the renderer tests.
#pragma once

#include <cmath>

#include "core/mesh.h"
#include "renderer/scene.h"

namespace finray::render::testing {

inline Mesh make_sphere(Vec3f centre, float radius, int rings, std::uint32_t material = 0) {
  Mesh m = make_uv_sphere(centre, radius, rings, 0);
  m.parts = {{"sphere", material}};
  return m;
}

// Square in the plane y = height, facing +y, side 2 * half; u runs along +x
// and v along +z, from 0 to 1 across it.
inline Mesh make_floor(float height, float half, std::uint32_t material = 0) {
  Mesh m;
  m.positions = {{-half, height, -half}, {half, height, -half}, {half, height, half}, {-half, height, half}};
  m.normals.assign(4, {0, 1, 0});
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.triangle_part = {0, 0};
  m.parts = {{"floor", material}};
  return m;
}

// An orthographic camera at height y looking straight down at the origin,
// `span` metres of the world tall, its image's up along -z.
inline Camera looking_down(float span, float y = 3) {
  return {.position = {0, y, 0.001f},
          .look_at = {0, 0, 0},
          .up = {0, 0, -1},
          .projection = Projection::orthographic,
          .ortho_height = span};
}

}  // namespace finray::render::testing
