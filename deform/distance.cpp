#include "deform/distance.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {

std::vector<Vec3d> preserve_distances(std::span<const Vec3d> rest, std::span<const Vec3d> targets,
                                      std::size_t anchor) {
  const std::size_t n = rest.size();
  if (targets.size() != n)
    throw std::invalid_argument("distance preservation: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(n) + " control points");
  if (anchor >= n)
    throw std::invalid_argument("distance preservation: anchor " + std::to_string(anchor) + " of " +
                                std::to_string(n) + " control points");
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3d& t = targets[j];
    const Vec3d& r = rest[j];
    if (!std::isfinite(t.x + t.y + t.z) || !std::isfinite(r.x + r.y + r.z))
      throw std::invalid_argument("distance preservation: control point " + std::to_string(j) + " is not finite");
  }
  std::vector<Vec3d> out(targets.begin(), targets.end());
  // Places out[j] at the rest distance |rest[j] - rest[k]| from the already placed out[k].
  auto place = [&](std::size_t j, std::size_t k) {
    const double len = distance(rest[j], rest[k]);
    Vec3d dir = normalize(targets[j] - out[k]);
    if (length(dir) == 0) dir = normalize(rest[j] - rest[k]);
    out[j] = out[k] + dir * len;
  };
  for (std::size_t j = anchor; j-- > 0;) place(j, j + 1);
  for (std::size_t j = anchor + 1; j < n; ++j) place(j, j - 1);
  return out;
}

std::vector<Vec3d> move_point_preserving_distances(std::span<const Vec3d> rest, std::size_t i, Vec3d x) {
  if (i >= rest.size())
    throw std::invalid_argument("distance preservation: point " + std::to_string(i) + " of " +
                                std::to_string(rest.size()));
  std::vector<Vec3d> targets(rest.begin(), rest.end());
  targets[i] += x;
  return preserve_distances(rest, targets, i);
}

std::size_t most_moved_point(std::span<const Vec3d> rest, std::span<const Vec3d> targets) {
  std::size_t best = 0;
  double best_d = -1;
  for (std::size_t i = 0; i < rest.size() && i < targets.size(); ++i) {
    const double d = distance(rest[i], targets[i]);
    if (d > best_d) best_d = d, best = i;
  }
  return best;
}

}  // namespace finray::deform
