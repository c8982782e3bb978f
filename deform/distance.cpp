#include "deform/distance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {

std::vector<Vec3d> preserve_distances(std::span<const Vec3d> rest, std::span<const Vec3d> targets, std::size_t anchor) {
  const std::size_t n = rest.size();
  if (targets.size() != n)
    throw std::invalid_argument("distance preservation: " + std::to_string(targets.size()) + " targets for " +
                                std::to_string(n) + " control points");
  if (anchor >= n)
    throw std::invalid_argument("distance preservation: anchor " + std::to_string(anchor) + " of " + std::to_string(n) +
                                " control points");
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
  return move_point_preserving_distances(rest, i, x, rest.size());
}

std::vector<Vec3d> move_point_preserving_distances(std::span<const Vec3d> rest, std::size_t i, Vec3d x,
                                                   std::size_t steps) {
  if (i >= rest.size())
    throw std::invalid_argument("distance preservation: point " + std::to_string(i) + " of " +
                                std::to_string(rest.size()));
  std::vector<Vec3d> targets(rest.begin(), rest.end());
  targets[i] += x;
  const std::vector<Vec3d> placed = preserve_distances(rest, targets, i);
  // Each placement depends only on those before it, so a stage of the walk
  // is the finished result where the walk has been and rest elsewhere.
  std::vector<Vec3d> out(rest.begin(), rest.end());
  std::vector<std::size_t> order = {i};
  for (std::size_t j = i; j-- > 0;) order.push_back(j);
  for (std::size_t j = i + 1; j < rest.size(); ++j) order.push_back(j);
  for (std::size_t k = 0; k < std::min(steps, order.size()); ++k) out[order[k]] = placed[order[k]];
  return out;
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
