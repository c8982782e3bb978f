// A tracked swim replayed (docs/tracks.md): what a tracker recorded of a
// fish, its trajectory or points along its midline frame by frame, brought
// to the shot's time (gaps bridged, smoothed, resampled), and the rig's body
// axis fitted to the midline at every sample so that the rendered body bends
// as the tracked one did. A trajectory is swum as a school's fish swims its
// track: the body laid along the path, the beat following the speed.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/vecmath.h"
#include "swim/pose.h"
#include "swim/rig.h"
#include "swim/school.h"

namespace finray::swim {

// One fish as a tracker saw it, in the world: metres, seconds from the shot's first frame.
struct TrackedFish {
  std::string id;
  std::vector<double> times;  // per tracked frame, increasing
  int points = 1;             // per frame: 1 the fish's middle (a trajectory), more its midline from snout to tail
  std::vector<Vec3d> positions;  // [frame * points + k]; NaN where the tracker lost the point
  std::vector<Vec3d> headings;   // per frame, unit, where the tracker gave one (else empty; NaN: not given then)
  // Per point of a midline, its place along the body from the snout (0) to the
  // tail tip (1); empty: from the points' own median spacing (midline_stations).
  std::vector<double> stations;
  std::size_t frames() const { return times.size(); }
};

struct TrackOptions {
  // Seconds: σ of the Gaussian that smooths each point over time (0: not
  // smoothed; negative: half a tracked frame, which takes a tracker's
  // frame-to-frame jitter down by a quarter and keeps 95 % of a beat sampled
  // ten times a cycle).
  double smooth = -1;
  double long_gap = 0.25;  // seconds: a gap longer than this is reported
};

// What bringing a track to the shot found, for the warnings.
struct TrackReport {
  std::size_t points = 0, missing = 0;  // tracked points in all, and those missing and bridged
  double longest_gap = 0;               // seconds: the longest run of one point missing
  double longest_gap_at = 0;            // seconds: where it began
  double start = 0, end = 0;            // the tracked time range
  double median_length = 0;             // metres: the midline's median length over the frames (0: a trajectory)
};

// The places of a midline's points along the body, snout 0 to tail tip 1:
// their chords' median lengths over the frames, summed and normalised.
// Throws std::invalid_argument for a midline that never has all its points.
std::vector<double> midline_stations(const TrackedFish& fish);

// Every point of `fish` at each of `times`, [time * points + k]: each point's
// gaps bridged by a straight line in time, the point smoothed over time, then
// interpolated at the times (clamped to the tracked range). Throws
// std::invalid_argument for a point never seen, or times not increasing.
std::vector<Vec3d> resample(const TrackedFish& fish, std::span<const double> times, const TrackOptions& options,
                            TrackReport& report);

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
  std::vector<Vec3d> fit(std::span<const Vec3d> points) const;
  // The rest stations (arc length from the rest axis' start) of the points.
  const std::vector<double>& rest_stations() const { return sigma_; }

 private:
  std::vector<Vec3d> solve(std::span<const double> t, std::span<const Vec3d> points) const;
  const Rig* rig_;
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
