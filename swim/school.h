// A school: many fish moving together by the zonal rules of Couzin, Krause,
// James, Ruxton & Franks 2002 ("Collective memory and spatial sorting in
// animal groups", J. Theor. Biol. 218:1), after Reynolds 1987: each fish
// turns away from neighbours too close, aligns with those near and turns
// toward those farther, sees only ahead of its blind angle and turns at a
// limited rate. Simulated with a fixed time step, deterministically from a
// seed whatever the thread count, in O(N) a step over a spatial grid. Each
// fish's track is then what it swims: its body laid along the track
// (school_swim.h), so it bends into its turns.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/vecmath.h"

namespace finray::swim {

// How the fish of a school move. Distances are in body lengths of the fish
// that looks (a small fish keeps closer than a large one), speeds in body
// lengths per second, angles in degrees.
struct SchoolBehaviour {
  // Zone radii: within `repulsion` a fish only turns away; out to
  // `orientation` it aligns with its neighbours; out to `attraction` it turns
  // toward them (toward their centroid, gathered per grid cell beyond the
  // orientation zone). A wide orientation zone makes a polarised school, a
  // narrow one a swarm (Couzin et al. 2002).
  double repulsion = 0.7, orientation = 2.5, attraction = 8;
  // While a neighbour is in the zone of repulsion, Couzin's fish only turns
  // away; ours also aligns, with this weight against the turn away (0: as
  // Couzin). Dense schools stay polarised (0.95 against 0.85 at 1.5 BL³ a fish).
  double crowded_alignment = 1;
  double field_of_view_deg = 270;  // neighbours in the blind cone behind are unseen
  double turn_rate_deg = 90;       // most a heading turns in a second
  double noise_deg = 4;            // standard deviation of the heading's random turn in a second
  double max_pitch_deg = 35;       // fish keep near level: headings climb or dive at most this
  double speed = 1.2;              // the mean cruising speed
  double speed_spread = 0.1;       // standard deviation of each fish's own cruising speed, a fraction of `speed`
  double speed_change = 1.0;       // body lengths/s² a fish speeds up or slows down at most
  // Escape: within flee_distance of a predator's surface a fish turns straight
  // away at flee_speed; it rejoins by attraction once out of reach.
  double flee_distance = 4;
  double flee_speed = 3.5;
  double flee_turn_rate_deg = 180;  // escapes turn faster than cruising does
};

// Where the fish are at the first frame: uniformly inside a box, a sphere,
// or a horizontal ring (a torus of round cross-section), heading
// `heading_deg` about +y (0 swims toward -x, as a single fish does), or
// around the ring. (A box or sphere starts the warmup as far behind, along
// the heading, as the warmup's swim at the mean speed takes it.)
enum class SchoolShape { box, sphere, ring };
struct SchoolStart {
  SchoolShape shape = SchoolShape::box;
  Vec3d centre = {0, 0, 0};  // metres
  Vec3d size = {2, 1, 2};  // box: its sides; sphere: size.x its diameter; ring: size.x its diameter, size.y the tube's
  double heading_deg = 0;
  double heading_spread_deg = 20;  // standard deviation of the start heading about it
};

// A milling school circles a vertical axis (Couzin's torus): fish are drawn
// toward a horizontal circle and along it, counter-clockwise seen from above.
struct Mill {
  Vec3d centre = {0, 0, 0};
  double radius = 2;      // metres
  double strength = 0.5;  // of the pull, against 1 for the school's own rules
};

// Something the fish keep away from: a sphere, still or moving along a
// polyline at a speed (a predator, which they flee), or still (a rock).
struct SchoolObstacle {
  std::vector<Vec3d> path;  // one point: it stands still; more: it moves along them
  bool closed = false;      // the path loops
  double speed = 0;         // metres per second along the path
  double radius = 0.3;      // metres
  bool predator = false;    // fish flee it (else they only steer around it)
  // Where it is at `time` seconds from the first frame.
  Vec3d position(double time) const;
};

// A fish as the simulation sees it: a capsule along its heading.
struct SchoolBody {
  double length = 1;    // metres, snout to tail
  double radius = 0.1;  // metres, of the capsule about its axis (the body's half-width, with the tail's sway)
};

struct SchoolSpec {
  std::vector<SchoolBody> bodies;  // one per fish
  SchoolStart start;
  SchoolBehaviour behaviour;
  std::vector<Mill> mill;  // none, or the one circle the school mills around
  std::vector<SchoolObstacle> obstacles;
  std::uint64_t seed = 1;
  double warmup = 6;       // seconds simulated before the first frame, so the school has formed
  double step = 1.0 / 48;  // seconds
  double history = 2;      // seconds of track kept before the first frame (the bodies lie along them)
};

// A fish at one step of the simulation.
struct SchoolFish {
  Vec3f position;      // the middle of its body, metres
  Vec3f heading;       // unit
  float speed = 0;     // metres per second
  float distance = 0;  // metres swum since the track began
};

// The school's tracks: every fish at every step from `history` seconds before
// the first frame to the end of the shot.
class SchoolTracks {
 public:
  SchoolTracks() = default;
  SchoolTracks(std::size_t fish, double start_time, double step) : fish_(fish), start_(start_time), step_(step) {}
  std::size_t fish_count() const { return fish_; }
  std::size_t steps() const { return fish_ ? samples_.size() / fish_ : 0; }
  double step() const { return step_; }
  double time_of(std::size_t step) const { return start_ + double(step) * step_; }
  const SchoolFish& at(std::size_t fish, std::size_t step) const { return samples_[step * fish_ + fish]; }
  std::span<const SchoolFish> step_samples(std::size_t step) const { return {samples_.data() + step * fish_, fish_}; }
  // Fish `fish` at `time` seconds from the first frame, between steps by
  // linear interpolation (heading renormalised); clamped to the tracks.
  SchoolFish at_time(std::size_t fish, double time) const;
  void append(std::span<const SchoolFish> step) { samples_.insert(samples_.end(), step.begin(), step.end()); }

