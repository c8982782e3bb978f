// Measurements of a posed fish against its rest pose (finray stats): does the
// body keep its length, do the mesh edges stretch, do the control edges hold.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "swim/pose.h"

namespace finray::swim {

struct PoseStats {
  int frame = 0;
  double rest_body_length = 0;        // arc length of the rest spine over the bound vertices' stations, metres
  double body_length = 0;             // the same on the deformed spine
  double edge_stretch_rms = 0;        // RMS of |e'| / |e| - 1 over the mesh edges
  double control_edge_error_max = 0;  // max of | |P'_j - P'_j+1| / |P_j - P_j+1| - 1 |
  std::size_t excluded_vertices = 0;  // left unmoved (outside the axis, exclude policy)
  std::size_t bound_vertices = 0;     // moved by the axis
  double head_offset = 0;             // the spine's offset at the snout, in the wave's plane, body lengths
  double tail_offset = 0;             // the same at the caudal tip
};

struct FinStats {
  double fin_root_max_displacement = 0;  // metres: largest motion of fin-root vertices relative to the body
  double fin_deformed_fraction = 0;      // fraction of fin vertices moved more than 1 % of their fin's length
};

// The gait's kinematics over one beat cycle of the spine, in place (not
// travelling), at the gait of `state`: offsets in the wave's plane at 64
// stations from snout to tail over 32 phases.
struct GaitStats {
  double tail_amplitude = 0;  // half the peak-to-peak offset at the caudal tip, body lengths
  // The same at 0, 1/4, 1/2, 3/4 and all of the way from the snout to the caudal tip (Fig. 5.1).
  std::array<double, 5> amplitude_profile = {};
  double head_amplitude = 0;  // the same at the snout
  double wavelength = 0;      // body lengths, from the beat's phase along the body (0: the body does not
                              // move, or only its tail beats and it carries no wave)
  double tail_beat_hz = 0;
  double strouhal = 0;  // f 2 A / U (0: undefined, as for a fish in place or one that does not beat)
};
GaitStats measure_gait(const Rig& rig, const SwimState& state);

// A body axis with too few control points cannot carry a short wave: the
// wave measured on the swimming spine is longer than the gait's. Measured at
// the steady gait; when the two differ by more than kWavelengthTolerance,
// what the rig carries, and the fewest control points (up to
// kMostControlPoints) that carry the gait's wavelength within it (0: none do).
// A gait whose envelope moves the tail alone has no wave to measure: never a mismatch.
constexpr double kWavelengthTolerance = 0.10;
constexpr int kMostControlPoints = 15;
struct WaveMismatch {
  double asked = 0, measured = 0;  // body lengths
  int control_points = 0, enough = 0;
};
std::optional<WaveMismatch> wave_not_carried(const Rig& rig);

// Every edge of the mesh's triangles once, as (smaller, larger) vertex index.
std::vector<std::pair<std::uint32_t, std::uint32_t>> unique_edges(const Mesh& mesh);

// Arc length of a sampled spine between two stations, summed over 1024 chords.
double spine_length(const deform::SampledAxis& axis, double from, double to);

PoseStats measure_pose(const Rig& rig, const FishPose& pose,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

// The fins' own motion: `pose` against `still`, the same frame posed by a rig
// whose fins do not move (the body alone carries them). Root vertices are
// FinRig::roots.
FinStats measure_fins(const Rig& rig, const FishPose& pose, const FishPose& still);

}  // namespace finray::swim
