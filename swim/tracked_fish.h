// What a tracker recorded of a fish, brought to the times a shot asks for:
// each point's gaps bridged, smoothed over time, resampled (swim/track.h
// replays it). Pure numerics on the tracked points: no rig.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/vecmath.h"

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

// The median of `values` (0 when there are none).
double median(std::vector<double> values);
// The median time between tracked frames (0 for a single frame).
double frame_interval(std::span<const double> times);

}  // namespace finray::swim
