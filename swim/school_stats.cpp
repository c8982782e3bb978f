// What a school does at a step, measured (swim/school.h's SchoolStats):
// polarisation, milling, speed, spacing and the gaps between bodies.
#include "swim/school.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "swim/school_space.h"

namespace finray::swim {

using school_space::FishGrid;

SchoolStats school_stats(const SchoolSpec& spec, const SchoolTracks& tracks, std::size_t step) {
  const std::size_t n = spec.bodies.size();  // the school's own fish: any after them are not counted
  if (tracks.fish_count() < n) throw std::invalid_argument("school_stats: the tracks have fewer fish than the spec");
  const std::span<const SchoolFish> now = tracks.step_samples(step).first(n);
  SchoolStats s;
  Vec3d heading{}, centroid{};
  double longest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    heading += to_double(now[i].heading);
    centroid += to_double(now[i].position);
    s.mean_speed += now[i].speed;
    longest = std::max(longest, spec.bodies[i].length);
  }
  s.polarisation = length(heading) / double(n);
  s.centroid = centroid / double(n);
  s.mean_speed /= double(n);
  if (step > 0) {
    Vec3d before{};
    for (const SchoolFish& f : tracks.step_samples(step - 1).first(n)) before += to_double(f.position);
    s.group_speed = distance(s.centroid, before / double(n)) / tracks.step();
  }
  Vec3d momentum{};
  for (const SchoolFish& f : now) {
    const Vec3d r = to_double(f.position) - s.centroid;
    if (length(r) > 1e-9) momentum += cross(r / length(r), to_double(f.heading));
  }
  s.milling = length(momentum) / double(n);

  std::vector<Vec3d> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = to_double(now[i].position);
  // Cells of 1.5 of the longest body: two capsules that touch lie in the
  // same or neighbouring cells, and a fish's nearest neighbour usually too.
  constexpr double kStatsCell = 1.5;
  const FishGrid grid(x, kStatsCell * longest);
  s.nearest_min_bl = std::numeric_limits<double>::infinity();
  s.capsule_gap_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n && n > 1; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    Vec3d a0, a1;
    capsule_ends(now[i], spec.bodies[i], a0, a1);
    auto visit = [&](std::uint32_t j) {
      if (j == i) return;
      nearest = std::min(nearest, distance(x[i], x[j]));
      Vec3d b0, b1;
      capsule_ends(now[j], spec.bodies[j], b0, b1);
      s.capsule_gap_min =
          std::min(s.capsule_gap_min, segment_distance(a0, a1, b0, b1) - spec.bodies[i].radius - spec.bodies[j].radius);
    };
    grid.near(grid.cell_of(x[i]), 1, visit);
    if (!std::isfinite(nearest))  // alone in its neighbourhood: look at every fish
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nearest = std::min(nearest, distance(x[i], x[j]));
    s.nearest_mean_bl += nearest / spec.bodies[i].length;
    s.nearest_min_bl = std::min(s.nearest_min_bl, nearest / spec.bodies[i].length);
  }
  if (n > 1) s.nearest_mean_bl /= double(n);
  else s.nearest_min_bl = s.capsule_gap_min = 0;
  return s;
}

}  // namespace finray::swim
