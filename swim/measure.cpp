#include "swim/measure.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace finray::swim {

std::vector<std::pair<std::uint32_t, std::uint32_t>> unique_edges(const Mesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.indices[t + std::size_t(k)], b = mesh.indices[t + std::size_t((k + 1) % 3)];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

double spine_length(const deform::SampledAxis& axis, double from, double to) {
  constexpr int kChords = 1024;
  double length = 0;
  Vec3d prev = to_double(deform::eval_sampled(axis, from).origin);
  for (int k = 1; k <= kChords; ++k) {
    const Vec3d p = to_double(deform::eval_sampled(axis, lerp(from, to, double(k) / kChords)).origin);
    length += distance(p, prev);
    prev = p;
  }
  return length;
}

PoseStats measure_pose(const Rig& rig, const FishPose& pose,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  PoseStats s;
  const deform::Binding& b = rig.binding;
  s.rest_body_length = spine_length(rig.rest_samples, b.station_min, b.station_max);
  s.body_length = spine_length(pose.samples, b.station_min, b.station_max);

  const std::vector<Vec3f>& rest = rig.model.mesh.positions;
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [i, j] : edges) {
    const double l0 = distance(rest[i], rest[j]);
    if (!(l0 > 0)) continue;  // degenerate edges (fin tips) have no stretch to speak of
    const double r = distance(pose.positions[i], pose.positions[j]) / l0 - 1;
    sum += r * r;
    ++n;
  }
  s.edge_stretch_rms = n ? std::sqrt(sum / double(n)) : 0;

  const auto& p0 = rig.rest_axis.points;
  const auto& p1 = pose.axis.points;
  for (std::size_t j = 0; j + 1 < p0.size(); ++j)
    s.control_edge_error_max =
        std::max(s.control_edge_error_max, std::abs(distance(p1[j], p1[j + 1]) / distance(p0[j], p0[j + 1]) - 1));

  // Offsets of the spine's ends across the body, in the wave's plane, as the rest frames there see them.
  auto offset = [&](double station) {
    const deform::AxisSample r = deform::eval_sampled(rig.rest_samples, station);
    const Vec3f across = rig.spec.swim.gait.wave.plane == deform::WavePlane::lateral ? r.e3 : r.e2;
    return dot(deform::eval_sampled(pose.samples, station).origin - r.origin, across) / rig.model.length;
  };
  s.head_offset = offset(b.station_min);
  s.tail_offset = offset(b.station_max);

  s.excluded_vertices = b.policy == deform::OutsidePolicy::exclude ? b.outside.size() : 0;
  s.bound_vertices = b.vertices.size() - s.excluded_vertices;
  return s;
}

FinStats measure_fins(const Rig& rig, const FishPose& pose, const FishPose& still) {
  FinStats s;
  std::size_t moved = 0, total = 0;
  for (const FinRig& fin : rig.fins) {
    const double length = distance(fin.axis.root, fin.axis.tip);
    for (std::uint32_t j : fin.roots)
      s.fin_root_max_displacement =
          std::max(s.fin_root_max_displacement,
                   double(distance(pose.positions[fin.vertices[j]], still.positions[fin.vertices[j]])));
    for (std::uint32_t i : fin.vertices) {
      moved += distance(pose.positions[i], still.positions[i]) > 0.01 * length;
      ++total;
    }
  }
  s.fin_deformed_fraction = total ? double(moved) / double(total) : 0;
  return s;
}

