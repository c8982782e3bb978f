#include "swim/school.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/hash.h"
#include "swim/school_space.h"
#include "swim/school_state.h"

namespace finray::swim {
namespace {

using namespace school_space;

constexpr double kPiD = std::numbers::pi;
constexpr double kParallel = 1e-9;  // unit vectors whose cross product is shorter are parallel
constexpr double kNearlyUp = 0.9;   // a heading whose y is past this is too close to up to turn about it

double deg(double d) { return d * kPiD / 180; }

// A counter-based generator: the numbers of fish `fish` at step `step` depend
// on nothing else, so any thread order gives the same school.
class FishRandom {
 public:
  FishRandom(std::uint64_t seed, std::uint64_t fish, std::uint64_t step)
      : state_(mix64(seed ^ mix64(fish * 0x9E3779B97F4A7C15ull ^ mix64(step + 0x632BE59BD9B4E019ull)))) {}
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double gaussian() {  // Box-Muller
    const double u = std::max(uniform(), 1e-300), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * kPiD * v);
  }

 private:
  std::uint64_t next() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }
  std::uint64_t state_;
};

// The heading turned toward `desired` by at most `max_angle` radians, its
// pitch then limited.
Vec3d turn_toward(Vec3d heading, Vec3d desired, double max_angle, double max_pitch) {
  const double c = std::clamp(dot(heading, desired), -1.0, 1.0), angle = std::acos(c);
  Vec3d out = desired;
  if (angle > max_angle) {
    // Rotate in the plane of the two (any plane through the heading when they are opposite).
    Vec3d axis = cross(heading, desired);
    if (length(axis) < kParallel)  // about the world's up, or its x when the heading is near up
      axis = cross(heading, std::abs(heading.y) < kNearlyUp ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0});
    const Vec3d side = normalize(cross(normalize(axis), heading));
    out = heading * std::cos(max_angle) + side * std::sin(max_angle);
  }
  const double horizontal = std::hypot(out.x, out.z), pitch = std::atan2(out.y, horizontal);
  if (std::abs(pitch) > max_pitch) {
    const Vec3d level = horizontal > 1e-9 ? Vec3d{out.x / horizontal, 0, out.z / horizontal} : Vec3d{-1, 0, 0};
    out = level * std::cos(max_pitch) + Vec3d{0, std::copysign(std::sin(max_pitch), pitch), 0};
  }
  return normalize(out);
}

void check(const SchoolSpec& spec) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("school: " + what); };
  if (spec.bodies.empty()) fail("a school needs at least one fish");
  for (const SchoolBody& b : spec.bodies)
    if (!(b.length > 0) || !(b.radius >= 0)) fail("every fish needs a positive length");
  const SchoolBehaviour& k = spec.behaviour;
  if (!(k.repulsion > 0 && k.orientation >= k.repulsion && k.attraction >= k.orientation))
    fail("the zones must grow outward: repulsion > 0, orientation >= repulsion, attraction >= orientation");
  if (!(k.speed > 0) || !(k.flee_speed > 0)) fail("speeds must be positive");
  if (!(spec.step > 0) || !(spec.warmup >= 0) || !(spec.history >= 0)) fail("the step must be positive");
  if (!(spec.start.size.x > 0) || !(spec.start.size.y >= 0) || !(spec.start.size.z >= 0))
    fail("the start region needs a positive size");
  for (const SchoolObstacle& o : spec.obstacles)
    if (o.path.empty() || !(o.radius > 0)) fail("an obstacle needs a position and a positive radius");
}

// Where fish i starts.
Vec3d start_position(const SchoolStart& s, FishRandom& r) {
  for (;;) {
    const Vec3d u = {2 * r.uniform() - 1, 2 * r.uniform() - 1, 2 * r.uniform() - 1};
    switch (s.shape) {
      case SchoolShape::box:
        return s.centre + Vec3d{u.x * s.size.x, u.y * s.size.y, u.z * s.size.z} * 0.5;
      case SchoolShape::sphere:
        if (dot(u, u) <= 1) return s.centre + u * (0.5 * s.size.x);
        break;
      case SchoolShape::ring: {
        // A point of the torus: around the circle, then within the tube's disc.
        const double a = 2 * kPiD * r.uniform(), R = 0.5 * s.size.x, tube = 0.5 * std::max(s.size.y, 1e-6);
        if (u.x * u.x + u.y * u.y > 1) break;
        const double rho = R + u.x * tube;
        return s.centre + Vec3d{rho * std::cos(a), u.y * tube, rho * std::sin(a)};
      }
    }
  }
}

}  // namespace

