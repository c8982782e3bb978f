#include "app/fish_rig.h"

#include <cmath>
#include <numbers>

#include "deform/body_wave.h"
#include "deform/distance.h"
#include "fish/tuna.h"

namespace finray::app {

FishRig make_fish_rig(const FishDesc& desc) {
  FishRig rig;
  rig.desc = desc;
  rig.model = fish::make_tuna({desc.length, desc.rings, desc.ring_vertices});

  // Place the fish in the world: turn by the heading about +y, then move.
  const float h = radians(desc.heading_deg), c = std::cos(h), s = std::sin(h);
  auto place = [&](Vec3f p) { return Vec3f{c * p.x + s * p.z, p.y, -s * p.x + c * p.z} + desc.position; };
  auto turn = [&](Vec3f n) { return Vec3f{c * n.x + s * n.z, n.y, -s * n.x + c * n.z}; };
  for (Vec3f& p : rig.model.mesh.positions) p = place(p);
  for (Vec3f& n : rig.model.mesh.normals) n = turn(n);
  rig.model.axis_start = place(rig.model.axis_start);
  rig.model.axis_end = place(rig.model.axis_end);

  // Collinear control points at the Greville abscissae: a straight axis with
  // uniform speed, so t is proportional to the distance from the snout.
  rig.axis_options.degree = desc.degree;
  rig.axis_options.up = to_double(rig.model.up);
  const auto basis = deform::make_bspline_basis(desc.control_points, desc.degree);
  std::vector<Vec3d> points;
  for (double g : deform::greville_abscissae(basis))
    points.push_back(lerp(to_double(rig.model.axis_start), to_double(rig.model.axis_end), g));
  rig.rest_axis = deform::make_control_axis(std::move(points), rig.axis_options);
  const bool by_length = desc.preserve_length == LengthPreservation::arc_length;
  rig.rest_samples = deform::sample_axis(
      rig.rest_axis, {.stations = by_length ? deform::Stations::arc_length : deform::Stations::parameter});
  rig.binding = deform::bind_to_axis(rig.rest_samples, rig.model.mesh.positions);
  return rig;
}

double swim_phase(const FishDesc& desc, int frame, double frame_rate) {
  double phase = 0;
  const double dt = 1.0 / frame_rate;
  for (int k = 0; k < frame; ++k) phase += 2 * std::numbers::pi * desc.wave.frequency * dt;
  return phase;
}

void pose_fish(const FishRig& rig, double phase, FishPose& pose) {
  std::vector<Vec3d> targets = deform::body_wave_targets(rig.rest_axis, rig.desc.wave, phase, rig.desc.length);
  if (rig.desc.preserve_length != LengthPreservation::none)
    targets = deform::preserve_distances(rig.rest_axis.points, targets, 0);
  pose.axis = deform::remake_control_axis(rig.rest_axis, std::move(targets), rig.axis_options);
  pose.samples = deform::sample_axis_like(rig.rest_samples, pose.axis);
  const Mesh& rest = rig.model.mesh;
  pose.positions.resize(rest.positions.size());
  pose.normals.resize(rest.normals.size());
  deform::deform_mesh(rig.rest_samples, pose.samples, rig.binding, rest.positions, rest.normals, pose.positions,
                      pose.normals);
}

FishPose pose_fish(const FishRig& rig, double phase) {
  FishPose pose;
  pose_fish(rig, phase, pose);
  return pose;
}

}  // namespace finray::app
