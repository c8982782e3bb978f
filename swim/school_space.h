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

}  // namespace finray::swim::school_space
