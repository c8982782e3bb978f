// Control-point distance preservation (docs/method.md §3, thesis §3.2): after
// control points move, restore every control-polygon edge to its rest length
// so that the body does not stretch (Figs. 3.4-3.7).
#pragma once

#include <span>
#include <vector>

#include "core/vecmath.h"

namespace finray::deform {

// The thesis' algorithm for one moved point: P'_i = P_i + x, then walk toward
// the head (j = i-1 .. 0) and toward the tail (j = i+1 .. n-1), putting each
// P'_j on the ray from its already placed neighbour toward the old P_j, at the
// rest distance from that neighbour.
std::vector<Vec3d> move_point_preserving_distances(std::span<const Vec3d> rest, std::size_t i, Vec3d x);
// The same algorithm stopped after `steps` placements, for drawing its
// stages (Fig. 3.5): step 1 moves P_i, then each step places the next point
// of the walk toward the head, then of the walk toward the tail; points not
// yet placed are where they were. steps >= n gives the whole algorithm.
std::vector<Vec3d> move_point_preserving_distances(std::span<const Vec3d> rest, std::size_t i, Vec3d x,
                                                   std::size_t steps);

// The generalisation for a gait that moves every point each frame. `targets`
// are where the gait wants the points; the anchor point is placed exactly at
// its target, and the two walks go out from it as above, aiming each point at
// its target instead of at its old position. With targets equal to the rest
// points except target[i] = P_i + x and anchor i, this is exactly the thesis'
// algorithm. Every edge keeps its rest length (to rounding).
//
// Where a target coincides with the neighbour just placed there is no
// direction to aim at; the rest direction of that edge is used instead.
std::vector<Vec3d> preserve_distances(std::span<const Vec3d> rest, std::span<const Vec3d> targets, std::size_t anchor);

// Index of the point that moved furthest from rest to target (the first on a tie):
// the thesis' choice of where both walks start.
std::size_t most_moved_point(std::span<const Vec3d> rest, std::span<const Vec3d> targets);

}  // namespace finray::deform
