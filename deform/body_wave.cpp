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

GaitPreset gait_preset(SwimMode mode) {
  GaitPreset g;
  BodyWave& w = g.wave;
  switch (mode) {
    case SwimMode::anguilliform:
      // Eel: the whole body undulates, A(s) = 0.1 exp(α (s - 1)) with α ≈ 1, λ 0.6-0.8 L
      // (0.65 common): IBAMR kinematics guide; Gupta et al. 2022.
      w = {.tail_amplitude = 0.1, .shape = EnvelopeShape::exponential, .rate = 1.0, .wavelength = 0.65};
      g.strouhal = 0.3;
      break;
    case SwimMode::subcarangiform:
      // Largemouth bass at 0.7-2.4 L/s: 0.004-0.012 L at the snout, 0.053-0.066 L at the
      // tail, growing from about 25 % of the body (Jayne & Lauder 1995, J. Exp. Biol.
      // 198:585): a quadratic through 0.008 at 0, its minimum near 0.25, 0.06 at 1. λ
      // between the anguilliform 0.65 and carangiform 0.95 L of the same table.
      w = {.tail_amplitude = 0.06, .envelope = {0.008, -0.02, 0.072}, .wavelength = 0.8};
      g.strouhal = 0.25;
      break;
    case SwimMode::carangiform:
      // Mackerel: 0.02 - 0.0825 s + 0.1625 s^2, A(1) 0.1 L, λ ≈ 0.95-1.0 L
      // (Borazjani & Sotiropoulos 2008, J. Exp. Biol. 211:1541); St ≈ 0.25 (Saadat et al. 2017).
      w = {.tail_amplitude = 0.1, .envelope = {0.02, -0.0825, 0.1625}, .wavelength = 1.0};
      g.strouhal = 0.25;
      break;
    case SwimMode::thunniform:
      // Tuna: motion confined to the rear third, tail amplitude ≈ 0.1 L, λ > 1 L (1.2-2):
      // IBAMR guide. exp(6 (s - 1)) is 0.14 of the tail's at s = 2/3.
      w = {.tail_amplitude = 0.1, .shape = EnvelopeShape::exponential, .rate = 6.0, .wavelength = 1.5};
      g.strouhal = 0.25;
      break;
    case SwimMode::ostraciiform:
      // Boxfish: the body rigid, only the caudal fin oscillates (Hove et al. 2001, J. Exp.
      // Biol. 204:1459): exp(25 (s - 1)) is under 0.1 of the tail's ahead of the last 10 %.
      w = {.tail_amplitude = 0.08, .shape = EnvelopeShape::exponential, .rate = 25.0, .wavelength = 1.0};
      g.strouhal = 0.3;
      break;
    case SwimMode::balistiform:
      // Filefish: a wave along the dorsal and anal fins alone up to 1.5 L/s, the tail
      // joining above 3.5 L/s (Korsmeyer et al. 2002, J. Exp. Biol. 205:1253). The body
      // barely moves; the median-fin waves are the fins' part.
      w = {.tail_amplitude = 0.01, .shape = EnvelopeShape::exponential, .rate = 10.0, .wavelength = 1.0};
      g.strouhal = 0.3;
      g.fin_stroke = 0.1;  // the median fins' wave sets the beat; its amplitude is our assumption, uncited
      break;
    case SwimMode::labriform:
      // Wrasse, porcupinefish: mainly the pectoral fins, rowing or flapping (Walker &
      // Westneat 2002, J. Exp. Biol. 205:177); the body rigid.
      w = {.tail_amplitude = 0.0, .shape = EnvelopeShape::exponential, .rate = 10.0, .wavelength = 1.0};
      g.strouhal = 0.3;
      g.pectoral_amplitude_deg = 35;
      g.fin_stroke = 0.375;  // amplitude plateaus at 0.35-0.40 standard lengths (same source)
      break;
    case SwimMode::dorsoventral:
      // Dolphin, whale: thunniform kinematics turned into the vertical plane (method.md
      // §1, thesis §2.1.1 and §5.2); IBAMR guide for the envelope and wavelength.
      w = {.tail_amplitude = 0.1, .shape = EnvelopeShape::exponential, .rate = 4.0, .wavelength = 1.5,
           .plane = WavePlane::dorsoventral};
      g.strouhal = 0.25;
      break;
  }
  return g;
}

