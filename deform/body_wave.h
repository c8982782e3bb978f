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

enum class EnvelopeShape {
  quadratic,    // a0 + a1 s + a2 s^2, scaled so that A(1) = tail_amplitude
  exponential,  // tail_amplitude exp(rate (s - 1)): the larger the rate, the more the motion is in the tail
};

enum class WavePlane {
  lateral,       // side to side, along the sub-axes' e3 (most fish)
  dorsoventral,  // up and down, along e2 (flatfish, dolphins, whales; method.md §1)
};

struct BodyWave {
  double tail_amplitude = 0.1;  // A(1): amplitude at the tail tip, in body lengths
  EnvelopeShape shape = EnvelopeShape::quadratic;
  // Quadratic shape. Default: the mackerel fit 0.02 - 0.0825 s + 0.1625 s^2
  // (Borazjani & Sotiropoulos 2008, J. Exp. Biol. 211:1541), small at the head
  // and growing toward the tail.
  std::array<double, 3> envelope = {0.02, -0.0825, 0.1625};
  double rate = 1.0;            // exponential shape's rate
  double wavelength = 1.0;      // body wavelength λ in body lengths (carangiform ≈ 0.95-1.0, same source)
  double frequency = 1.5;       // tail beats per second
  WavePlane plane = WavePlane::lateral;
};

// The swimming modes of method.md §1, and three more the issue list names.
enum class SwimMode {
  anguilliform, subcarangiform, carangiform, thunniform, ostraciiform, balistiform, labriform, dorsoventral,
};

struct GaitPreset {
  BodyWave wave;                      // the body's part (its frequency is set from the speed)
  double strouhal = 0.25;             // St = f A_pp / U while cruising, sets f from the speed
  double pectoral_amplitude_deg = 0;  // fore-aft rowing of the pectoral fins
  double fin_stroke = 0;              // peak-to-peak excursion of the propelling fins, body lengths (0: the tail propels)
};

// Envelope, wavelength and amplitude of each mode from references.md; the
// sources are cited in body_wave.cpp.
GaitPreset gait_preset(SwimMode mode);

// Beat frequency for a speed in body lengths per second, from the Strouhal
// number St = f A_pp / U (Triantafyllou; Saadat et al. 2017, Phys. Rev.
// Fluids 2:083102: cruising fish swim at St 0.2-0.4), with A_pp the fins'
// stroke for a fin swimmer, else the tail's 2 A(1).
double frequency_for_speed(const GaitPreset& gait, double speed_bl_per_s);

// A(s) in body lengths.
double wave_envelope(const BodyWave& wave, double s);
// h(s, phase) in body lengths.
double wave_offset(const BodyWave& wave, double s, double phase);

// Arc-length fraction of each control point's Greville abscissa along the axis.
std::vector<double> control_point_stations(const ControlAxis& axis);

// Where the gait puts each control point: moved along its sub-axis e3 (the
// fish's lateral direction) or e2 (dorsoventral) by body_length · h(s_i, phase). Feed the result
// to preserve_distances to keep the body from stretching.
std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const BodyWave& wave, double phase,
                                     double body_length);

// How the swimming axis' control points follow the gait's targets.
enum class AxisWalk {
  none,        // the targets themselves: control edges stretch
  thesis,      // preserve_distances from the head: every edge keeps its rest length (method.md §3)
  reach_tail,  // the same, with the targets' offsets scaled so that the tail tip still reaches its offset
};

// The control points of the swimming axis. With reach_tail the scale c is
// found by secant iteration (to 1e-7 of the body length) so that the tail's
// offset is h(1, phase): the thesis' walk alone pulls the tail in, by 6-12 %
// of its amplitude for the presets, so this keeps the measured tail amplitude
// the gait's while every control edge keeps its rest length. The tail is the
// curve's end, or with `tail_arc_length` > 0 the point that far along the
// curve (continued straight past its end): where the tail of a body bound by
// arc length (Stations::arc_length) is.
std::vector<Vec3d> swim_axis_points(const ControlAxis& rest, const BodyWave& wave, double phase, double body_length,
                                    AxisWalk walk, double tail_arc_length = 0);

}  // namespace finray::deform
