// The bodies' passes (school_state.h's separate_bodies): each fish's push
// out of its neighbours' capsules, in float lanes, and the passes.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <span>

#include "core/lanes.h"
#include "swim/school_state.h"

namespace finray::swim {
namespace {

using namespace school_space;

constexpr int kMaxPasses = 8;  // of pushing capsules apart, a step
// The passes stop once no fish is pushed by more than this share of the mean length.
constexpr double kSettled = 2e-3;

// The push that moves the capsule of fish i out of fish j's: half the
// overlap along the line of their axes' closest points (zero when they do
// not touch, or their middles are further apart than half their lengths).
Vec3d pair_push(const SchoolSpec& spec, const SchoolState& s, std::size_t i, std::uint32_t j) {
  const double reach = 0.5 * (spec.bodies[i].length + spec.bodies[j].length);
  if (j == i || dot(s.x[i] - s.x[j], s.x[i] - s.x[j]) > reach * reach) return {};
  Vec3d a0, a1, b0, b1;
  capsule_axis(s.x[i], s.h[i], spec.bodies[i], a0, a1);
  capsule_axis(s.x[j], s.h[j], spec.bodies[j], b0, b1);
  double u, t;
  closest_parameters(a0, a1, b0, b1, u, t);
  const Vec3d pa = lerp(a0, a1, u), pb = lerp(b0, b1, t);
  const double d = distance(pa, pb), need = spec.bodies[i].radius + spec.bodies[j].radius;
  if (d >= need) return {};
  return unit_or(pa - pb, unit_or(s.x[i] - s.x[j], Vec3d{0, 1, 0})) * (0.5 * (need - d));
}

// The pushes of pair_push from the fish `near` (at most lanes::kWidth),
// summed in float lanes about fish i's snout. A lane that is not the general
// case (a neighbour whose axis is a point, or axes that meet) is pair_push's.
Vec3d pair_pushes(const SchoolSpec& spec, const SchoolState& s, std::size_t i, Vec3d a0, Vec3d a1,
                  std::span<const std::uint32_t> near) {
  using namespace lanes;
  // A neighbour whose middle is further than half the two lengths (and a
  // margin past the floats' rounding) cannot touch: its lane is left empty,
  // and with no lane left the push is nothing (a crowded fish's list is the
  // grid's, mostly out of reach).
  bool within[kWidth]{};
  double reach[kWidth]{};  // squared
  for (std::size_t l = 0; l < near.size(); ++l) {
    const double r = 0.5 * (spec.bodies[i].length + spec.bodies[near[l]].length);
    reach[l] = r * r;
    within[l] = near[l] != i && dot(s.x[i] - s.x[near[l]], s.x[i] - s.x[near[l]]) <= 1.01 * reach[l];
  }
  if (std::none_of(within, within + kWidth, [](bool w) { return w; })) return {};
  float b[3][kWidth]{}, e[3][kWidth]{}, mid[3][kWidth]{}, radius[kWidth]{}, reach2[kWidth], point[kWidth]{};
  for (std::size_t l = 0; l < kWidth; ++l) {
    reach2[l] = -1;  // an empty lane reaches nothing
    if (!within[l]) continue;
    const std::uint32_t j = near[l];
    Vec3d b0, b1;
    capsule_axis(s.x[j], s.h[j], spec.bodies[j], b0, b1);
    const Vec3f from = to_float(b0 - a0), along = to_float(b1 - b0), m = to_float(s.x[j] - s.x[i]);
    b[0][l] = from.x, b[1][l] = from.y, b[2][l] = from.z, e[0][l] = along.x, e[1][l] = along.y, e[2][l] = along.z;
    mid[0][l] = m.x, mid[1][l] = m.y, mid[2][l] = m.z, radius[l] = float(spec.bodies[j].radius);
    reach2[l] = float(reach[l]), point[l] = dot(b1 - b0, b1 - b0) <= 1e-18 ? 1.0f : 0.0f;
  }
  const Vec3f d1 = to_float(a1 - a0);
  const Floats bx = load(b[0]), by = load(b[1]), bz = load(b[2]), ex = load(e[0]), ey = load(e[1]), ez = load(e[2]);
  const Floats mx = load(mid[0]), my = load(mid[1]), mz = load(mid[2]);
  const Mask reached = mx * mx + my * my + mz * mz <= load(reach2);
  Floats u, t;
  closest_parameters(d1, {bx, by, bz}, {ex, ey, ez}, u, t);
  const Floats gx = d1.x * u - (bx + ex * t), gy = d1.y * u - (by + ey * t), gz = d1.z * u - (bz + ez * t);
  const Floats d = lanes::sqrt(gx * gx + gy * gy + gz * gz), need = float(spec.bodies[i].radius) + load(radius);
  const Mask hit = reached & (d < need);
  const Mask odd = reached & ((load(point) > 0.0f) | (hit & (d <= 1e-6f * need)));
  const Floats w = pick(hit & ~odd, 0.5f * (need - d) / lanes::max(d, splat(1e-30f)), Floats{});
  Vec3d p{sum(gx * w), sum(gy * w), sum(gz * w)};
  for_each_set(odd, [&](std::size_t l) { p += pair_push(spec, s, i, near[l]); });
  return p;
}

// The push that moves fish i's capsule out of its neighbours' `near` (and
// out of the obstacles): pair_push's from each neighbour, all of an
// obstacle's overlap from each obstacle.
Vec3d push_apart(const SchoolSpec& spec, const SchoolState& s, const ObstaclesNow& obstacles, std::size_t i,
                 std::span<const std::uint32_t> near) {
  Vec3d a0, a1, p{};
  capsule_axis(s.x[i], s.h[i], spec.bodies[i], a0, a1);
  if (dot(a1 - a0, a1 - a0) <= 1e-18) {  // a point of a fish: the general case's lanes do not apply
    for (const std::uint32_t j : near) p += pair_push(spec, s, i, j);
  } else {
    for (std::size_t c = 0; c < near.size(); c += lanes::kWidth)
      p += pair_pushes(spec, s, i, a0, a1, near.subspan(c, std::min(lanes::kWidth, near.size() - c)));
  }
  for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
    const Vec3d c = obstacles.at[o];
    double u, t;
    closest_parameters(a0, a1, c, c, u, t);
    const Vec3d pa = lerp(a0, a1, u);
    const double d = distance(pa, c), need = spec.obstacles[o].radius + spec.bodies[i].radius;
    if (d < need) p += unit_or(pa - c, Vec3d{0, 1, 0}) * (need - d);
  }
  return p;
}

}  // namespace