Vec3d SchoolObstacle::position(double time) const {
  if (path.size() == 1 || speed <= 0) return path.front();
  std::vector<double> arc(path.size() + (closed ? 1 : 0), 0.0);
  for (std::size_t i = 1; i < arc.size(); ++i) arc[i] = arc[i - 1] + distance(path[i - 1], path[i % path.size()]);
  double d = std::max(0.0, speed * time);
  if (closed && arc.back() > 0) d -= arc.back() * std::floor(d / arc.back());
  if (d >= arc.back()) return closed ? path.front() : path.back();
  const std::size_t i = std::size_t(std::upper_bound(arc.begin(), arc.end(), d) - arc.begin()) - 1;
  const double f = (d - arc[i]) / std::max(arc[i + 1] - arc[i], 1e-300);
  return lerp(path[i], path[(i + 1) % path.size()], f);
}

SchoolTracks with_obstacle_tracks(const SchoolSpec& spec, const SchoolTracks& tracks,
                                  std::span<const std::size_t> obstacles) {
  const std::size_t n = tracks.fish_count();
  SchoolTracks out(n + obstacles.size(), tracks.time_of(0), tracks.step());
  std::vector<SchoolFish> row(n + obstacles.size());
  const double dt = tracks.step();
  for (std::size_t step = 0; step < tracks.steps(); ++step) {
    const std::span<const SchoolFish> fish = tracks.step_samples(step);
    std::copy(fish.begin(), fish.end(), row.begin());
    const double t = tracks.time_of(step);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const SchoolObstacle& ob = spec.obstacles.at(obstacles[k]);
      const Vec3d at = ob.position(t), ahead = ob.position(t + dt), behind = ob.position(t - dt);
      const double moved = distance(behind, ahead);
      // Standing still (before it sets off, or after it stops), it faces down its path.
      const Vec3d along = ob.path.size() > 1 ? ob.path[1] - ob.path[0] : Vec3d{-1, 0, 0};
      const Vec3d heading = moved > 1e-9 ? (ahead - behind) / moved : unit_or(along, {-1, 0, 0});
      const double speed = moved / (2 * dt);
      row[n + k] = {to_float(at), to_float(heading), float(speed), float(std::max(0.0, ob.speed * t))};
    }
    out.append(row);
  }
  return out;
}

void capsule_ends(const SchoolFish& f, const SchoolBody& b, Vec3d& snout, Vec3d& tail) {
  capsule_axis(to_double(f.position), to_double(f.heading), b, snout, tail);
}

double closest_between_bodies(std::span<const std::vector<Vec3f>> bodies, double reach) {
  std::vector<Vec3d> points;
  std::vector<std::uint32_t> owner;
  for (std::uint32_t b = 0; b < bodies.size(); ++b)
    for (const Vec3f& p : bodies[b]) points.push_back(to_double(p)), owner.push_back(b);
  const FishGrid grid(points, reach);
  double closest = reach;
  for (std::size_t i = 0; i < points.size(); ++i)
    grid.near(grid.cell_of(points[i]), 1, [&](std::uint32_t j) {
      if (owner[j] != owner[i]) closest = std::min(closest, distance(points[i], points[j]));
    });
  return closest;
}

double segment_distance(Vec3d p0, Vec3d p1, Vec3d q0, Vec3d q1) {
  double s, t;
  closest_parameters(p0, p1, q0, q1, s, t);
  return distance(lerp(p0, p1, s), lerp(q0, q1, t));
}

SchoolFish SchoolTracks::at_time(std::size_t fish, double time) const {
  const double x = std::clamp((time - start_) / step_, 0.0, double(steps() - 1));
  const std::size_t i = std::min(std::size_t(x), steps() - 1), j = std::min(i + 1, steps() - 1);
  const float f = float(x - double(i));
  const SchoolFish &a = at(fish, i), &b = at(fish, j);
  SchoolFish out;
  out.position = lerp(a.position, b.position, f);
  const Vec3f h = lerp(a.heading, b.heading, f);
  out.heading = length(h) > 0 ? normalize(h) : a.heading;
  out.speed = a.speed + (b.speed - a.speed) * f;
  out.distance = a.distance + (b.distance - a.distance) * f;
  return out;
}

