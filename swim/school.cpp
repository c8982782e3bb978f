#include "swim/school.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/hash.h"

namespace finray::swim {
namespace {

constexpr double kPiD = std::numbers::pi;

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

Vec3d unit_or(Vec3d v, Vec3d fallback) {
  const double l = length(v);
  return l > 1e-12 ? v / l : fallback;
}

// A grid cell's integer coordinates and their packed key (21 bits each).
struct GridKey {
  static std::array<long, 3> cell(Vec3d p, double size) {
    return {long(std::floor(p.x / size)), long(std::floor(p.y / size)), long(std::floor(p.z / size))};
  }
  static std::uint64_t key(std::array<long, 3> c) {
    auto part = [](long v) { return std::uint64_t(v + (1l << 20)) & ((1ull << 21) - 1); };
    return part(c[0]) | part(c[1]) << 21 | part(c[2]) << 42;
  }
  static std::uint64_t of(Vec3d p, double size) { return key(cell(p, size)); }
  static std::size_t hash(std::uint64_t k) { return std::size_t(mix64(k)); }  // every bit of k reaches the low bits
};

// A uniform grid over the fish, hashed so that only occupied cells cost
// memory: built in O(N) by a counting sort of the fish by bucket, then by
// cell within a bucket (a bucket may hold fish of several cells), so that
// each cell's fish are one run, in index order.
class FishGrid {
 public:
  FishGrid(std::span<const Vec3d> positions, double cell) : cell_(cell), positions_(positions) {
    std::size_t size = 1;
    while (size < 2 * positions.size()) size *= 2;
    mask_ = size - 1;
    keys_.resize(positions.size());
    start_.assign(size + 1, 0);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      keys_[i] = key(cell_of(positions[i]));
      ++start_[bucket(keys_[i]) + 1];
    }
    for (std::size_t b = 0; b < size; ++b) start_[b + 1] += start_[b];
    order_.resize(positions.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < positions.size(); ++i) order_[fill[bucket(keys_[i])]++] = std::uint32_t(i);
    for (std::size_t b = 0; b < size; ++b)
      if (start_[b + 1] - start_[b] > 1)
        std::stable_sort(order_.begin() + start_[b], order_.begin() + start_[b + 1],
                         [&](std::uint32_t x, std::uint32_t y) { return keys_[x] < keys_[y]; });
    for (std::uint32_t n = 0; n < order_.size(); ++n)
      if (n == 0 || keys_[order_[n]] != keys_[order_[n - 1]]) runs_.push_back(n);
    runs_.push_back(std::uint32_t(order_.size()));
  }

  std::array<long, 3> cell_of(Vec3d p) const { return GridKey::cell(p, cell_); }
  // Calls f(j) for every fish in the cells within `reach` cells of c, in a fixed order.
  template <class F>
  void near(std::array<long, 3> c, int reach, F&& f) const {
    for (long dz = -reach; dz <= reach; ++dz)
      for (long dy = -reach; dy <= reach; ++dy)
        for (long dx = -reach; dx <= reach; ++dx) {
          const std::uint64_t k = key({c[0] + dx, c[1] + dy, c[2] + dz});
          const std::size_t b = bucket(k);
          for (std::uint32_t n = start_[b]; n < start_[b + 1]; ++n)
            if (keys_[order_[n]] == k) f(order_[n]);
        }
  }
  // The fish near a cell, gathered for the neighbour loops: their ids, in
  // near()'s order, and where they are, by coordinate (contiguous, so that
  // the distances to all of them vectorise).
  struct Near {
    std::vector<std::uint32_t> ids;
    std::vector<double> x, y, z;
    std::vector<double> d2;  // squared distances from the fish looking (distances_from)
    std::size_t size() const { return ids.size(); }
    Vec3d at(std::size_t c) const { return {x[c], y[c], z[c]}; }
    void distances_from(Vec3d p) {
      d2.resize(ids.size());
      const double *px = x.data(), *py = y.data(), *pz = z.data();
      double* out = d2.data();
      for (std::size_t c = 0; c < ids.size(); ++c) {
        const double dx = px[c] - p.x, dy = py[c] - p.y, dz = pz[c] - p.z;
        out[c] = dx * dx + dy * dy + dz * dz;
      }
    }
  };
  // Calls f(i, near) for every fish i, in parallel over the cells: `near`
  // holds the fish of the cells next to i's and of its own (i among them),
  // gathered once for all the fish of a cell.
  template <class F>
  void for_each_with_neighbours(F&& f) const {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, runs_.size() - 1, 8), [&](const tbb::blocked_range<std::size_t>& range) {
          Near around;
          for (std::size_t r = range.begin(); r != range.end(); ++r) {
            around.ids.clear(), around.x.clear(), around.y.clear(), around.z.clear();
            near(cell_of(positions_[order_[runs_[r]]]), 1, [&](std::uint32_t j) {
              const Vec3d p = positions_[j];
              around.ids.push_back(j), around.x.push_back(p.x), around.y.push_back(p.y), around.z.push_back(p.z);
            });
            for (std::uint32_t n = runs_[r]; n < runs_[r + 1]; ++n) f(std::size_t(order_[n]), around);
          }
        });
  }

 private:
  static std::uint64_t key(std::array<long, 3> c) { return GridKey::key(c); }
  std::size_t bucket(std::uint64_t k) const { return GridKey::hash(k) & mask_; }
  double cell_;
  std::span<const Vec3d> positions_;
  std::size_t mask_ = 0;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> start_, order_, runs_;  // runs_: where each cell's fish begin in order_, then the end
};

