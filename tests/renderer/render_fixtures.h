// Small analytic scenes for the renderer tests.
#pragma once

#include <cmath>

#include "core/mesh.h"

namespace finray::render::testing {

inline Mesh make_sphere(Vec3f centre, float radius, int rings, std::uint32_t material = 0) {
  Mesh m;
  const int segs = 2 * rings;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segs; ++j) {
      const float th = kPi * float(i) / float(rings), ph = 2 * kPi * float(j) / float(segs);
      const Vec3f n = {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      m.positions.push_back(centre + n * radius);
      m.normals.push_back(n);
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const auto v = std::uint32_t(i * (segs + 1) + j), w = v + std::uint32_t(segs + 1);
      m.indices.insert(m.indices.end(), {v, v + 1, w + 1, v, w + 1, w});
    }
  m.triangle_part.assign(m.indices.size() / 3, 0);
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