namespace {

// The simulation's own tuning, beside SchoolBehaviour's, each with its reason.
// Each fish's cruising speed is drawn about the school's, kept within these shares of it.
constexpr double kSlowestCruise = 0.5, kFastestCruise = 1.5;
constexpr double kSpurt = 1.5;  // a fish's speed over its cruise, at most, for the reach of what may touch
// That reach's margin for the passes' pushes, a share of the longest fish.
constexpr double kTouchMargin = 0.1;
// The zone of repulsion reaches along the heading to this share of the two
// fish's lengths added (half of it and a tenth): a fish in file ahead or
// behind is too close before its body meets this one's.
constexpr double kFileReach = 0.55;
// The coarse grid's cells, a share of the attraction zone's radius: the zone
// is gathered per cell, their centroids standing for their fish.
constexpr double kCoarseCell = 0.5;
// A still obstacle ahead within this many body lengths of its surface is steered round.
constexpr double kAvoidLengths = 2;
constexpr double kCoincident = 1e-9;  // metres: two fish this close have no direction between them

// Where the fish are and head before the warmup (SchoolStart).
SchoolState start_school(const SchoolSpec& spec, double mean_length) {
  const SchoolBehaviour& k = spec.behaviour;
  const std::size_t n = spec.bodies.size();
  SchoolState s{std::vector<Vec3d>(n), std::vector<Vec3d>(n), std::vector<double>(n), std::vector<double>(n),
                std::vector<double>(n, 0.0)};
  for (std::size_t i = 0; i < n; ++i) {
    FishRandom r(spec.seed, i, std::uint64_t(-1));
    s.x[i] = start_position(spec.start, r);
    if (spec.start.shape == SchoolShape::ring) {  // around the ring, counter-clockwise from above
      const Vec3d radial = s.x[i] - spec.start.centre, along = normalize(Vec3d{radial.z, 0, -radial.x});
      const double a = deg(spec.start.heading_spread_deg * r.gaussian());
      s.h[i] = {along.x * std::cos(a) + along.z * std::sin(a), 0, -along.x * std::sin(a) + along.z * std::cos(a)};
    } else {  // 0 swims toward -x, turning about +y
      const double heading = deg(spec.start.heading_deg + spec.start.heading_spread_deg * r.gaussian());
      s.h[i] = {-std::cos(heading), 0, std::sin(heading)};
    }
    if (spec.start.shape != SchoolShape::ring && spec.mill.empty())  // the warmup's swim ends where the start says
      s.x[i] += Vec3d{std::cos(deg(spec.start.heading_deg)), 0, -std::sin(deg(spec.start.heading_deg))} *
                (k.speed * mean_length * spec.warmup);
    s.cruise[i] =
        k.speed * spec.bodies[i].length * std::clamp(1 + k.speed_spread * r.gaussian(), kSlowestCruise, kFastestCruise);
    s.v[i] = s.cruise[i];
  }
  return s;
}

// What every step reads: the spec's limits per step, and the grids' reaches.
struct StepLimits {
  double longest = 0, mean_length = 0;
  double cos_blind, max_turn, max_flee_turn, max_pitch, noise;
  // The fine grid reaches every fish within the orientation zone and every
  // one whose capsule may touch by the step's end (`touch`: the longest
  // fish's length and `slack`, what two fish swim in a step and a margin);
  // the coarse one gathers the attraction zone.
  double slack, touch, fine, coarse;
};

StepLimits step_limits(const SchoolSpec& spec, const SchoolState& s, double longest, double mean_length) {
  const SchoolBehaviour& k = spec.behaviour;
  const double dt = spec.step;
  StepLimits l{.longest = longest, .mean_length = mean_length};
  l.cos_blind = std::cos(deg(0.5 * k.field_of_view_deg));
  l.max_turn = deg(k.turn_rate_deg) * dt, l.max_flee_turn = deg(k.flee_turn_rate_deg) * dt;
  l.max_pitch = deg(k.max_pitch_deg);
  l.noise = deg(k.noise_deg) * std::sqrt(dt);
  double fastest = 0;
  for (std::size_t i = 0; i < spec.bodies.size(); ++i)
    fastest = std::max({fastest, kSpurt * s.cruise[i], k.flee_speed * spec.bodies[i].length});
  l.slack = 2 * fastest * dt + kTouchMargin * l.longest;
  l.touch = l.longest + l.slack;
  l.fine = std::max(l.longest * k.orientation, l.touch);
  l.coarse = l.longest * k.attraction * kCoarseCell;
  return l;
}

// What a fish's neighbours ask of it, zone by zone (Couzin et al. 2002):
// away from those too close, along with those near, toward those further.
struct Zones {
  Vec3d away, align, toward;
  bool crowded = false, aligned = false, attracted = false;
};

// The fish near a cell, gathered once for the neighbour loops of all the
// cell's fish (FishGrid::for_each_cell): where they are, about the cell's
// first fish, their headings and lengths, in whole lanes (the pads far away,
// with no id).
struct Neighbours {
  static constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> ids;
  FloatPoints at;
  std::vector<float> hx, hy, hz, length;
  void gather(std::span<const std::uint32_t> near, const SchoolState& s, const SchoolSpec& spec) {
    const std::size_t n = near.size(), padded = lanes::whole(n);
    at.reset(s.x[near.front()]);
    // Written in place rather than by FloatPoints::add and pad: the
    // push_backs cost the 10,000-fish step 5-8 % (build/bench/school_bench).
    for (auto* v : {&at.x, &at.y, &at.z}) v->assign(padded, FloatPoints::kFar);
    for (auto* v : {&hx, &hy, &hz, &length}) v->assign(padded, 0.0f);
    ids.assign(padded, kNone);
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint32_t j = near[c];
      const Vec3f p = at.about(s.x[j]);
      ids[c] = j, at.x[c] = p.x, at.y[c] = p.y, at.z[c] = p.z;
      hx[c] = float(s.h[j].x), hy[c] = float(s.h[j].y), hz[c] = float(s.h[j].z);
      length[c] = float(spec.bodies[j].length);
    }
  }
};

