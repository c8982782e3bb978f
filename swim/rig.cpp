#include "swim/rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace finray::swim {
namespace {

// v turned about +y by the fish's heading.
Vec3f turn_by_heading(Vec3f v, float heading_deg) {
  const float h = radians(heading_deg), c = std::cos(h), s = std::sin(h);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// Each control point's share of the body's mass, for recoil: the rest
// cross-section's area (from the bound vertices' extents, in 64 slices)
// spread onto the control points' stations by hat functions.
std::vector<double> control_point_mass(const Rig& rig) {
  constexpr int kSlices = 64;
  std::vector<double> half_h(kSlices, 0), half_w(kSlices, 0);
  const double last = rig.rest_samples.last_station();
  for (const deform::BoundVertex& b : rig.binding.vertices) {
    const int k = std::clamp(int(b.station / last * kSlices), 0, kSlices - 1);
    half_h[k] = std::max(half_h[k], double(std::abs(b.u))), half_w[k] = std::max(half_w[k], double(std::abs(b.v)));
  }
  const std::vector<double>& s = rig.swim_rest.stations;
  std::vector<double> mass(s.size(), 0);
  for (int k = 0; k < kSlices; ++k) {
    const double x = (k + 0.5) / kSlices, area = half_h[k] * half_w[k];
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double lo = i > 0 ? s[i - 1] : s[i] - 1, hi = i + 1 < s.size() ? s[i + 1] : s[i] + 1;
      const double hat = x < s[i] ? (x - lo) / (s[i] - lo) : (hi - x) / (hi - s[i]);
      if (hat > 0) mass[i] += area * hat;
    }
  }
  return mass;
}

}  // namespace

Rig make_rig(fish::FishModel model, std::vector<fish::FinAxis> fin_axes, const RigSpec& spec) {
  Rig rig;
  rig.spec = spec;
  rig.model = std::move(model);
  rig.fin_axes = std::move(fin_axes);
  // Place the fish in the world: turn by the heading about +y, then move.
  // A fish on a path starts along it: its snout at the first point, heading along the path.
  Vec3f position = spec.position;
  float heading = spec.heading_deg;
  if (!spec.path.empty()) {
    const SwimPath& path = rig.path.emplace(spec.path, spec.path_closed);
    const Vec3d t = path.tangent(0);
    heading = float(std::atan2(t.z, -t.x) * 180 / std::numbers::pi);
    const Vec3f front = turn_by_heading(rig.model.axis_start, heading);
    position = to_float(path.position(0)) - front;
  }
  auto turn = [&](Vec3f v) { return turn_by_heading(v, heading); };
  auto place = [&](Vec3f p) { return turn(p) + position; };
  for (Vec3f& p : rig.model.mesh.positions) p = place(p);
  for (Vec3f& n : rig.model.mesh.normals) n = turn(n);
  for (std::vector<fish::FinAxis>* list : {&rig.fin_axes, &rig.model.fins})
    for (fish::FinAxis& fin : *list) {
      fin.root = place(fin.root), fin.tip = place(fin.tip);
      fin.reference = turn(fin.reference), fin.hinge = turn(fin.hinge);
    }
  rig.model.axis_start = place(rig.model.axis_start);
  rig.model.axis_end = place(rig.model.axis_end);

  // Collinear control points at the Greville abscissae: a straight axis with
  // uniform speed, so t is proportional to the distance from the snout.
  rig.axis_options.degree = spec.degree;
  rig.axis_options.up = to_double(rig.model.up);
  const auto basis = deform::make_bspline_basis(spec.control_points, spec.degree);
  std::vector<Vec3d> points;
  for (double g : deform::greville_abscissae(basis))
    points.push_back(lerp(to_double(rig.model.axis_start), to_double(rig.model.axis_end), g));
  rig.rest_axis = deform::make_control_axis(std::move(points), rig.axis_options);
  const bool by_length = spec.preserve_length == LengthPreservation::arc_length;
  rig.rest_samples = deform::sample_axis(
      rig.rest_axis, {.stations = by_length ? deform::Stations::arc_length : deform::Stations::parameter});
  rig.binding = deform::bind_to_axis(rig.rest_samples, rig.model.mesh.positions);
  rig.walk = spec.preserve_length == LengthPreservation::none            ? deform::AxisWalk::none
             : spec.preserve_length == LengthPreservation::control_edges ? deform::AxisWalk::thesis
                                                                         : deform::AxisWalk::reach_tail;
  // A body bound by arc length has its tail where the rest spine ends, however the deformed curve's length varies.
  rig.swim_rest = deform::measure_swim_rest(rig.rest_axis, by_length ? rig.rest_samples.last_station() : 0.0);
  if (spec.recoil) rig.recoil_mass = control_point_mass(rig);
  if (spec.swim.travel && !rig.path)  // straight ahead along the heading
    rig.path.emplace(std::vector<Vec3d>{rig.rest_axis.points.front(),
                                        rig.rest_axis.points.front() -
                                            normalize(to_double(rig.model.axis_end - rig.model.axis_start))},
                     false);
  const Vec3d long_axis = to_double(rig.model.axis_end - rig.model.axis_start);
  for (const fish::FinAxis& fin : rig.fin_axes)
    if (fin_moves(spec.swim, fin.kind))
      rig.fins.push_back(make_fin_rig(rig.model.mesh, fin, long_axis, spec.fin_spacing));
  return rig;
}

}  // namespace finray::swim
