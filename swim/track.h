// A tracked swim replayed (docs/tracks.md): what a tracker recorded of a
// fish, its trajectory or points along its midline frame by frame, brought
// to the shot's time (gaps bridged, smoothed, resampled), and the rig's body
// axis fitted to the midline at every sample so that the rendered body bends
// as the tracked one did. A trajectory is swum as a school's fish swims its
// track: the body laid along the path, the beat following the speed.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/vecmath.h"
#include "deform/bspline.h"
#include "swim/pose.h"
#include "swim/rig.h"
#include "swim/school.h"
#include "swim/tracked_fish.h"

namespace finray::swim {

// Fits the rig's body axis to a midline: the control points whose spine
// (sampled as the rig samples it) has each point's body station on the
// point, in least squares with a small bending penalty (so that fewer points
// than control points are enough), the curve's parameters corrected so that
// every station lies at its arc length along the fitted spine. The body's
// length is kept by the rig's binding (stations by arc length); a rig bound
// by parameter has its control polygon walked back to its rest edges.
class AxisFitter {
 public:
  // `stations`: per point, from the snout (0) to the tail tip (1).
  AxisFitter(const Rig& rig, std::span<const double> stations);
  // With `warm`, the curve parameters corrected after the last fit (points
  // a frame before, which move little) start this one, which then mostly
  // solves once instead of three times; it is left holding this fit's.
  std::vector<Vec3d> fit(std::span<const Vec3d> points, std::vector<double>* warm = nullptr) const;
  // The rest stations (arc length from the rest axis' start) of the points.
  const std::vector<double>& rest_stations() const { return sigma_; }

 private:
  static constexpr std::size_t kSamples = 32;  // of the fitted curve, for its arc length
  std::vector<Vec3d> solve(std::span<const double> t, std::span<const Vec3d> points) const;
  Vec3d curve_point(std::size_t sample, std::span<const Vec3d> p) const;
  // Each station's parameter on the spine of control points p, by its arc length.
  void reparametrise(std::span<const Vec3d> p, std::vector<double>& t) const;
  const Rig* rig_;
  std::vector<deform::BasisFunctions> samples_;  // the basis at the kSamples + 1 parameters
  std::vector<double> sigma_;  // the points' rest stations
  double axis_length_ = 0;
};

// A tracked swim brought to the rig: the body axis at every sample (a
// midline), or the fish's middle along its track (a trajectory).
struct TrackReplay {
  double start = 0, step = 1;  // seconds: the first sample's time, and between samples
  int control_points = 0;      // per sample: the fitted axis (0: a trajectory)
  std::vector<Vec3d> axis;     // [sample * control_points + i]
  SchoolTracks trajectory;     // a trajectory: the middle of the body, one fish
  // What was tracked, at the samples, to measure the replay against (stats):
  int points = 1;                // per sample
  std::vector<Vec3d> tracked;    // [sample * points + k]
  std::vector<double> stations;  // per point: arc length from the rest axis' start (a midline)
  TrackReport report;
  std::size_t samples() const { return points ? tracked.size() / std::size_t(points) : 0; }
};

// `fish` brought to the rig over the shot's `frames` at `frame_rate` (with a
// frame's shutter on either side), sampled at the shot's rate or the
// tracked one, whichever is finer.
TrackReplay make_replay(const Rig& rig, const TrackedFish& fish, int frames, double frame_rate,
                        const TrackOptions& options);

// The trajectory of each fish, as a school's tracks (its middle, heading from
// the motion or from the tracker where the fish is too slow to read it, speed
// and distance swum), sampled every `step` seconds over [start, end].
SchoolTracks trajectory_tracks(std::span<const TrackedFish> fish, double start, double end, double step,
                               const TrackOptions& options, std::vector<TrackReport>& reports);

// How far the posed body is from what was tracked at `time`: the RMS
// distance of the tracked points from the spine at their stations (a
// trajectory: of the tracked middle from the spine's), in body lengths.
double replay_error(const Rig& rig, const FishPose& pose, double time);

// The replay's body axis at `time` (between samples: linearly), for pose_into.
std::vector<Vec3d> replay_axis(const TrackReplay& replay, double time);
// The tracked points at `time`, [k].
std::vector<Vec3d> replay_tracked(const TrackReplay& replay, double time);

}  // namespace finray::swim
