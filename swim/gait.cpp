#include "swim/gait.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace finray::swim {

using deform::EnvelopeShape;
using deform::WavePlane;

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
      // Filefish: a wave along the dorsal and anal fins alone up to 1.5 L/s, the tail joining
      // above 3.5 L/s (Korsmeyer et al. 2002, J. Exp. Biol. 205:1253): the body wave is recruited
      // between the two. Its tail-beat shape once recruited follows the ostraciiform caudal
      // beat; the median-fin wave's 30 degrees and one wave per fin base are our assumption, uncited.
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
      // Dolphin, whale: thunniform kinematics turned into the vertical plane (docs/method.md
      // §1, thesis §2.1.1 and §5.2); IBAMR guide for the envelope and wavelength.
      w = {.tail_amplitude = 0.1,
           .shape = EnvelopeShape::exponential,
           .rate = 4.0,
           .wavelength = 1.5,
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

namespace {

FinGait mix(const FinGait& a, const FinGait& b, double w) {
  auto m = [w](double x, double y) { return x + (y - x) * w; };
  return {m(a.row_deg, b.row_deg),
          m(a.flap_deg, b.flap_deg),
          m(a.feather_deg, b.feather_deg),
          m(a.phase_deg, b.phase_deg),
          m(a.median_wave_deg, b.median_wave_deg),
          m(a.median_wavelength, b.median_wavelength),
          m(a.caudal_flex_deg, b.caudal_flex_deg),
          m(a.ratio, b.ratio),
          m(a.spread, b.spread)};
}

// The gait at time t, without what it accumulates: the change under way (or
// the last one) blended from the gait before it.
struct Moment {
  double speed, frequency;
  WaveMix wave;
  FinGait fins;
};

Moment moment_at(const Swim& d, double t) {
  const GaitPreset* from = &d.gait;
  const GaitPreset* to = &d.gait;
  double speed_from = d.speed, speed_to = d.speed, f_from = d.gait.wave.frequency, f_to = f_from, w = 0;
  for (std::size_t i = 0; i < d.changes.size() && d.changes[i].time <= t; ++i) {
    const GaitChange& c = d.changes[i];
    from = i == 0 ? &d.gait : &d.changes[i - 1].gait;
    speed_from = i == 0 ? d.speed : d.changes[i - 1].speed;
    f_from = i == 0 ? d.gait.wave.frequency : d.changes[i - 1].frequency;
    to = &c.gait, speed_to = c.speed, f_to = c.frequency;
    w = c.blend > 0 ? smoothstep(c.time, c.time + c.blend, t) : 1.0;
  }
  Moment m;
  m.speed = speed_from + (speed_to - speed_from) * w;
  m.frequency = f_from + (f_to - f_from) * w;
  m.wave.from = from->wave, m.wave.to = to->wave, m.wave.weight = w;
  m.wave.gain_from = body_recruitment(*from, m.speed);
  m.wave.gain_to = body_recruitment(*to, m.speed);
  m.fins = mix(from->fins, to->fins, w);
  return m;
}

}  // namespace

SwimState swim_state(const Swim& swim, double body_length, double frame) {
  SwimState s;
  const double frame_rate = swim.frame_rate;
  Moment m = moment_at(swim, 0);
  // Whole frames, then the fraction of one (a shutter time between frames).
  for (int k = 0; k < int(std::ceil(frame)); ++k) {
    const double dt = std::min(1.0, frame - k) / frame_rate;
    s.phase += 2 * std::numbers::pi * m.frequency * dt;
    s.fin_phase += 2 * std::numbers::pi * m.frequency * m.fins.ratio * dt;
    if (swim.travel) s.distance += m.speed * body_length * dt;
    m = moment_at(swim, (k + dt * frame_rate) / frame_rate);
  }
  s.time = frame / frame_rate;
  s.speed = m.speed, s.frequency = m.frequency;
  s.wave = m.wave, s.fins = m.fins;
  s.fin_phase += radians(m.fins.phase_deg);
  return s;
}

SwimState steady_state(const Swim& swim, double phase) {
  Swim steady = swim;
  steady.changes.clear();
  steady.frame_rate = 1;
  SwimState s = swim_state(steady, 1, 0);
  s.phase = phase;
  s.fin_phase = phase * steady.gait.fins.ratio + radians(steady.gait.fins.phase_deg);
  return s;
}

}  // namespace finray::swim