// One step of the school's behaviour, fish by fish.
class SchoolStep {
 public:
  SchoolStep(const SchoolSpec& spec, const StepLimits& limits, const SchoolState& s, const ObstaclesNow& obstacles)
      : spec_(spec), k_(spec.behaviour), l_(limits), s_(s), obstacles_(obstacles) {}

  // The zones of fish i from the fish around it (the fine grid's) and the
  // coarse cells beyond; the fish whose capsules may touch listed in `touch`
  // (their count returned in `touching`, which may pass kContacts).
  Zones zones(std::size_t i, const Neighbours& around, const CellSums& gather, std::uint32_t* touch,
              std::uint32_t& touching) const {
    Zones z{{}, s_.h[i], {}};
    touching = 0;
    neighbours_zones(i, around, z, [&](std::uint32_t j) {
      if (touching < kContacts) touch[touching] = j;
      ++touching;
    });
    attraction(i, gather.around(s_.x[i]), z);
    return z;
  }

  // The heading the zones ask for: away (still aligning) when crowded, else
  // along and toward, each alone or half and half.
  Vec3d desired_heading(std::size_t i, const Zones& z) const {
    const Vec3d hi = s_.h[i];
    if (z.crowded) return unit_or(unit_or(z.away, hi) + unit_or(z.align, hi) * k_.crowded_alignment, hi);
    if (z.aligned && z.attracted) return unit_or(0.5 * (unit_or(z.align, hi) + unit_or(z.toward, hi)), hi);
    if (z.aligned) return unit_or(z.align, hi);
    if (z.attracted) return unit_or(z.toward, hi);
    return hi;
  }

  // A milling school's pull toward its circle and along it (Mill).
  Vec3d mill(std::size_t i, Vec3d desired) const {
    const Mill& m = spec_.mill.front();
    Vec3d radial = s_.x[i] - m.centre;
    radial.y = 0;
    const double rho = length(radial);
    if (rho <= kCoincident) return desired;
    const Vec3d out = radial / rho, along = {out.z, 0, -out.x};  // counter-clockwise from above
    const Vec3d pull = along - out * std::clamp((rho - m.radius) / std::max(m.radius, kCoincident), -1.0, 1.0) -
                       Vec3d{0, std::clamp((s_.x[i].y - m.centre.y) / spec_.bodies[i].length, -1.0, 1.0), 0};
    return unit_or(desired + unit_or(pull, along) * m.strength, desired);
  }

