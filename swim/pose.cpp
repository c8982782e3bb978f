#include "swim/pose.h"

#include "deform/distance.h"
#include "swim/school_swim.h"
#include "swim/track.h"

namespace finray::swim {

namespace {

// A replayed trajectory is one fish's track, swum as a school's fish swims its own.
constexpr SchoolSwimmer kTracked = {.track = 0, .scale = 1, .phase = 0};

bool replays_trajectory(const Rig& rig) { return rig.replay && rig.replay->control_points == 0; }

// The middle of a replayed body axis at `time`.
Vec3d replay_middle(const TrackReplay& replay, double time) {
  const std::vector<Vec3d> p = replay_axis(replay, time);
  return 0.5 * (p.front() + p.back());
}

}  // namespace

SwimState state_at(const Rig& rig, double frame) {
  if (replays_trajectory(rig))
    return school_state(rig, rig.replay->trajectory, kTracked, frame / rig.spec.swim.frame_rate);
  return swim_state(rig.spec.swim, rig.model.length, frame);
}

Vec3f follow_offset(const Rig& rig, const SwimState& state) {
  if (replays_trajectory(rig))
    return rig.replay->trajectory.at_time(0, state.time).position - rig.replay->trajectory.at_time(0, 0).position;
  if (rig.replay) return to_float(replay_middle(*rig.replay, state.time) - replay_middle(*rig.replay, 0));
  if (!rig.path) return {};
  const double middle = 0.5 * rig.model.length;
  return to_float(rig.path->position(state.distance - middle) - rig.path->position(-middle));
}

std::vector<Vec3d> moved_axis_points(const Rig& rig, std::size_t point, Vec3d offset, bool preserve, int steps) {
  const std::vector<Vec3d>& rest = rig.rest_axis.points;
  if (preserve)
    return deform::move_point_preserving_distances(rest, point, offset, steps < 0 ? rest.size() : std::size_t(steps));
  std::vector<Vec3d> points = rest;
  points[point] += offset;
  return points;
}

Vec3d spine_at(const Rig& rig, const FishPose& pose, double station) {
  const bool by_arc = rig.rest_samples.stations == deform::Stations::arc_length;
  return to_double(
      deform::eval_sampled(pose.samples, by_arc ? station : station / rig.rest_samples.last_station()).origin);
}

FishPose rest_pose(const Rig& rig) {
  FishPose pose;
  pose.axis = rig.rest_axis;
  pose.samples = rig.rest_samples;
  pose.positions = rig.model.mesh.positions;
  pose.normals = rig.model.mesh.normals;
  return pose;
}

void pose_into(const Rig& rig, const SwimState& state, FishPose& pose) {
  if (replays_trajectory(rig)) return pose_school_fish(rig, rig.replay->trajectory, kTracked, state.time, pose, true);
  if (rig.replay) return pose_into(rig, state, replay_axis(*rig.replay, state.time), pose);
  pose_on_path(rig, state, rig.path ? &*rig.path : nullptr, state.distance, pose);
}

void pose_on_path(const Rig& rig, const SwimState& state, const SwimPath* path, double front_distance, FishPose& pose) {
  pose_into(rig, state, axis_on_path(rig, state, path, front_distance), pose);
}

std::vector<Vec3d> axis_on_path(const Rig& rig, const SwimState& state, const SwimPath* path, double front_distance) {
  std::vector<Vec3d> points = deform::swim_axis_points(rig.rest_axis, rig.swim_rest, state.wave, state.phase,
                                                       rig.model.length, rig.walk, rig.recoil_mass);
  if (path) {
    const Vec3d front = rig.rest_axis.points.front();
    points =
        lay_on_path(*path, front_distance, points, front, rig.rest_axis.points.back() - front, rig.axis_options.up);
    // The path bends the control polygon: walk it back to its rest edges.
    if (rig.walk != deform::AxisWalk::none) points = deform::preserve_distances(rig.rest_axis.points, points, 0);
  }
  return points;
}

void pose_into(const Rig& rig, const SwimState& state, std::vector<Vec3d> points, FishPose& pose) {
  pose.axis = deform::remake_control_axis(rig.rest_axis, std::move(points), rig.axis_options);
  pose.samples = deform::sample_axis_like(rig.rest_samples, pose.axis);
  const Mesh& rest = rig.model.mesh;
  pose.positions.resize(rest.positions.size());
  pose.normals.resize(rest.normals.size());
  if (rig.fins.empty()) {
    deform::deform_mesh(rig.rest_samples, pose.samples, rig.binding, rest.positions, rest.normals, pose.positions,
                        pose.normals);
    return;
  }
  // Fins first, in rest space, on their own axes; then the body axis carries
  // them (docs/method.md §5): a fin's root, which its axis holds still, moves
  // exactly with the body, so the fin never separates from it.
  if (pose.finned_for != &rig) {
    pose.finned_positions = rest.positions;
    pose.finned_normals = rest.normals;
    pose.finned_binding = rig.binding;
    pose.finned_for = &rig;
  }
  std::vector<Vec3f> p, n;
  deform::Binding spread;
  for (const FinRig& fin : rig.fins) {
    const deform::SampledAxis moved = deform::sample_axis_like(fin.rest_samples, move_fin(fin, state));
    const deform::Binding* binding = &fin.binding;
    if (state.fins.spread != 1) {  // spread or folded: the fin's extent across its axis scaled
      spread = fin.binding;
      for (deform::BoundVertex& b : spread.vertices) b.u *= float(state.fins.spread);
      binding = &spread;
    }
    p.resize(fin.vertices.size());
    n.resize(fin.vertices.size());
    deform::deform_mesh(fin.rest_samples, moved, *binding, fin.rest_positions, fin.rest_normals, p, n, fin.weights);
    for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
      pose.finned_positions[fin.vertices[j]] = p[j];
      pose.finned_normals[fin.vertices[j]] = n[j];
    }
    deform::rebind_at_stations(rig.rest_samples, pose.finned_binding, fin.vertices, pose.finned_positions);
  }
  deform::deform_mesh(rig.rest_samples, pose.samples, pose.finned_binding, pose.finned_positions, pose.finned_normals,
                      pose.positions, pose.normals);
}

FishPose pose_at(const Rig& rig, const SwimState& state) {
  FishPose pose;
  pose_into(rig, state, pose);
  return pose;
}

FishPose pose_at(const Rig& rig, double frame) { return pose_at(rig, state_at(rig, frame)); }

FishPose pose_at_phase(const Rig& rig, double phase) { return pose_at(rig, steady_state(rig.spec.swim, phase)); }

}  // namespace finray::swim