double frequency_for_speed(const GaitPreset& g, double speed) {
  const double stroke = g.fin_stroke > 0 ? g.fin_stroke : 2 * g.wave.tail_amplitude;
  return stroke > 0 ? g.strouhal * speed / stroke : 0.0;
}

std::vector<double> control_point_stations(const ControlAxis& axis) {
  const std::vector<double> g = greville_abscissae(axis.basis);
  const double total = axis_length(axis);
  std::vector<double> s(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) s[i] = axis_length(axis, 0, g[i]) / total;
  return s;
}

std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const BodyWave& wave, double phase,
                                     double body_length) {
  const std::vector<double> s = control_point_stations(rest);
  std::vector<Vec3d> targets(rest.points.size());
  for (std::size_t i = 0; i < targets.size(); ++i)
    targets[i] = rest.points[i] + (wave.plane == WavePlane::lateral ? rest.sub_axes[i].e3 : rest.sub_axes[i].e2) *
                                      (body_length * wave_offset(wave, s[i], phase));
  return targets;
}

std::vector<Vec3d> swim_axis_points(const ControlAxis& rest, const BodyWave& wave, double phase, double body_length,
                                    AxisWalk mode, double tail_arc_length) {
  const std::vector<Vec3d> targets = body_wave_targets(rest, wave, phase, body_length);
  if (mode == AxisWalk::none) return targets;
  if (mode == AxisWalk::thesis) return preserve_distances(rest.points, targets, 0);
  const std::size_t last = targets.size() - 1;
  const Frame& end = rest.sub_axes[last];
  const Vec3d across = wave.plane == WavePlane::lateral ? end.e3 : end.e2;
  const double want = dot(targets[last] - rest.points[last], across);
  auto walk = [&](double c) {
    std::vector<Vec3d> scaled(targets.size());
    for (std::size_t i = 0; i < scaled.size(); ++i) scaled[i] = rest.points[i] + (targets[i] - rest.points[i]) * c;
    return preserve_distances(rest.points, scaled, 0);
  };
  // The tail: the curve's end, or the point tail_arc_length along it (straight on past its end).
  auto tail = [&](const std::vector<Vec3d>& p) {
    if (tail_arc_length <= 0) return p[last];
    const double length = arc_length(rest.basis, p);
    if (tail_arc_length >= length) {
      const CurvePoint end = eval_curve(rest.basis, p, 1.0);
      return end.position + normalize(end.d1) * (tail_arc_length - length);
    }
    double lo = 0, hi = 1;
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (lo + hi);
      (arc_length(rest.basis, p, 0, mid) < tail_arc_length ? lo : hi) = mid;
    }
    return eval_curve(rest.basis, p, lo).position;
  };
  const Vec3d rest_tail = tail(rest.points);
  auto miss = [&](const std::vector<Vec3d>& p) { return dot(tail(p) - rest_tail, across) - want; };
  std::vector<Vec3d> best = walk(1.0);
  if (std::abs(want) < 1e-12 * body_length) return best;
  // Secant on c: the tip's offset grows smoothly and monotonically with c.
  double c0 = 1.0, f0 = miss(best), c1 = 1.0 - f0 / want;
  for (int iter = 0; iter < 12 && std::abs(f0) > 1e-7 * body_length; ++iter) {
    std::vector<Vec3d> p = walk(c1);
    const double f1 = miss(p);
    if (std::abs(f1) < std::abs(f0)) best = p;
    if (f1 == f0) break;
    const double c2 = std::clamp(c1 - f1 * (c1 - c0) / (f1 - f0), 0.5, 2.0);
    c0 = c1, f0 = f1, c1 = c2;
  }
  return best;
}

}  // namespace finray::deform
