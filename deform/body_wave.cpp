#include "deform/body_wave.h"

#include "deform/distance.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace finray::deform {

double wave_envelope(const BodyWave& w, double s) {
  if (w.shape == EnvelopeShape::exponential) return w.tail_amplitude * std::exp(w.rate * (s - 1));
  const auto& a = w.envelope;
  const double at_tail = a[0] + a[1] + a[2];
  if (at_tail == 0) return 0;
  return w.tail_amplitude * (a[0] + a[1] * s + a[2] * s * s) / at_tail;
}

double wave_offset(const BodyWave& w, double s, double phase) {
  return wave_envelope(w, s) * std::sin(2 * std::numbers::pi * s / w.wavelength - phase);
}

double wave_offset(const WaveMix& m, double s, double phase) {
  double h = 0;
  if (m.weight < 1) h += (1 - m.weight) * m.gain_from * wave_offset(m.from, s, phase);
  if (m.weight > 0) h += m.weight * m.gain_to * wave_offset(m.to, s, phase);
  return h;
}

std::vector<double> control_point_stations(const ControlAxis& axis) {
  const std::vector<double> g = greville_abscissae(axis.basis);
  const ArcLengthFromStart along(axis.basis, axis.points);
  std::vector<double> s(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) s[i] = along(g[i]) / along.total();
  return s;
}

std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const WaveMix& wave, double phase, double body_length,
                                     std::span<const double> recoil_mass) {
  return body_wave_targets(rest, control_point_stations(rest), wave, phase, body_length, recoil_mass);
}

std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, std::span<const double> s, const WaveMix& wave,
                                     double phase, double body_length, std::span<const double> recoil_mass) {
  std::vector<double> h(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) h[i] = wave_offset(wave, s[i], phase);
  if (recoil_mass.size() == s.size()) {
    // Weighted least-squares line a + b (s - s_mean) through the offsets, removed.
    double m = 0, ms = 0;
    for (std::size_t i = 0; i < s.size(); ++i) m += recoil_mass[i], ms += recoil_mass[i] * s[i];
    if (m > 0) {
      const double s_mean = ms / m;
      double mh = 0, msh = 0, mss = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const double ds = s[i] - s_mean;
        mh += recoil_mass[i] * h[i], msh += recoil_mass[i] * ds * h[i], mss += recoil_mass[i] * ds * ds;
      }
      const double a = mh / m, b = mss > 0 ? msh / mss : 0;
      for (std::size_t i = 0; i < s.size(); ++i) h[i] -= a + b * (s[i] - s_mean);
    }
  }
  std::vector<Vec3d> targets(rest.points.size());
  for (std::size_t i = 0; i < targets.size(); ++i)
    targets[i] = rest.points[i] + (wave.plane() == WavePlane::lateral ? rest.sub_axes[i].e3 : rest.sub_axes[i].e2) *
                                      (body_length * h[i]);
  return targets;
}

namespace {

// The point tail_arc_length along the curve of `points` (straight on past
// its end), or its end where tail_arc_length is 0.
Vec3d tail_point(const BSplineBasis& basis, const std::vector<Vec3d>& points, double tail_arc_length) {
  if (tail_arc_length <= 0) return points.back();
  const ArcLengthFromStart along(basis, points);
  const double length = along.total();
  if (tail_arc_length >= length) {
    const CurvePoint end = eval_curve(basis, points, 1.0);
    return end.position + normalize(end.d1) * (tail_arc_length - length);
  }
  double lo = 0, hi = 1;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (along(mid) < tail_arc_length ? lo : hi) = mid;
  }
  return eval_curve(basis, points, lo).position;
}

}  // namespace

SwimRest measure_swim_rest(const ControlAxis& rest, double tail_arc_length) {
  return {control_point_stations(rest), tail_arc_length, tail_point(rest.basis, rest.points, tail_arc_length)};
}

std::vector<Vec3d> swim_axis_points(const ControlAxis& rest, const SwimRest& measured, const WaveMix& wave,
                                    double phase, double body_length, AxisWalk mode,
                                    std::span<const double> recoil_mass) {
  const std::vector<Vec3d> targets = body_wave_targets(rest, measured.stations, wave, phase, body_length, recoil_mass);
  if (mode == AxisWalk::none) return targets;
  if (mode == AxisWalk::thesis) return preserve_distances(rest.points, targets, 0);
  const std::size_t last = targets.size() - 1;
  const Frame& end = rest.sub_axes[last];
  const Vec3d across = wave.plane() == WavePlane::lateral ? end.e3 : end.e2;
  const double want = dot(targets[last] - rest.points[last], across);
  auto walk = [&](double c) {
    std::vector<Vec3d> scaled(targets.size());
    for (std::size_t i = 0; i < scaled.size(); ++i) scaled[i] = rest.points[i] + (targets[i] - rest.points[i]) * c;
    return preserve_distances(rest.points, scaled, 0);
  };
  auto miss = [&](const std::vector<Vec3d>& p) {
    return dot(tail_point(rest.basis, p, measured.tail_arc_length) - measured.tail, across) - want;
  };
  std::vector<Vec3d> best = walk(1.0);
  if (std::abs(want) < 1e-12 * body_length) return best;
  // Secant on c: the tip's offset grows smoothly with c.
  double c0 = 1.0, f0 = miss(best), c1 = 1.0 - f0 / want, best_miss = std::abs(f0);
  for (int iter = 0; iter < 24 && best_miss > 1e-7 * body_length; ++iter) {
    std::vector<Vec3d> p = walk(c1);
    const double f1 = miss(p);
    if (std::abs(f1) < best_miss) best = p, best_miss = std::abs(f1);
    if (f1 == f0) break;
    const double c2 = std::clamp(c1 - f1 * (c1 - c0) / (f1 - f0), 0.5, 2.0);
    c0 = c1, f0 = f1, c1 = c2;
  }
  return best;
}

}  // namespace finray::deform