 private:
  std::size_t fish_ = 0;
  double start_ = 0, step_ = 1;
  std::vector<SchoolFish> samples_;  // [step][fish]
};

// The school's tracks from spec.history seconds before the first frame to
// `end_time` seconds after it. Throws std::invalid_argument for a spec that
// is not one (no fish, a non-positive size or step, a zone inside the one
// before it).
SchoolTracks simulate_school(const SchoolSpec& spec, double end_time);

// The tracks with a fish more for each obstacle listed: where it is at each
// step, heading along its path at its speed (a predator drawn as a fish).
SchoolTracks with_obstacle_tracks(const SchoolSpec& spec, const SchoolTracks& tracks,
                                  std::span<const std::size_t> obstacles);

// Statistics of one step (docs/schools.md).
struct SchoolStats {
  double polarisation = 0;     // length of the mean unit heading: 1 all aligned, ~0 disordered
  double nearest_mean_bl = 0;  // mean nearest-neighbour distance (between middles), body lengths
  double nearest_min_bl = 0;   // the smallest of them
  double capsule_gap_min = 0;  // smallest gap between two body capsules, metres (negative: they overlap)
  double group_speed = 0;      // speed of the school's centroid, metres per second
  double mean_speed = 0;       // mean of the fish's own speeds, metres per second
  double milling = 0;          // |mean angular momentum about the centroid| / (r v): 1 a perfect mill
  Vec3d centroid;              // metres
};
// Of the school's own fish (spec.bodies), at one step of `tracks`; fish past
// them in the tracks (with_obstacle_tracks) are left out.
SchoolStats school_stats(const SchoolSpec& spec, const SchoolTracks& tracks, std::size_t step);

// The two ends of fish's capsule axis (snout, tail) for a fish at a step.
void capsule_ends(const SchoolFish& fish, const SchoolBody& body, Vec3d& snout, Vec3d& tail);
// The smallest distance between points of two different bodies (a school's
// deformed meshes), looked for within `reach` metres over a grid of that
// cell: `reach` when no two are nearer.
double closest_between_bodies(std::span<const std::vector<Vec3f>> bodies, double reach);
// The distance between segments [p0, p1] and [q0, q1].
double segment_distance(Vec3d p0, Vec3d p1, Vec3d q0, Vec3d q1);

}  // namespace finray::swim
