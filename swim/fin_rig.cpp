#include "swim/fin_rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace finray::swim {
namespace {

// Rodrigues: v turned by `angle` about the unit axis k.
Vec3d rotate(Vec3d v, Vec3d k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

// Fractions of the root-to-tip distance at which a paired fin axis' control
// points sit: three clustered at the root and held, two outside them; or
// evenly, the layout of Fig. 4.2 that deforms too little of the fin (Fig. 4.3).
// The thesis clusters the held points without giving stations: 0.06 and 0.12
// are our choice, the smallest that keep the root's first span straight on
// the species' fins, and 0.55 puts the bend near the fin's middle.
constexpr double kClusteredFinStations[5] = {0.0, 0.06, 0.12, 0.55, 1.0};
constexpr double kEvenFinStations[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
constexpr std::size_t kFixedFinPoints = 3;
constexpr int kRayFinPoints = 9;  // median and caudal fin axes: enough to carry one wave along the base
// The fin's own motion fades in over this fraction of its length from its
// roots (our choice: short enough that the fin moves as a whole, long
// enough that no triangle at the root folds).
constexpr double kRootFade = 0.1;
// Roots found without a mesh edge to the body: a paired fin's vertices
// within this fraction of its length from the axis start, a median fin's
// within this fraction of its half-width from its axis (our choice).
constexpr double kPairedRootReach = 1e-3, kMedianRootReach = 0.01;
// The caudal fin's flex across its span, x = 0 at the middle and 1 at the
// lobes' tips: the lobes bend most. The profile is our choice, uncited.
double caudal_flex_profile(double x) { return 0.3 + 0.7 * x * x; }

}  // namespace

FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, Vec3d long_axis, FinSpacing spacing) {
  FinRig fin;
  fin.axis = axis;
  fin.long_axis = normalize(long_axis);
  fin.vertices = axis.vertices;
  std::sort(fin.vertices.begin(), fin.vertices.end());
  if (fin.vertices.empty()) throw std::invalid_argument("fin \"" + axis.part + "\" has no vertices");
  for (std::uint32_t i : fin.vertices) {
    fin.rest_positions.push_back(mesh.positions[i]);
    fin.rest_normals.push_back(mesh.normals[i]);
  }
  std::vector<Vec3d> points;
  const bool paired = axis.kind == fish::FinKind::pectoral || axis.kind == fish::FinKind::pelvic;
  if (paired) {
    for (double s : spacing == FinSpacing::clustered ? kClusteredFinStations : kEvenFinStations)
      points.push_back(lerp(to_double(axis.root), to_double(axis.tip), s));
  } else {
    for (int k = 0; k < kRayFinPoints; ++k)
      points.push_back(lerp(to_double(axis.root), to_double(axis.tip), double(k) / (kRayFinPoints - 1)));
  }
  // The frame comes from V (docs/method.md §5): e2 is V's part across the axis.
  fin.rest_axis = deform::make_control_axis(std::move(points), {.up = to_double(axis.reference)});
  // On a straight axis the closest point is the projection (4.1); arc-length
  // stations make the station |AB| t.
  fin.rest_samples = deform::sample_axis(fin.rest_axis, {.stations = deform::Stations::arc_length, .samples = 256});
  fin.binding = deform::bind_to_axis(fin.rest_samples, fin.rest_positions);
  // Roots: where the fin joins the body (fit_fin_axis found them), else a
  // paired fin's vertices at its axis' start, a median or caudal fin's along
  // the axis itself.
  const double length = distance(axis.root, axis.tip);
  if (!axis.roots.empty()) {
    for (std::uint32_t i : axis.roots)
      if (const auto it = std::lower_bound(fin.vertices.begin(), fin.vertices.end(), i);
          it != fin.vertices.end() && *it == i)
        fin.roots.push_back(std::uint32_t(it - fin.vertices.begin()));
  } else {
    double reach = 0;
    for (const deform::BoundVertex& b : fin.binding.vertices) reach = std::max(reach, double(std::abs(b.u)));
    for (std::uint32_t j = 0; j < fin.binding.vertices.size(); ++j) {
      const deform::BoundVertex& b = fin.binding.vertices[j];
      if (paired ? b.station < kPairedRootReach * length : std::abs(b.u) < kMedianRootReach * reach)
        fin.roots.push_back(j);
    }
  }
  // The fin's own motion fades in from its roots over kRootFade of its length,
  // so the roots stay exactly where the body puts them.
  fin.weights.assign(fin.vertices.size(), 1.0f);
  for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
    double nearest = 1e300;
    for (std::uint32_t r : fin.roots)
      nearest = std::min(nearest, double(distance(fin.rest_positions[j], fin.rest_positions[r])));
    fin.weights[j] = float(smoothstep(0.0, kRootFade * length, nearest));
  }
  fin.lateral_sign = dot(fin.rest_axis.sub_axes[0].e3, cross(fin.long_axis, to_double(axis.hinge))) >= 0 ? 1.0 : -1.0;
  return fin;
}