// The fish of each occupied cell of a grid, gathered: their centroid and
// count (open addressing, linear probing); and for each occupied cell, the
// occupied cells within `reach` cells of it, in a fixed order.
class CellSums {
 public:
  struct Gathered {
    Vec3d centroid;
    double count = 0;
  };
  CellSums(std::span<const Vec3d> positions, double cell, int reach) : cell_(cell) {
    std::size_t size = 16;
    while (size < 2 * positions.size()) size *= 2;
    table_.resize(size);
    for (const Vec3d& p : positions) {
      Cell& c = slot(GridKey::cell(p, cell_));
      c.sum += p, ++c.count;
    }
    std::vector<std::size_t> occupied;
    for (std::size_t i = 0; i < table_.size(); ++i)
      if (table_[i].key != kEmpty) table_[i].index = int(occupied.size()), occupied.push_back(i);
    around_.resize(occupied.size());
    tbb::parallel_for(std::size_t(0), occupied.size(), [&](std::size_t o) {
      const Cell& home = table_[occupied[o]];
      const std::array<long, 3> c = home.coords;
      for (long dz = -reach; dz <= reach; ++dz)
        for (long dy = -reach; dy <= reach; ++dy)
          for (long dx = -reach; dx <= reach; ++dx)
            if (const Cell* n = find({c[0] + dx, c[1] + dy, c[2] + dz}))
              around_[o].push_back({n->sum / double(n->count), double(n->count)});
    });
  }
  // The occupied cells around the one holding p (p must be one of the positions).
  std::span<const Gathered> around(Vec3d p) const { return around_[std::size_t(find(GridKey::cell(p, cell_))->index)]; }

 private:
  struct Cell {
    std::uint64_t key = kEmpty;
    std::array<long, 3> coords{};
    Vec3d sum;
    int count = 0, index = -1;
  };
  static constexpr std::uint64_t kEmpty = ~0ull;
  const Cell* find(std::array<long, 3> c) const {
    const std::uint64_t k = GridKey::key(c);
    for (std::size_t i = GridKey::hash(k) & (table_.size() - 1);; i = (i + 1) & (table_.size() - 1)) {
      if (table_[i].key == k) return &table_[i];
      if (table_[i].key == kEmpty) return nullptr;
    }
  }
  Cell& slot(std::array<long, 3> c) {
    const std::uint64_t k = GridKey::key(c);
    for (std::size_t i = GridKey::hash(k) & (table_.size() - 1);; i = (i + 1) & (table_.size() - 1))
      if (table_[i].key == k || table_[i].key == kEmpty) {
        table_[i].key = k, table_[i].coords = c;
        return table_[i];
      }
  }
  double cell_;
  std::vector<Cell> table_;
  std::vector<std::vector<Gathered>> around_;  // by occupied cell
};

