// The rig posed: the swimming fish's mesh at a frame of the shot.
#pragma once

#include <vector>

#include "deform/bind.h"
#include "deform/control_axis.h"
#include "deform/sampled_axis.h"
#include "swim/gait.h"
#include "swim/rig.h"

namespace finray::swim {

struct FishPose {
  deform::ControlAxis axis;      // the moved body axis
  deform::SampledAxis samples;   // and sampled at the rest stations
  std::vector<Vec3f> positions;  // deformed mesh
  std::vector<Vec3f> normals;
  // With moving fins: the rest mesh with the fins deformed in place, and the
  // body binding re-expressed for them (kept between frames: only the fin
  // vertices change).
  std::vector<Vec3f> finned_positions, finned_normals;
  deform::Binding finned_binding;
  const Rig* finned_for = nullptr;  // the rig they belong to (a pose reused for another starts them again)
};

// The swim's state at `frame` (fractional: a shutter time between frames).
SwimState state_at(const Rig& rig, double frame);

// The fish at `frame`: fins first, in rest space, on their own axes; then the
// body wave moves the control points and distance preservation restores
// every control-polygon edge, walking from the head; a travelling fish's
// axis is then laid along its path.
FishPose pose_at(const Rig& rig, double frame);
FishPose pose_at(const Rig& rig, const SwimState& state);
// The steady gait at a phase (steady_state): a cycle of the swim, whatever
// its changes.
FishPose pose_at_phase(const Rig& rig, double phase);
// The undeformed fish: its rest axis and mesh.
FishPose rest_pose(const Rig& rig);

// pose_at into the storage of `pose` (a render loop poses into the same one
// every frame, without allocating).
void pose_into(const Rig& rig, const SwimState& state, FishPose& pose);
// The same with the axis laid on `path` (none: not laid), its front
// `front_distance` along it: a fish whose path is not its rig's (a school's).
void pose_on_path(const Rig& rig, const SwimState& state, const SwimPath* path, double front_distance, FishPose& pose);
// The body axis' control points pose_on_path poses with.
std::vector<Vec3d> axis_on_path(const Rig& rig, const SwimState& state, const SwimPath* path, double front_distance);
// The same with the body axis' control points given (a figure's hand-moved
// axis, in world space), the fins as `state` moves them.
void pose_into(const Rig& rig, const SwimState& state, std::vector<Vec3d> axis_points, FishPose& pose);

// The rest axis' control points with point `point` moved by `offset` (world,
// metres), as the thesis moves one by hand (Figs. 3.4, 3.5); with `preserve`,
// the distance preservation walk after it, stopped after `steps` placements
// (negative: all). For pose_into.
std::vector<Vec3d> moved_axis_points(const Rig& rig, std::size_t point, Vec3d offset, bool preserve, int steps);

// The posed spine at the point `station` metres along the rest axis from its
// start (a rig bound by parameter is read at the matching parameter).
Vec3d spine_at(const Rig& rig, const FishPose& pose, double station);

// The displacement of the fish's middle from where it was at the first
// frame (what a following camera moves by).
Vec3f follow_offset(const Rig& rig, const SwimState& state);

}  // namespace finray::swim