deform::ControlAxis row_fin(const FinRig& fin, double angle) {
  std::vector<Vec3d> points = fin.rest_axis.points;
  const Vec3d k = normalize(to_double(fin.axis.hinge)), joint = to_double(fin.axis.root);
  for (std::size_t i = kFixedFinPoints; i < points.size(); ++i) points[i] = joint + rotate(points[i] - joint, k, angle);
  return deform::remake_control_axis(fin.rest_axis, std::move(points), {.up = to_double(fin.axis.reference)});
}

deform::ControlAxis move_fin(const FinRig& fin, const FinGait& g, double psi, double tail_phase) {
  const std::size_t n = fin.rest_axis.points.size();
  deform::AxisOptions options{.up = to_double(fin.axis.reference)};
  options.twist.assign(n, 0.0);
  std::vector<Vec3d> points = fin.rest_axis.points;
  const double side = fin.axis.side;
  switch (fin.axis.kind) {
    case fish::FinKind::pectoral: {
      // Rowing about the hinge, flapping about the body's long axis; backward
      // (the power stroke) is where the rowing angle grows, cos psi > 0.
      const double row = side * radians(g.row_deg) * std::sin(psi);
      const double flap = side * radians(g.flap_deg) * std::cos(psi);
      const Vec3d hinge = normalize(to_double(fin.axis.hinge)), joint = to_double(fin.axis.root);
      for (std::size_t i = kFixedFinPoints; i < n; ++i)
        points[i] = joint + rotate(rotate(points[i] - joint, fin.long_axis, flap), hinge, row);
      // Feathering: edge-on at mid-recovery, broadside at mid-power; a
      // negative amplitude swaps the strokes.
      const double f = radians(g.feather_deg);
      const double feather = std::abs(f) * 0.5 * (1 - (f >= 0 ? 1 : -1) * std::cos(psi));
      for (std::size_t i = kFixedFinPoints; i < n; ++i) options.twist[i] = side * feather;
      break;
    }
    case fish::FinKind::pelvic:
      break;  // pelvic fins hold still (they may still spread or fold)
    case fish::FinKind::dorsal:
    case fish::FinKind::anal:
      // A wave of ray angle running back along the base.
      for (std::size_t i = 0; i < n; ++i) {
        const double x = double(i) / double(n - 1);
        options.twist[i] =
            radians(g.median_wave_deg) * std::sin(2 * std::numbers::pi * x / std::max(g.median_wavelength, 1e-3) - psi);
      }
      break;
    case fish::FinKind::caudal:
      // The trailing edge lags the tail's lateral velocity, h ~ sin(tail_phase):
      // bent toward where the tail has come from, the lobes more than the middle.
      for (std::size_t i = 0; i < n; ++i) {
        const double x = 2 * std::abs(double(i) / double(n - 1) - 0.5);
        options.twist[i] =
            fin.lateral_sign * radians(g.caudal_flex_deg) * caudal_flex_profile(x) * std::cos(tail_phase);
      }
      break;
  }
  return deform::remake_control_axis(fin.rest_axis, std::move(points), options);
}

// What moves a fin of this kind in some gait of the shot (else it stays bound to the body alone).
bool fin_moves(const Swim& d, fish::FinKind kind) {
  auto moves = [kind](const FinGait& g) {
    if (g.spread != 1) return true;
    switch (kind) {
      case fish::FinKind::pectoral:
        return g.row_deg != 0 || g.flap_deg != 0 || g.feather_deg != 0;
      case fish::FinKind::pelvic:
        return false;
      case fish::FinKind::dorsal:
      case fish::FinKind::anal:
        return g.median_wave_deg != 0;
      case fish::FinKind::caudal:
        return g.caudal_flex_deg != 0;
    }
    return false;
  };
  if (moves(d.gait.fins)) return true;
  for (const GaitChange& c : d.changes)
    if (moves(c.gait.fins)) return true;
  return false;
}

deform::ControlAxis move_fin(const FinRig& fin, const SwimState& state) {
  // The tail's phase, for the caudal fin's lag: where the wave is at s = 1.
  const double tail_phase = state.phase - 2 * std::numbers::pi / std::max(state.wave.to.wavelength, 1e-3);
  return move_fin(fin, state.fins, state.fin_phase, tail_phase);
}

}  // namespace finray::swim