  // The heading and speed the obstacles ask for: a predator near is fled,
  // a still obstacle ahead steered round.
  struct Course {
    Vec3d desired;
    double speed;
    bool fleeing = false;
  };
  Course avoid_obstacles(std::size_t i, const Zones& z, Vec3d desired) const {
    const double L = spec_.bodies[i].length;
    const Vec3d hi = s_.h[i];
    Course c{desired, s_.cruise[i]};
    for (std::size_t o = 0; o < spec_.obstacles.size(); ++o) {
      const SchoolObstacle& ob = spec_.obstacles[o];
      const Vec3d r = s_.x[i] - obstacles_.at[o];
      const double d = length(r), gap = d - ob.radius;
      // A moving predator that has gone past (the fish a body length
      // behind it) is no longer fled: the school closes up behind it.
      const Vec3d way = obstacles_.way[o];
      const bool passed = dot(r, way) < -(ob.radius + L);
      if (ob.predator && gap < k_.flee_distance * L && !passed) {
        // Escape: away from it and out of its way, to the side of its
        // line of motion the fish is on (the "fountain effect" of
        // schools attacked: Hall, Wardle & MacLennan 1986, Mar. Biol. 91:143),
        // but not into a neighbour.
        const Vec3d aside = r - way * dot(r, way);
        Vec3d flee =
            unit_or(unit_or(r, hi) + unit_or(aside, unit_or(r, hi)) + c.desired * (gap / (k_.flee_distance * L)) +
                        (z.crowded ? unit_or(z.away, hi) : Vec3d{}),
                    hi);
        // A dart to the side, not a U-turn: a fish keeps its way along its
        // own heading, so that the school, once past, rejoins.
        if (dot(flee, hi) < 0) flee = unit_or(flee - hi * dot(flee, hi), flee);
        c.desired = flee;
        c.speed = std::max(c.speed, k_.flee_speed * L);
        c.fleeing = true;
      } else if (!ob.predator && gap < kAvoidLengths * L && dot(r, hi) < 0) {  // ahead: steer round it
        c.desired = unit_or(c.desired + unit_or(r, hi) * (kAvoidLengths - std::max(gap, 0.0) / L), c.desired);
      }
    }
    return c;
  }

  // Fish i's heading, speed and place after the step: the course turned to
  // at most the turn rate, a random turn added first, the speed changed at
  // most by speed_change.
  void integrate(std::size_t i, Course c, long step, SchoolState& next) const {
    const double L = spec_.bodies[i].length, dt = spec_.step;
    FishRandom rnd(spec_.seed, i, std::uint64_t(step));
    c.desired = unit_or(c.desired + Vec3d{rnd.gaussian(), rnd.gaussian(), rnd.gaussian()} * l_.noise, c.desired);
    next.h[i] = turn_toward(s_.h[i], c.desired, c.fleeing ? l_.max_flee_turn : l_.max_turn, l_.max_pitch);
    const double dv = std::clamp(c.speed - s_.v[i], -k_.speed_change * L * dt, k_.speed_change * L * dt);
    next.v[i] = s_.v[i] + dv;
    next.x[i] = s_.x[i] + next.h[i] * (next.v[i] * dt);
  }