GaitStats measure_gait(const Rig& rig, const SwimState& state) {
  constexpr int kPhases = 32, kStations = 64;
  const deform::Binding& b = rig.binding;
  const bool lateral = rig.spec.swim.gait.wave.plane == deform::WavePlane::lateral;
  std::vector<deform::AxisSample> rest(kStations);
  std::vector<double> station(kStations),
      x(kStations);  // x: body lengths from the snout's station, along the rest spine
  std::vector<double> lo(kStations, 1e300), hi(kStations, -1e300), re(kStations, 0), im(kStations, 0);
  for (int j = 0; j < kStations; ++j) {
    station[std::size_t(j)] = lerp(b.station_min, b.station_max, double(j) / (kStations - 1));
    rest[std::size_t(j)] = deform::eval_sampled(rig.rest_samples, station[std::size_t(j)]);
    x[std::size_t(j)] = distance(rest[std::size_t(j)].origin, rest[0].origin) / rig.model.length;
  }
  for (int k = 0; k < kPhases; ++k) {
    const double step = 2 * std::numbers::pi * k / kPhases;
    const deform::ControlAxis axis = deform::remake_control_axis(
        rig.rest_axis,
        deform::swim_axis_points(rig.rest_axis, rig.swim_rest, state.wave, state.phase + step, rig.model.length,
                                 rig.walk, rig.recoil_mass),
        rig.axis_options);
    const deform::SampledAxis samples = deform::sample_axis_like(rig.rest_samples, axis);
    for (int j = 0; j < kStations; ++j) {
      const deform::AxisSample& r = rest[std::size_t(j)];
      const double h =
          dot(deform::eval_sampled(samples, station[std::size_t(j)]).origin - r.origin, lateral ? r.e3 : r.e2) /
          rig.model.length;
      lo[std::size_t(j)] = std::min(lo[std::size_t(j)], h), hi[std::size_t(j)] = std::max(hi[std::size_t(j)], h);
      re[std::size_t(j)] += h * std::cos(step), im[std::size_t(j)] += h * std::sin(step);
    }
  }
  GaitStats g;
  g.tail_beat_hz = state.frequency;
  g.head_amplitude = 0.5 * (hi.front() - lo.front());
  g.tail_amplitude = 0.5 * (hi.back() - lo.back());
  for (std::size_t q = 0; q < g.amplitude_profile.size(); ++q) {
    const std::size_t j = q * (kStations - 1) / (g.amplitude_profile.size() - 1);
    g.amplitude_profile[q] = 0.5 * (hi[j] - lo[j]);
  }
  // Wavelength: the slope of the beat's phase along the body, fitted where the
  // body moves (amplitude at least a fifth of the largest), weighted by amplitude.
  double amax = 0;
  for (int j = 0; j < kStations; ++j) amax = std::max(amax, std::hypot(re[std::size_t(j)], im[std::size_t(j)]));
  if (amax > 1e-6 * kPhases) {
    // Unwrapped along the whole body (phase steps between stations are small), fitted where it moves.
    double unwrapped = 0, prev = 0, sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    bool first = true;
    for (int j = 0; j < kStations; ++j) {
      const double a = std::hypot(re[std::size_t(j)], im[std::size_t(j)]);
      if (a < 1e-9 * amax) continue;
      const double phi = std::atan2(im[std::size_t(j)], re[std::size_t(j)]);
      unwrapped = first ? phi : unwrapped + std::remainder(phi - prev, 2 * std::numbers::pi);
      prev = phi, first = false;
      if (a < 0.2 * amax) continue;
      const double xj = x[std::size_t(j)];
      sw += a, sx += a * xj, sy += a * unwrapped, sxx += a * xj * xj, sxy += a * xj * unwrapped;
    }
    const double den = sw * sxx - sx * sx;
    // No wave to measure where only the tail beats (the gait's envelope three
    // quarters back under a tenth of the tail's): the body pivots.
    const BodyWave& wave = rig.spec.swim.gait.wave;
    const bool tail_only = deform::wave_envelope(wave, 0.75) < 0.1 * deform::wave_envelope(wave, 1.0);
    if (den > 0 && !tail_only) {
      const double slope = (sw * sxy - sx * sy) / den;
      if (std::abs(slope) > 1e-9) g.wavelength = 2 * std::numbers::pi / std::abs(slope);
    }
  }
  if (state.speed > 0 && g.tail_amplitude > 0) g.strouhal = g.tail_beat_hz * 2 * g.tail_amplitude / state.speed;
  return g;
}

std::optional<WaveMismatch> wave_not_carried(const Rig& rig) {
  const double asked = rig.spec.swim.gait.wave.wavelength;
  auto measured = [](const Rig& r) { return measure_gait(r, steady_state(r.spec.swim, 0)).wavelength; };
  auto carries = [&](double m) { return m > 0 && std::abs(m / asked - 1) <= kWavelengthTolerance; };
  const double m = measured(rig);
  if (!(m > 0) || carries(m)) return std::nullopt;  // 0: a body that does not move
  WaveMismatch out{asked, m, rig.spec.control_points, 0};
  // The same body in place on axes of more control points (the model is
  // already placed: no further placement, path or fins).
  RigSpec spec = rig.spec;
  spec.position = {}, spec.heading_deg = 0, spec.path.clear(), spec.swim.travel = false;
  for (int n = rig.spec.control_points + 1; n <= kMostControlPoints && !out.enough; ++n) {
    spec.control_points = n;
    if (carries(measured(make_rig(rig.model, {}, spec)))) out.enough = n;
  }
  return out;
}

}  // namespace finray::swim
