// The school's space, for swim/school.cpp alone: a hashed uniform grid of
// the fish (FishGrid), the fish gathered per coarse cell (CellSums), and the
// closest points of two segments (the capsules' contacts).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/hash.h"
#include "core/lanes.h"
#include "core/vecmath.h"

namespace finray::swim::school_space {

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
  // Calls f(fish, near) for every occupied cell, in parallel over the cells:
  // `fish` the cell's own, `near` those of the cells next to it and of its
  // own (the cell's among them), in near()'s order.
  template <class F>
  void for_each_cell(F&& f) const {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs_.size() - 1, 8),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::vector<std::uint32_t> around;
                        for (std::size_t r = range.begin(); r != range.end(); ++r) {
                          around.clear();
                          near(cell_of(positions_[order_[runs_[r]]]), 1, [&](std::uint32_t j) { around.push_back(j); });
                          f(std::span<const std::uint32_t>(&order_[runs_[r]], runs_[r + 1] - runs_[r]),
                            std::span<const std::uint32_t>(around));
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

// Points as floats about an origin, for the neighbour loops, which run
// branch-free over them lanes::kWidth at a time: each list is padded to
// whole lanes with points so far away that no zone reaches them. About an
// origin in the neighbourhood, floats keep a school's offsets to a millionth
// of a body length however far from the world's origin it swims.
struct FloatPoints {
  static constexpr float kFar = 1e6f;  // metres from the origin: a pad
  Vec3d origin;
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
  void reset(Vec3d o) { origin = o, x.clear(), y.clear(), z.clear(); }
  Vec3f about(Vec3d p) const { return to_float(p - origin); }
  void add(Vec3d p) {
    const Vec3f r = about(p);
    x.push_back(r.x), y.push_back(r.y), z.push_back(r.z);
  }
  void pad() {
    for (auto* v : {&x, &y, &z}) v->resize(lanes::whole(v->size()), kFar);
  }
};

// The fish of each occupied cell of a grid, gathered: their centroid and
// count (open addressing, linear probing); and for each occupied cell, the
// occupied cells within `reach` cells of it, in a fixed order, their
// centroids about the cell's own (the pads' counts 0).
class CellSums {
 public:
  struct Gathered {
    FloatPoints centroids;
    std::vector<float> count;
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
      Gathered& g = around_[o];
      g.centroids.reset(home.sum / double(home.count));
      for (long dz = -reach; dz <= reach; ++dz)
        for (long dy = -reach; dy <= reach; ++dy)
          for (long dx = -reach; dx <= reach; ++dx)
            if (const Cell* n = find({c[0] + dx, c[1] + dy, c[2] + dz}))
              g.centroids.add(n->sum / double(n->count)), g.count.push_back(float(n->count));
      g.centroids.pad();
      g.count.resize(g.centroids.size(), 0.0f);
    });
  }
  // The occupied cells around the one holding p (p must be one of the positions).
  const Gathered& around(Vec3d p) const { return around_[std::size_t(find(GridKey::cell(p, cell_))->index)]; }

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
  std::vector<Gathered> around_;  // by occupied cell
};

// The closest points of segments [p0, p1] and [q0, q1] (Ericson,
// "Real-Time Collision Detection" §5.1.9), as parameters s, t in [0, 1].
inline void closest_parameters(Vec3d p0, Vec3d p1, Vec3d q0, Vec3d q1, double& s, double& t) {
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

// The same in float lanes, branch-free, for segments [0, d1] and [b, b + e]
// (each lane one segment b, e; d1 not a point): the parallel case by a
// threshold relative to the segments' lengths. A lane whose e is a point
// gives t = 0 and an s for it, as the scalar one does only up to rounding:
// the caller takes such lanes the scalar way.
struct FloatLanes3 {
  lanes::Floats x, y, z;
};
inline void closest_parameters(Vec3f d1, FloatLanes3 b, FloatLanes3 e, lanes::Floats& s, lanes::Floats& t) {
  using namespace lanes;
  constexpr float kParallelShare = 1e-6f;  // of |d1|² |e|²: below it, the segments are parallel
  const float a = dot(d1, d1);
  // r = 0 - b; Ericson's e = |e|², f = e·r, c = d1·r, b = d1·e.
  const Floats ee = e.x * e.x + e.y * e.y + e.z * e.z, f = -(e.x * b.x + e.y * b.y + e.z * b.z);
  const Floats c = -(d1.x * b.x + d1.y * b.y + d1.z * b.z), bb = d1.x * e.x + d1.y * e.y + d1.z * e.z;
  const Floats denom = a * ee - bb * bb;
  s = pick(denom > kParallelShare * a * ee, clamp01((bb * f - c * ee) / denom), Floats{});
  const Floats tt = pick(ee > 0.0f, (bb * s + f) / lanes::max(ee, splat(1e-30f)), Floats{});
  s = pick(tt < 0.0f, clamp01(-c / a), pick(tt > 1.0f, clamp01((bb - c) / a), s));
  t = clamp01(tt);
}

}  // namespace finray::swim::school_space
