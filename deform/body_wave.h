// A travelling body wave for the control axis (method.md §1 and §4, after
// Kawamura et al. 1995): lateral displacement
//   h(s, phase) = A(s) · sin(2π s / λ − phase)
// with s the arc-length fraction from the front of the axis, λ the body
// wavelength in body lengths, and the phase accumulated by the caller
// (phase += 2π f dt, references.md: computing 2π f t directly makes a swim
// with changing f run backwards). The wave runs from head to tail.
#pragma once

#include <array>
#include <vector>

#include "core/vecmath.h"
#include "deform/control_axis.h"

namespace finray::deform {

struct BodyWave {
  double tail_amplitude = 0.1;  // A(1): lateral amplitude at the tail tip, in body lengths
  // Shape of the envelope a0 + a1 s + a2 s^2, scaled so that A(1) = tail_amplitude.
  // Default: the mackerel fit 0.02 - 0.0825 s + 0.1625 s^2 (Borazjani & Sotiropoulos
  // 2008, J. Exp. Biol. 211:1541), small at the head and growing toward the tail.
  std::array<double, 3> envelope = {0.02, -0.0825, 0.1625};
  double wavelength = 1.0;      // body wavelength λ in body lengths (carangiform ≈ 0.95-1.0, same source)
  double frequency = 1.5;       // tail beats per second
};

// A(s) in body lengths.
double wave_envelope(const BodyWave& wave, double s);
// h(s, phase) in body lengths.
double wave_offset(const BodyWave& wave, double s, double phase);

// Arc-length fraction of each control point's Greville abscissa along the axis.
std::vector<double> control_point_stations(const ControlAxis& axis);

// Where the gait puts each control point: moved along its sub-axis e3 (the
// fish's lateral direction) by body_length · h(s_i, phase). Feed the result
// to preserve_distances to keep the body from stretching.
std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const BodyWave& wave, double phase,
                                     double body_length);

}  // namespace finray::deform