// Bodies apart: a few Jacobi passes push overlapping capsules (and capsules
// in an obstacle) apart, each fish looking only at the neighbours the
// behaviour listed (`contacts`, kContacts a fish, their counts in `count`).
// Passes go on until no fish is pushed by more than kSettled of the mean
// length (a fleeing school needs several), at most kMaxPasses. After the
// first pass only fish that moved, or have a neighbour that did, can be
// pushed again: the others' push was 0 and nothing around them changed
// (obstacles stand still between passes), so they are skipped.
void separate_bodies(const SchoolSpec& spec, double mean_length, const ObstaclesNow& obstacles, const FishGrid& grid,
                     const std::vector<std::uint32_t>& contacts, const std::vector<std::uint32_t>& count,
                     SchoolState& s) {
  const std::size_t n = spec.bodies.size();
  std::vector<Vec3d> push(n);
  std::vector<char> moved(n);  // by the last pass
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const std::uint32_t* mine = &contacts[i * kContacts];
      if (pass > 0 && count[i] <= kContacts && !moved[i] &&
          std::none_of(mine, mine + count[i], [&](std::uint32_t j) { return moved[j] != 0; })) {
        push[i] = {};
      } else if (count[i] <= kContacts) {
        push[i] = push_apart(spec, s, obstacles, i, {mine, count[i]});
      } else {  // crowded past the list: the grid again (its cells are far wider than a step)
        thread_local std::vector<std::uint32_t> around;
        around.clear();
        grid.near(grid.cell_of(s.x[i]), 1, [&](std::uint32_t j) { around.push_back(j); });
        push[i] = push_apart(spec, s, obstacles, i, around);
      }
    });
    double most = 0;
    for (std::size_t i = 0; i < n; ++i) {
      moved[i] = push[i].x != 0 || push[i].y != 0 || push[i].z != 0;
      s.x[i] += push[i], most = std::max(most, length(push[i]));
    }
    if (most < kSettled * mean_length) break;
  }
}

}  // namespace finray::swim