 private:
  // Repulsion and orientation from the fish around i, in float lanes
  // (branch-free: every pair is weighed, and masks pick what each adds).
  // The zone of repulsion is seen all round, and stretched along the
  // heading; the zone of orientation only outside the blind cone behind.
  // Calls touched(j) for each fish j whose capsule may touch i's by the
  // step's end (their middles within half their two lengths and the step's
  // slack: pair_push's reach), in the neighbours' order.
  template <class F>
  void neighbours_zones(std::size_t i, const Neighbours& around, Zones& z, F&& touched) const {
    using namespace lanes;
    const float L = float(spec_.bodies[i].length), rr = float(k_.repulsion) * L, ro = float(k_.orientation) * L;
    const float file_share = float(kFileReach);
    const float file_reach =
        file_share * (L + float(l_.longest));  // the zone of repulsion's reach along the heading, at most
    const float slack = float(l_.slack), touch = 0.5f * (L + float(l_.longest)) + slack;
    const Floats cut = splat(std::max({ro * ro, file_reach * file_reach, touch * touch}));
    const Floats coincident = splat(float(kCoincident));
    const Floats rr2 = splat(rr * rr), ro2 = splat(ro * ro), cos_blind = splat(float(l_.cos_blind));
    const Vec3f p = around.at.about(s_.x[i]), h = to_float(s_.h[i]);
    const Mask self = Mask{} + int(i);
    // The offsets to the fish of the lanes from c, and which of them are others.
    auto offsets = [&](std::size_t c, Floats& rx, Floats& ry, Floats& rz, Mask& other) {
      rx = load(&around.at.x[c]) - p.x, ry = load(&around.at.y[c]) - p.y, rz = load(&around.at.z[c]) - p.z;
      Mask id;
      std::memcpy(&id, &around.ids[c], sizeof id);
      other = id != self;
      return rx * rx + ry * ry + rz * rz;
    };
    Floats ax{}, ay{}, az{}, gx{}, gy{}, gz{};
    Mask crowded{}, aligned{};
    // A block of lanes at a time, first the runs of lanes with a fish that
    // reaches a zone or may touch, listed without a branch (most runs of
    // most cells' fish have none, and a branch on each mispredicted as
    // often as not), then those runs alone, in order: the same sums as
    // weighing every run, bit for bit.
    constexpr std::size_t kBlock = 64 * kWidth;
    std::uint32_t in_reach[kBlock / kWidth];
    for (std::size_t block = 0; block < around.ids.size(); block += kBlock) {
      const std::size_t end = std::min(around.ids.size(), block + kBlock);
      std::size_t runs = 0;
      for (std::size_t c = block; c < end; c += kWidth) {
        Floats rx, ry, rz;
        Mask other;
        const Floats d2 = offsets(c, rx, ry, rz, other);
        in_reach[runs] = std::uint32_t(c);
        runs += any((d2 < cut) & other);
      }
      for (std::size_t r = 0; r < runs; ++r) {
        const std::size_t c = in_reach[r];
        Floats rx, ry, rz;
        Mask other;
        const Floats d2 = offsets(c, rx, ry, rz, other);
        const Mask near = (d2 < cut) & other;
        const Floats lengths = L + load(&around.length[c]);  // the two fish's
        const Floats touch_reach = 0.5f * lengths + slack;
        for_each_set((d2 <= touch_reach * touch_reach) & other, [&](std::size_t l) { touched(around.ids[c + l]); });
        const Floats d = lanes::sqrt(d2), along = rx * h.x + ry * h.y + rz * h.z;
        const Floats file = lanes::max(splat(rr), file_share * lengths);
        // Inside the zone of repulsion stretched along the heading to `file`:
        // d2 - along² + along² rr² / file² < rr², by file² (no division).
        const Floats file2 = file * file;
        const Mask apart = near & (d >= coincident);  // two fish in one place have no direction between them
        const Mask away = apart & ((d2 - along * along) * file2 + along * along * rr2 < rr2 * file2);
        const Mask align = apart & ~away & (d2 < ro2) & (along >= cos_blind * d);
        if (any(away)) {
          const Floats inv = pick(away, 1.0f / lanes::max(d, coincident), Floats{});
          ax -= rx * inv, ay -= ry * inv, az -= rz * inv;
        }
        gx += pick(align, load(&around.hx[c]), Floats{}), gy += pick(align, load(&around.hy[c]), Floats{});
        gz += pick(align, load(&around.hz[c]), Floats{});
        crowded |= away, aligned |= align;
      }
    }
    z.away += Vec3d{sum(ax), sum(ay), sum(az)}, z.align += Vec3d{sum(gx), sum(gy), sum(gz)};
    z.crowded = any(crowded), z.aligned = any(aligned);
  }

