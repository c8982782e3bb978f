// Control axes for the deform tests: straight, gently bent, strongly bent.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "deform/control_axis.h"

namespace finray::deform::testing {

struct NamedAxis {
  std::string name;
  std::vector<Vec3d> points;
};

// Five-point axes along x from -0.52 to 0.5, as the fish uses them.
inline std::vector<NamedAxis> test_axes() {
  std::vector<NamedAxis> axes;
  auto along = [](auto offset) {
    std::vector<Vec3d> p;
    const double g[5] = {0, 1.0 / 6, 0.5, 5.0 / 6, 1};
    for (double t : g) p.push_back(Vec3d{-0.52 + 1.02 * t, 0, 0} + offset(t));
    return p;
  };
  axes.push_back({"straight", along([](double) { return Vec3d{}; })});
  axes.push_back({"bent", along([](double t) { return Vec3d{0, 0.02 * t, 0.12 * t * t}; })});
  axes.push_back({"s-curve", along([](double t) { return Vec3d{0, 0.05 * std::sin(3 * t), 0.2 * std::sin(6 * t)}; })});
  return axes;
}

// Rotation by `angle` about the unit vector `k` (Rodrigues).
inline Vec3d rotate(Vec3d v, Vec3d k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

}  // namespace finray::deform::testing
