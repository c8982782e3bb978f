// A travelling body wave for the control axis (docs/method.md §1 and §4, after
// Kawamura et al. 1995): lateral displacement
//   h(s, phase) = A(s) · sin(2π s / λ − phase)
// with s the arc-length fraction from the front of the axis, λ the body
// wavelength in body lengths, and the phase accumulated by the caller
// (phase += 2π f dt, references.md: computing 2π f t directly makes a swim
// with changing f run backwards). The wave runs from head to tail.
#pragma once

#include <array>
#include <span>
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
  dorsoventral,  // up and down, along e2 (flatfish, dolphins, whales; docs/method.md §1)
};

struct BodyWave {
  double tail_amplitude = 0.1;  // A(1): amplitude at the tail tip, in body lengths
  EnvelopeShape shape = EnvelopeShape::quadratic;
  // Quadratic shape. Default: the mackerel fit 0.02 - 0.0825 s + 0.1625 s^2
  // (Borazjani & Sotiropoulos 2008, J. Exp. Biol. 211:1541), small at the head
  // and growing toward the tail.
  std::array<double, 3> envelope = {0.02, -0.0825, 0.1625};
  double rate = 1.0;        // exponential shape's rate
  double wavelength = 1.0;  // body wavelength λ in body lengths (carangiform ≈ 0.95-1.0, same source)
  double frequency = 1.5;   // tail beats per second
  WavePlane plane = WavePlane::lateral;
};

// A gait blending into another (a change of mode or speed, over a blend
// time), each wave scaled by its recruitment:
//   h(s) = (1 - weight) gain_from h_from(s) + weight gain_to h_to(s).
// Both waves must be in the same plane.
struct WaveMix {
  BodyWave from, to;
  double weight = 0;
  double gain_from = 1, gain_to = 1;
  WaveMix() = default;
  WaveMix(const BodyWave& w) : from(w), to(w) {}  // NOLINT: a single wave is a mix of one
  WavePlane plane() const { return from.plane; }
};

// A(s) in body lengths.
double wave_envelope(const BodyWave& wave, double s);
// h(s, phase) in body lengths.
double wave_offset(const BodyWave& wave, double s, double phase);
double wave_offset(const WaveMix& mix, double s, double phase);

// Arc-length fraction of each control point's Greville abscissa along the axis.
std::vector<double> control_point_stations(const ControlAxis& axis);

// Where the gait puts each control point: moved along its sub-axis e3 (the
// fish's lateral direction) or e2 (dorsoventral) by body_length · h(s_i, phase). Feed the result
// to preserve_distances to keep the body from stretching.
//
// With `recoil_mass` (one weight per control point, the body's mass each
// carries), the offsets lose their mass-weighted mean and first moment along
// the body: the rigid sideways shift and yaw with which a free-swimming body
// keeps its momentum and angular momentum (Lighthill's recoil), so the head
// yaws against the tail. Measured envelopes (the presets') already include it.
std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, const WaveMix& wave, double phase, double body_length,
                                     std::span<const double> recoil_mass = {});
// The same with the rest axis' control_point_stations given.
std::vector<Vec3d> body_wave_targets(const ControlAxis& rest, std::span<const double> stations, const WaveMix& wave,
                                     double phase, double body_length, std::span<const double> recoil_mass = {});

// How the swimming axis' control points follow the gait's targets.
enum class AxisWalk {
  none,        // the targets themselves: control edges stretch
  thesis,      // preserve_distances from the head: every edge keeps its rest length (docs/method.md §3)
  reach_tail,  // the same, with the targets' offsets scaled so that the tail tip still reaches its offset
};

// What swim_axis_points needs of the rest axis for every pose, worked out
// once (a rig keeps it): the control points' stations, and the tail's
// rest position for `tail_arc_length`.
struct SwimRest {
  std::vector<double> stations;
  double tail_arc_length = 0;
  Vec3d tail;
};
SwimRest measure_swim_rest(const ControlAxis& rest, double tail_arc_length = 0);

// The control points of the swimming axis, from the rest axis and its
// measures. With reach_tail the scale c is
// found by secant iteration (to 1e-7 of the body length) so that the tail's
// offset is h(1, phase) (searched over c in [0.5, 2]; where no c reaches it,
// as for a body of more than a wavelength on an axis of 11 or more points,
// the nearest is kept): the thesis' walk alone pulls the tail in, by 6-12 %
// of its amplitude for the presets, so this keeps the measured tail amplitude
// the gait's while every control edge keeps its rest length. The tail is the
// curve's end, or with the measures' `tail_arc_length` > 0 the point that far
// along the curve (continued straight past its end): where the tail of a
// body bound by arc length (Stations::arc_length) is.
std::vector<Vec3d> swim_axis_points(const ControlAxis& rest, const SwimRest& measured, const WaveMix& wave,
                                    double phase, double body_length, AxisWalk walk,
                                    std::span<const double> recoil_mass = {});

}  // namespace finray::deform