  // Attraction: the seen part of the school beyond the orientation zone, per
  // coarse cell (each weighed by its count), in float lanes.
  void attraction(std::size_t i, const CellSums::Gathered& cells, Zones& z) const {
    using namespace lanes;
    const float L = float(spec_.bodies[i].length);
    const Floats ro = splat(float(k_.orientation) * L), ra = splat(float(k_.attraction) * L);
    const Floats cos_blind = splat(float(l_.cos_blind));
    const Vec3f p = cells.centroids.about(s_.x[i]), h = to_float(s_.h[i]);
    Floats tx{}, ty{}, tz{};
    Mask attracted{};
    for (std::size_t c = 0; c < cells.centroids.size(); c += kWidth) {
      const Floats rx = load(&cells.centroids.x[c]) - p.x, ry = load(&cells.centroids.y[c]) - p.y,
                   rz = load(&cells.centroids.z[c]) - p.z;
      const Floats d = lanes::sqrt(rx * rx + ry * ry + rz * rz), count = load(&cells.count[c]);
      const Mask toward = (d >= ro) & (d < ra) & (rx * h.x + ry * h.y + rz * h.z >= cos_blind * d) & (count > 0.0f);
      const Floats w = pick(toward, count / lanes::max(d, ro), Floats{});
      tx += rx * w, ty += ry * w, tz += rz * w;
      attracted |= toward;
    }
    z.toward += Vec3d{sum(tx), sum(ty), sum(tz)}, z.attracted = any(attracted);
  }

  const SchoolSpec& spec_;
  const SchoolBehaviour& k_;
  const StepLimits& l_;
  const SchoolState& s_;
  const ObstaclesNow& obstacles_;
};

ObstaclesNow obstacles_at(const SchoolSpec& spec, double time) {
  ObstaclesNow o{std::vector<Vec3d>(spec.obstacles.size()), std::vector<Vec3d>(spec.obstacles.size())};
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    o.at[i] = spec.obstacles[i].position(time);
    o.way[i] = unit_or(spec.obstacles[i].position(time + spec.step) - o.at[i], {});
  }
  return o;
}

}  // namespace

SchoolTracks simulate_school(const SchoolSpec& spec, double end_time) {
  check(spec);
  const std::size_t n = spec.bodies.size();
  const double dt = spec.step;
  const long first = -long(std::ceil((spec.warmup + spec.history) / dt));  // steps before the first frame
  const long keep_from = -long(std::ceil(spec.history / dt));
  const long last = long(std::ceil(std::max(0.0, end_time) / dt)) + 1;
  double longest = 0, mean_length = 0;
  for (const SchoolBody& b : spec.bodies) longest = std::max(longest, b.length), mean_length += b.length / double(n);
  SchoolState s = start_school(spec, mean_length), next = s;
  const StepLimits limits = step_limits(spec, s, longest, mean_length);
  const int attraction_cells = int(std::ceil(limits.longest * spec.behaviour.attraction / limits.coarse));

  SchoolTracks tracks(n, double(keep_from) * dt, dt);
  std::vector<SchoolFish> row(n);
  std::vector<std::uint32_t> contacts(n * kContacts), contact_count(n);
  for (long step = first; step < last; ++step) {
    const double time = double(step) * dt;
    if (step >= keep_from) {
      for (std::size_t i = 0; i < n; ++i)
        row[i] = {to_float(s.x[i]), to_float(s.h[i]), float(s.v[i]), float(s.swum[i])};
      tracks.append(row);
    }
    const FishGrid grid(s.x, limits.fine);
    const CellSums gather(s.x, limits.coarse, attraction_cells);
    const ObstaclesNow obstacles = obstacles_at(spec, time);
    const SchoolStep behaviour(spec, limits, s, obstacles);
    grid.for_each_cell([&](std::span<const std::uint32_t> cell, std::span<const std::uint32_t> near) {
      thread_local Neighbours around;
      around.gather(near, s, spec);
      for (const std::uint32_t i : cell) {
        const Zones z = behaviour.zones(i, around, gather, &contacts[i * kContacts], contact_count[i]);
        Vec3d desired = behaviour.desired_heading(i, z);
        if (!spec.mill.empty() && !z.crowded) desired = behaviour.mill(i, desired);
        behaviour.integrate(i, behaviour.avoid_obstacles(i, z, desired), step - first, next);
      }
    });
    std::swap(s.h, next.h), std::swap(s.v, next.v), std::swap(s.x, next.x);
    for (std::size_t i = 0; i < n; ++i) s.swum[i] += s.v[i] * dt;
    separate_bodies(spec, limits.mean_length, obstacles, grid, contacts, contact_count, s);
  }
  return tracks;
}

}  // namespace finray::swim
