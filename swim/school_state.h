// The school's state between steps and the bodies' passes, for
// swim/school*.cpp alone: what the behaviour's step (school.cpp) and the
// passes that push capsules apart (school_bodies.cpp) both read.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/vecmath.h"
#include "swim/school.h"
#include "swim/school_space.h"

namespace finray::swim {

constexpr std::size_t kContacts = 24;  // each fish's neighbours whose capsules may touch, listed

// The school between steps: positions and headings (double while
// simulating), speeds, each fish's own cruising speed, and how far it swam.
struct SchoolState {
  std::vector<Vec3d> x, h;
  std::vector<double> v, cruise, swum;
};

// The obstacles where they are at a step, and which way each moves (zero when still).
struct ObstaclesNow {
  std::vector<Vec3d> at, way;
};

// v along its own direction, or `fallback` where v is too short to have one.
inline Vec3d unit_or(Vec3d v, Vec3d fallback) {
  const double l = length(v);
  return l > 1e-12 ? v / l : fallback;
}

// The ends of the axis of a body's capsule about its middle, along its
// heading: the capsule's round ends reach the snout and the tail.
inline void capsule_axis(Vec3d middle, Vec3d heading, const SchoolBody& b, Vec3d& snout, Vec3d& tail) {
  const double half = std::max(0.0, 0.5 * b.length - b.radius);
  snout = middle + heading * half, tail = middle - heading * half;
}

// Bodies apart: a few Jacobi passes push overlapping capsules (and capsules
// in an obstacle) apart, each fish looking only at the neighbours the
// behaviour listed (`contacts`, kContacts a fish, their counts in `count`;
// a fish with more looks in `grid` again). Passes go on until no fish is
// pushed by more than a small share of the mean length (school_bodies.cpp).
void separate_bodies(const SchoolSpec& spec, double mean_length, const ObstaclesNow& obstacles,
                     const school_space::FishGrid& grid, const std::vector<std::uint32_t>& contacts,
                     const std::vector<std::uint32_t>& count, SchoolState& s);

}  // namespace finray::swim
