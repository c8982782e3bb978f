// Small analytic scenes for the renderer tests.
#pragma once

#include <cmath>

#include "core/mesh.h"

namespace finray::render::testing {

inline Mesh make_sphere(Vec3f centre, float radius, int rings, std::uint32_t material = 0) {
  Mesh m = make_uv_sphere(centre, radius, rings, 0);
  m.parts = {{"sphere", material}};
  return m;
}

// Square in the plane y = height, facing +y, side 2 * half.
inline Mesh make_floor(float height, float half, std::uint32_t material = 0) {
  Mesh m;
  m.positions = {{-half, height, -half}, {half, height, -half}, {half, height, half}, {-half, height, half}};
  m.normals.assign(4, {0, 1, 0});
  m.indices = {0, 2, 1, 0, 3, 2};
  m.triangle_part = {0, 0};
  m.parts = {{"floor", material}};
  return m;
}

}  // namespace finray::render::testing