// The closest points of segments [p0, p1] and [q0, q1] (Ericson,
// "Real-Time Collision Detection" §5.1.9), as parameters s, t in [0, 1].
void closest_parameters(Vec3d p0, Vec3d p1, Vec3d q0, Vec3d q1, double& s, double& t) {
  const Vec3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  if (a <= 1e-18 && e <= 1e-18) {
    s = t = 0;
    return;
  }
  if (a <= 1e-18) {
    s = 0, t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = dot(d1, r);
  if (e <= 1e-18) {
    t = 0, s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = dot(d1, d2), denom = a * e - b * b;
  s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
  else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
}

// The heading turned toward `desired` by at most `max_angle` radians, its
// pitch then limited.
Vec3d turn_toward(Vec3d heading, Vec3d desired, double max_angle, double max_pitch) {
  const double c = std::clamp(dot(heading, desired), -1.0, 1.0), angle = std::acos(c);
  Vec3d out = desired;
  if (angle > max_angle) {
    // Rotate in the plane of the two (any plane through the heading when they are opposite).
    Vec3d axis = cross(heading, desired);
    if (length(axis) < 1e-9) axis = cross(heading, std::abs(heading.y) < 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0});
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

// The ends of the axis of a body's capsule about its middle, along its
// heading: the capsule's round ends reach the snout and the tail.
void capsule_axis(Vec3d middle, Vec3d heading, const SchoolBody& b, Vec3d& snout, Vec3d& tail) {
  const double half = std::max(0.0, 0.5 * b.length - b.radius);
  snout = middle + heading * half, tail = middle - heading * half;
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

SchoolTracks simulate_school(const SchoolSpec& spec, double end_time) {
  check(spec);
  const SchoolBehaviour& k = spec.behaviour;
  const std::size_t n = spec.bodies.size();
  const double dt = spec.step;
  const long first = -long(std::ceil((spec.warmup + spec.history) / dt));  // steps before the first frame
  const long keep_from = -long(std::ceil(spec.history / dt));
  const long last = long(std::ceil(std::max(0.0, end_time) / dt)) + 1;
  double longest = 0, mean_length = 0;
  for (const SchoolBody& b : spec.bodies) longest = std::max(longest, b.length), mean_length += b.length / double(n);

  // The state: positions and headings (double while simulating), each fish's own cruising speed.
  std::vector<Vec3d> x(n), h(n), x_next(n), h_next(n), push(n);
  std::vector<double> v(n), v_next(n), cruise(n), swum(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    FishRandom r(spec.seed, i, std::uint64_t(-1));
    x[i] = start_position(spec.start, r);
    if (spec.start.shape == SchoolShape::ring) {  // around the ring, counter-clockwise from above
      const Vec3d radial = x[i] - spec.start.centre, along = normalize(Vec3d{radial.z, 0, -radial.x});
      const double a = deg(spec.start.heading_spread_deg * r.gaussian());
      h[i] = {along.x * std::cos(a) + along.z * std::sin(a), 0, -along.x * std::sin(a) + along.z * std::cos(a)};
    } else {  // 0 swims toward -x, turning about +y
      const double heading = deg(spec.start.heading_deg + spec.start.heading_spread_deg * r.gaussian());
      h[i] = {-std::cos(heading), 0, std::sin(heading)};
    }
    if (spec.start.shape != SchoolShape::ring && spec.mill.empty())  // the warmup's swim ends where the start says
      x[i] += Vec3d{std::cos(deg(spec.start.heading_deg)), 0, -std::sin(deg(spec.start.heading_deg))} *
              (k.speed * mean_length * spec.warmup);
    cruise[i] = k.speed * spec.bodies[i].length * std::clamp(1 + k.speed_spread * r.gaussian(), 0.5, 1.5);
    v[i] = cruise[i];
  }

  const double cos_blind = std::cos(deg(0.5 * k.field_of_view_deg));
  const double max_turn = deg(k.turn_rate_deg) * dt, max_flee_turn = deg(k.flee_turn_rate_deg) * dt;
  const double max_pitch = deg(k.max_pitch_deg);
  const double noise = deg(k.noise_deg) * std::sqrt(dt);
  // The fine grid reaches every fish within the orientation zone and every
  // one whose capsule may touch by the step's end (`touch_reach`: the
  // longest fish's length, what two fish swim in a step and a margin for the
  // passes' pushes); the coarse one gathers the attraction zone.
  double fastest = 0;
  for (std::size_t i = 0; i < n; ++i)
    fastest = std::max({fastest, 1.5 * cruise[i], k.flee_speed * spec.bodies[i].length});
  const double touch_reach = longest + 2 * fastest * dt + 0.1 * longest;
  const double fine = std::max(longest * k.orientation, touch_reach);
  const double coarse = longest * k.attraction * 0.5;

  SchoolTracks tracks(n, double(keep_from) * dt, dt);
  std::vector<SchoolFish> row(n);
  constexpr std::size_t kContacts = 24;  // each fish's neighbours whose capsules may touch
  constexpr int kMaxPasses = 8;          // of pushing capsules apart, a step
  std::vector<char> moved(n);            // by the last pass
  std::vector<std::uint32_t> contacts(n * kContacts), contact_count(n);
  for (long step = first; step < last; ++step) {
    const double time = double(step) * dt;
    if (step >= keep_from) {
      for (std::size_t i = 0; i < n; ++i) row[i] = {to_float(x[i]), to_float(h[i]), float(v[i]), float(swum[i])};
      tracks.append(row);
    }
    const FishGrid grid(x, fine);
    // The attraction zone's fish, gathered per coarse cell.
    const int reach = int(std::ceil(longest * k.attraction / coarse));
    const CellSums gather(x, coarse, reach);
    std::vector<Vec3d> obstacle_at(spec.obstacles.size()), obstacle_way(spec.obstacles.size());
    for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
      obstacle_at[o] = spec.obstacles[o].position(time);
      obstacle_way[o] = unit_or(spec.obstacles[o].position(time + dt) - obstacle_at[o], {});  // zero when still
    }

    grid.for_each_with_neighbours([&](std::size_t i, FishGrid::Near& around) {
      const double L = spec.bodies[i].length;
      const double rr = k.repulsion * L, ro = k.orientation * L, ra = k.attraction * L;
      auto seen = [&](Vec3d r, double d) { return dot(r, h[i]) >= cos_blind * d; };
      Vec3d away{}, align = h[i], toward{};
      bool crowded = false, aligned = false;
      const Vec3d xi = x[i];
      around.distances_from(xi);
      std::uint32_t* touch = &contacts[i * kContacts];
      std::uint32_t touching = 0;
      const double file_reach = 0.55 * (L + longest);  // the zone of repulsion's reach along the heading, at most
      const double nearest_cut = std::max({ro * ro, touch_reach * touch_reach, file_reach * file_reach});
      for (std::size_t c = 0; c < around.size(); ++c) {
        const double d2 = around.d2[c];
        if (d2 >= nearest_cut) continue;  // most of them: neither zone nor touch
        const std::uint32_t j = around.ids[c];
        if (j == i) continue;
        if (d2 <= touch_reach * touch_reach) {
          if (touching < kContacts) touch[touching] = j;
          ++touching;
        }
        const Vec3d r = around.at(c) - xi;
        const double d = std::sqrt(d2);
        if (d < 1e-9) continue;
        // The zone of repulsion is seen all round, and stretched along the
        // heading to a body length and a tenth: a fish in file ahead or
        // behind is too close before its body meets this one's.
        const double along = dot(r, h[i]), file = std::max(rr, 0.55 * (L + spec.bodies[j].length));
        const double stretched2 = d2 - along * along + along * along * (rr * rr) / (file * file);
        if (stretched2 < rr * rr) {
          away -= r / d, crowded = true;
        } else if (d2 < ro * ro && seen(r, d)) {
          align += h[j], aligned = true;
        }
      }
      // Attraction: the seen part of the school beyond the orientation zone, per coarse cell.
      bool attracted = false;
      for (const CellSums::Gathered& cell : gather.around(x[i])) {
        const Vec3d r = cell.centroid - x[i];
        const double d = length(r);
        if (d >= ro && d < ra && seen(r, d)) toward += r * (cell.count / d), attracted = true;
      }

      Vec3d desired = h[i];
      if (crowded) desired = unit_or(unit_or(away, h[i]) + unit_or(align, h[i]) * k.crowded_alignment, h[i]);
      else if (aligned && attracted) desired = unit_or(0.5 * (unit_or(align, h[i]) + unit_or(toward, h[i])), h[i]);
      else if (aligned) desired = unit_or(align, h[i]);
      else if (attracted) desired = unit_or(toward, h[i]);

      if (!spec.mill.empty() && !crowded) {
        const Mill& m = spec.mill.front();
        Vec3d radial = x[i] - m.centre;
        radial.y = 0;
        const double rho = length(radial);
        if (rho > 1e-9) {
          const Vec3d out = radial / rho, along = {out.z, 0, -out.x};  // counter-clockwise from above
          const Vec3d pull = along - out * std::clamp((rho - m.radius) / std::max(m.radius, 1e-9), -1.0, 1.0) -
                             Vec3d{0, std::clamp((x[i].y - m.centre.y) / L, -1.0, 1.0), 0};
          desired = unit_or(desired + unit_or(pull, along) * m.strength, desired);
        }
      }

      double target_speed = cruise[i];
      bool fleeing = false;
      for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
        const SchoolObstacle& ob = spec.obstacles[o];
        const Vec3d r = x[i] - obstacle_at[o];
        const double d = length(r), gap = d - ob.radius;
        // A moving predator that has gone past (the fish a body length
        // behind it) is no longer fled: the school closes up behind it.
        const Vec3d way = obstacle_way[o];
        const bool passed = dot(r, way) < -(ob.radius + L);
        if (ob.predator && gap < k.flee_distance * L && !passed) {
          // Escape: away from it and out of its way, to the side of its
          // line of motion the fish is on (the "fountain effect" of
          // schools attacked: Hall, Wardle & MacLennan 1986, Mar. Biol. 91:143),
          // but not into a neighbour.
          const Vec3d aside = r - way * dot(r, way);
          Vec3d flee = unit_or(unit_or(r, h[i]) + unit_or(aside, unit_or(r, h[i])) +
                                   desired * (gap / (k.flee_distance * L)) + (crowded ? unit_or(away, h[i]) : Vec3d{}),
                               h[i]);
          // A dart to the side, not a U-turn: a fish keeps its way along its
          // own heading, so that the school, once past, rejoins.
          if (dot(flee, h[i]) < 0) flee = unit_or(flee - h[i] * dot(flee, h[i]), flee);
          desired = flee;
          target_speed = std::max(target_speed, k.flee_speed * L);
          fleeing = true;
        } else if (!ob.predator && gap < 2 * L && dot(r, h[i]) < 0) {  // ahead: steer round it
          desired = unit_or(desired + unit_or(r, h[i]) * (2 - std::max(gap, 0.0) / L), desired);
        }
      }

      // Noise: a random turn of the desired heading.
      FishRandom rnd(spec.seed, i, std::uint64_t(step - first));
      desired = unit_or(desired + Vec3d{rnd.gaussian(), rnd.gaussian(), rnd.gaussian()} * noise, desired);
      h_next[i] = turn_toward(h[i], desired, fleeing ? max_flee_turn : max_turn, max_pitch);
      const double dv = std::clamp(target_speed - v[i], -k.speed_change * L * dt, k.speed_change * L * dt);
      v_next[i] = v[i] + dv;
      x_next[i] = x[i] + h_next[i] * (v_next[i] * dt);
      contact_count[i] = touching;
    });
    std::swap(h, h_next), std::swap(v, v_next), std::swap(x, x_next);
    for (std::size_t i = 0; i < n; ++i) swum[i] += v[i] * dt;

    // Bodies apart: a few Jacobi passes push overlapping capsules (and
    // capsules in an obstacle) apart along the line of their closest points,
    // each fish looking only at the neighbours the behaviour's loop listed.
    auto push_on = [&](std::size_t i, std::span<const std::uint32_t> near) {
      Vec3d a0, a1, p{};
      capsule_axis(x[i], h[i], spec.bodies[i], a0, a1);
      for (const std::uint32_t j : near) {
        const double reach = 0.5 * (spec.bodies[i].length + spec.bodies[j].length);
        if (j == i || dot(x[i] - x[j], x[i] - x[j]) > reach * reach) continue;
        Vec3d b0, b1;
        capsule_axis(x[j], h[j], spec.bodies[j], b0, b1);
        double s, t;
        closest_parameters(a0, a1, b0, b1, s, t);
        const Vec3d pa = lerp(a0, a1, s), pb = lerp(b0, b1, t);
        const double d = distance(pa, pb), need = spec.bodies[i].radius + spec.bodies[j].radius;
        if (d < need) p += unit_or(pa - pb, unit_or(x[i] - x[j], Vec3d{0, 1, 0})) * (0.5 * (need - d));
      }
      for (std::size_t o = 0; o < spec.obstacles.size(); ++o) {
        const Vec3d c = obstacle_at[o];
        double s, t;
        closest_parameters(a0, a1, c, c, s, t);
        const Vec3d pa = lerp(a0, a1, s);
        const double d = distance(pa, c), need = spec.obstacles[o].radius + spec.bodies[i].radius;
        if (d < need) p += unit_or(pa - c, Vec3d{0, 1, 0}) * (need - d);
      }
      return p;
    };
    // Passes go on until no fish is pushed by more than 0.2 % of a body
    // length (a fleeing school needs several), at most kMaxPasses.
    // After the first pass only fish that moved, or have a neighbour that
    // did, can be pushed again: the others' push was 0 (they did not move)
    // and nothing around them changed (obstacles stand still between
    // passes), so they are skipped.
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        const std::uint32_t* mine = &contacts[i * kContacts];
        const std::uint32_t count = contact_count[i];
        if (pass > 0 && count <= kContacts && !moved[i] &&
            std::none_of(mine, mine + count, [&](std::uint32_t j) { return moved[j] != 0; })) {
          push[i] = {};
        } else if (count <= kContacts) {
          push[i] = push_on(i, {mine, count});
        } else {  // crowded past the list: the grid again (its cells are far wider than a step)
          std::vector<std::uint32_t> around;
          grid.near(grid.cell_of(x[i]), 1, [&](std::uint32_t j) { around.push_back(j); });
          push[i] = push_on(i, around);
        }
      });
      double most = 0;
      for (std::size_t i = 0; i < n; ++i) {
        moved[i] = push[i].x != 0 || push[i].y != 0 || push[i].z != 0;
        x[i] += push[i], most = std::max(most, length(push[i]));
      }
      if (most < 2e-3 * mean_length) break;
    }
  }
  return tracks;
}

