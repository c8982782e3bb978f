// The path a travelling fish swims along: a centripetal Catmull-Rom curve
// through the scene's points (open or closed), measured by arc length, and
// the mapping that lays a straight-bodied swimming axis onto it so that the
// body bends into a turn.
#pragma once

#include <span>
#include <vector>

#include "core/vecmath.h"

namespace finray::swim {

class SwimPath {
 public:
  // At least 2 points, consecutive points apart (closed: the last not equal
  // to the first); throws std::invalid_argument otherwise.
  SwimPath(std::vector<Vec3d> points, bool closed);

  double length() const { return arc_.back(); }
  bool closed() const { return closed_; }
  // The point `distance` along the path from its start. An open path goes on
  // straight past its ends along its end tangents; a closed one wraps.
  Vec3d position(double distance) const;
  // The distance from the start to the curve's i-th point (it passes through them all).
  double point_distance(std::size_t i) const;
  // Unit tangent there, in the direction of travel (continuous in distance).
  Vec3d tangent(double distance) const;

 private:
  std::size_t segment(double& distance) const;  // index of the polyline segment, distance made local
  std::vector<Vec3d> samples_;                  // the curve, densely sampled
  std::vector<Vec3d> tangents_;                 // unit tangents at the samples
  std::vector<double> arc_;                     // arc length at each sample
  bool closed_ = false;
};

// Lays control points given about a straight rest axis onto the path: a point
// x along the rest axis behind the snout (rest_front, direction rest_dir) goes
// to the path point `front_distance - x` along it, and its offsets across the
// rest axis (along `up`, and sideways) turn with the path's tangent there.
std::vector<Vec3d> lay_on_path(const SwimPath& path, double front_distance, std::span<const Vec3d> points,
                               Vec3d rest_front, Vec3d rest_dir, Vec3d up);

}  // namespace finray::swim
