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

double body_recruitment(const GaitPreset& g, double speed) {
  if (g.recruit_to <= 0) return 1;
  return smoothstep(g.recruit_from, g.recruit_to, speed);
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
      g.fins.caudal_flex_deg = 12;  // as carangiform: our assumption, uncited
      break;
    case SwimMode::carangiform:
      // Mackerel: 0.02 - 0.0825 s + 0.1625 s^2, A(1) 0.1 L, λ ≈ 0.95-1.0 L
      // (Borazjani & Sotiropoulos 2008, J. Exp. Biol. 211:1541); St ≈ 0.25 (Saadat et al. 2017).
      w = {.tail_amplitude = 0.1, .envelope = {0.02, -0.0825, 0.1625}, .wavelength = 1.0};
      g.strouhal = 0.25;
      g.fins.caudal_flex_deg = 12;  // the caudal fin's lag behind the peduncle: our assumption, uncited
      break;
    case SwimMode::thunniform:
      // Tuna: motion confined to the rear third, tail amplitude ≈ 0.1 L, λ > 1 L (1.2-2):
      // IBAMR guide. exp(6 (s - 1)) is 0.14 of the tail's at s = 2/3.
      w = {.tail_amplitude = 0.1, .shape = EnvelopeShape::exponential, .rate = 6.0, .wavelength = 1.5};
      g.strouhal = 0.25;
      g.fins.caudal_flex_deg = 8;  // a stiff lunate tail bends little: our assumption, uncited
      break;
    case SwimMode::ostraciiform:
      // Boxfish: the body rigid, only the caudal fin oscillates (Hove et al. 2001, J. Exp.
      // Biol. 204:1459): exp(25 (s - 1)) is under 0.1 of the tail's ahead of the last 10 %.
      w = {.tail_amplitude = 0.08, .shape = EnvelopeShape::exponential, .rate = 25.0, .wavelength = 1.0};
      g.strouhal = 0.3;
      g.fins.caudal_flex_deg = 20;  // the caudal fin is the propulsor; its flex is our assumption, uncited
      g.fins.row_deg = 15;          // boxfish steady with their paired fins (same source)
      break;
    case SwimMode::balistiform:
      // Filefish: a wave along the dorsal and anal fins alone up to 1.5 L/s, the tail
      // joining above 3.5 L/s (Korsmeyer et al. 2002, J. Exp. Biol. 205:1253): the body
      // wave is recruited between the two. Its tail-beat shape once recruited follows the
      // ostraciiform caudal beat; the median-fin wave's 30 degrees and one wave per fin
      // base are our assumption, uncited.
      w = {.tail_amplitude = 0.08, .shape = EnvelopeShape::exponential, .rate = 10.0, .wavelength = 1.0};
      g.strouhal = 0.3;
      g.fin_stroke = 0.1;  // the median fins' wave sets the beat
      g.fins.median_wave_deg = 30;
      g.fins.median_wavelength = 1.0;
      g.recruit_from = 1.5, g.recruit_to = 3.5;
      break;
    case SwimMode::labriform:
      // Wrasse, surfperch: the pectoral fins alone, rowing or flapping (Walker & Westneat
      // 2002, J. Exp. Biol. 205:177), feathered on the recovery stroke; the body rigid
      // until the pectoral-caudal gait transition, near 3 L/s in surfperches (Drucker &
      // Jensen 1996, J. Exp. Biol. 199:2235), above which the body and tail join
      // (recruited over 2.5-3.5 L/s; the recruited wave is the carangiform one).
      w = {.tail_amplitude = 0.1, .envelope = {0.02, -0.0825, 0.1625}, .wavelength = 1.0};
      g.strouhal = 0.3;
      g.fins.row_deg = 35;
      g.fins.flap_deg = 15;
      g.fins.feather_deg = 50;
      g.fin_stroke = 0.375;  // amplitude plateaus at 0.35-0.40 standard lengths (same source)
      g.recruit_from = 2.5, g.recruit_to = 3.5;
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

std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const WaveMix& wave, double phase,
                                     double body_length, std::span<const double> recoil_mass) {
  const std::vector<double> s = control_point_stations(rest);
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

std::vector<Vec3d> swim_axis_points(const ControlAxis& rest, const WaveMix& wave, double phase, double body_length,
                                    AxisWalk mode, double tail_arc_length, std::span<const double> recoil_mass) {
  const std::vector<Vec3d> targets = body_wave_targets(rest, wave, phase, body_length, recoil_mass);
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