SchoolStats school_stats(const SchoolSpec& spec, const SchoolTracks& tracks, std::size_t step) {
  const std::size_t n = spec.bodies.size();  // the school's own fish: any after them are not counted
  if (tracks.fish_count() < n) throw std::invalid_argument("school_stats: the tracks have fewer fish than the spec");
  const std::span<const SchoolFish> now = tracks.step_samples(step).first(n);
  SchoolStats s;
  Vec3d heading{}, centroid{};
  double longest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    heading += to_double(now[i].heading);
    centroid += to_double(now[i].position);
    s.mean_speed += now[i].speed;
    longest = std::max(longest, spec.bodies[i].length);
  }
  s.polarisation = length(heading) / double(n);
  s.centroid = centroid / double(n);
  s.mean_speed /= double(n);
  if (step > 0) {
    Vec3d before{};
    for (const SchoolFish& f : tracks.step_samples(step - 1).first(n)) before += to_double(f.position);
    s.group_speed = distance(s.centroid, before / double(n)) / tracks.step();
  }
  Vec3d momentum{};
  for (const SchoolFish& f : now) {
    const Vec3d r = to_double(f.position) - s.centroid;
    if (length(r) > 1e-9) momentum += cross(r / length(r), to_double(f.heading));
  }
  s.milling = length(momentum) / double(n);

  std::vector<Vec3d> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = to_double(now[i].position);
  const FishGrid grid(x, 1.5 * longest);
  s.nearest_min_bl = std::numeric_limits<double>::infinity();
  s.capsule_gap_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n && n > 1; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    Vec3d a0, a1;
    capsule_ends(now[i], spec.bodies[i], a0, a1);
    auto visit = [&](std::uint32_t j) {
      if (j == i) return;
      nearest = std::min(nearest, distance(x[i], x[j]));
      Vec3d b0, b1;
      capsule_ends(now[j], spec.bodies[j], b0, b1);
      s.capsule_gap_min =
          std::min(s.capsule_gap_min, segment_distance(a0, a1, b0, b1) - spec.bodies[i].radius - spec.bodies[j].radius);
    };
    grid.near(grid.cell_of(x[i]), 1, visit);
    if (!std::isfinite(nearest))  // alone in its neighbourhood: look at every fish
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) nearest = std::min(nearest, distance(x[i], x[j]));
    s.nearest_mean_bl += nearest / spec.bodies[i].length;
    s.nearest_min_bl = std::min(s.nearest_min_bl, nearest / spec.bodies[i].length);
  }
  if (n > 1) s.nearest_mean_bl /= double(n);
  else s.nearest_min_bl = s.capsule_gap_min = 0;
  return s;
}

}  // namespace finray::swim
