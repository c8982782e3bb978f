// The gait over time: the swimming modes' presets (body wave, fins,
// recruitment by speed), the changes of gait during a shot, and the state
// they reach at a frame, with the rates summed frame by frame.
#pragma once

#include <vector>

#include "deform/body_wave.h"

namespace finray::swim {

using deform::BodyWave;
using deform::WaveMix;

// The swimming modes of the thesis (§1), and three more: ostraciiform, balistiform and labriform.
enum class SwimMode {
  anguilliform,
  subcarangiform,
  carangiform,
  thunniform,
  ostraciiform,
  balistiform,
  labriform,
  dorsoventral,
};

// How the fins move with a gait: angles in degrees, each fin beating at
// `ratio` times the body wave's frequency, `phase_deg` after it.
struct FinGait {
  // Paired fins (pectoral, pelvic), about their root (docs/method.md §5):
  double row_deg = 0;      // fore-aft rowing about the hinge through the root (the thesis)
  double flap_deg = 0;     // up-down flapping about the body's long axis (the thesis' future work)
  double feather_deg = 0;  // twist about the fin's own axis, edge-on on the recovery stroke and
                           // broadside on the power stroke; negative swaps the strokes (swims backward)
  double phase_deg = 90;   // paired fins' phase after the body wave
  // Median fins (dorsal, anal): a wave of the fin rays' angle running back along the fin base.
  double median_wave_deg = 0;
  double median_wavelength = 1;  // in lengths of the fin's base
  // Caudal fin: its lobes lag the peduncle's motion, more at the tips (cupping).
  double caudal_flex_deg = 0;
  double ratio = 1;   // fin beats per body wave cycle
  double spread = 1;  // fins' extent across their axis: 1 spread, toward 0 folded
};

struct GaitPreset {
  BodyWave wave;           // the body's part (its frequency is set from the speed)
  double strouhal = 0.25;  // St = f A_pp / U while cruising, sets f from the speed
  double fin_stroke = 0;   // peak-to-peak excursion of the propelling fins, body lengths (0: the tail propels)
  FinGait fins;
  // Speed-dependent recruitment (body lengths/s): below recruit_from the body
  // wave is off and the fins alone swim; it grows smoothly to full at
  // recruit_to. Both 0: always on.
  double recruit_from = 0, recruit_to = 0;
};

// Envelope, wavelength and amplitude of each mode from references.md; the
// sources are cited in body_wave.cpp.
GaitPreset gait_preset(SwimMode mode);

// Beat frequency for a speed in body lengths per second, from the Strouhal
// number St = f A_pp / U (Triantafyllou; Saadat et al. 2017, Phys. Rev.
// Fluids 2:083102: cruising fish swim at St 0.2-0.4), with A_pp the fins'
// stroke for a fin swimmer, else the tail's 2 A(1).
double frequency_for_speed(const GaitPreset& gait, double speed_bl_per_s);

// How much of the body wave a speed recruits, in [0, 1] (smoothstep between
// recruit_from and recruit_to).
double body_recruitment(const GaitPreset& gait, double speed_bl_per_s);

// A change of gait during the shot: from `time` on, over `blend` seconds,
// the fish goes smoothly from the gait before to this one.
struct GaitChange {
  double time = 0;       // seconds from the first frame
  double blend = 0.5;    // seconds
  GaitPreset gait;       // the new gait (the one before, unless the change names a mode)
  double speed = 0;      // body lengths per second (0: not given)
  double frequency = 0;  // tail beats per second, from the speed or given
};

// What a fish does over a shot.
struct Swim {
  GaitPreset gait;                  // body wave (its frequency the beat's), fins, recruitment
  double speed = 0;                 // body lengths per second, when given (0: not given)
  bool travel = false;              // the fish moves forward at `speed` (along its path or heading)
  std::vector<GaitChange> changes;  // in time order, each blend over before the next begins
  // Steps per second over which the rates are summed: the shot's frame rate,
  // so that every process rendering a frame of the shot sees the same state.
  double frame_rate = 24;
};

// The gait at a moment of the shot, with what it has accumulated so far.
struct SwimState {
  double time = 0;       // seconds
  double phase = 0;      // body wave phase, radians, accumulated (never decreasing)
  double fin_phase = 0;  // the paired and median fins' beat phase, accumulated, with the gait's offset
  double distance = 0;   // metres swum (travelling fish)
  double speed = 0;      // body lengths per second now (0: not given)
  double frequency = 0;  // body wave beats per second now
  WaveMix wave;          // the body wave now: a blend of gaits, recruited by speed
  FinGait fins;          // fin amplitudes now, blended as the wave
};

// The state at `frame` (fractional between frames: a shutter time) of a
// fish `body_length` metres long: rates summed step by step (phase += 2π f
// dt; the way a rate that changes during the shot must be integrated), so
// that a speed change never runs the wave backwards.
SwimState swim_state(const Swim& swim, double body_length, double frame);
// The steady gait (its changes ignored) at the given phase, not travelling.
SwimState steady_state(const Swim& swim, double phase);

}  // namespace finray::swim
