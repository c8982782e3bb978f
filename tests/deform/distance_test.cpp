#include "deform/distance.h"

#include <gtest/gtest.h>

#include <random>

namespace finray::deform {
namespace {

std::vector<Vec3d> random_polyline(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Vec3d> p;
  for (int i = 0; i < n; ++i) p.push_back({double(i) * 0.25, u(rng), u(rng)});
  return p;
}

void expect_edges_kept(std::span<const Vec3d> rest, std::span<const Vec3d> out) {
  for (std::size_t j = 0; j + 1 < rest.size(); ++j) {
    const double l0 = distance(rest[j], rest[j + 1]);
    EXPECT_NEAR(distance(out[j], out[j + 1]) / l0, 1.0, 1e-9) << "edge " << j;
  }
}

// Fig. 3.5's stages: after k steps the first k points of the walk (P_i, then
// toward the head, then toward the tail) are placed, each edge between two
// placed points has its rest length, and the rest have not moved.
TEST(DistancePreservation, StagesPlaceOnePointEachInWalkOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 6;
    const auto rest = random_polyline(rng, n);
    const std::size_t i = std::size_t(trial) % std::size_t(n);
    const Vec3d x{u(rng), u(rng), u(rng)};
    std::vector<std::size_t> order = {i};
    for (std::size_t j = i; j-- > 0;) order.push_back(j);
    for (std::size_t j = i + 1; j < std::size_t(n); ++j) order.push_back(j);
    const auto full = move_point_preserving_distances(rest, i, x);
    for (std::size_t k = 0; k <= std::size_t(n); ++k) {
      const auto stage = move_point_preserving_distances(rest, i, x, k);
      std::vector<bool> placed(n, false);
      for (std::size_t m = 0; m < k; ++m) placed[order[m]] = true;
      for (int j = 0; j < n; ++j) EXPECT_EQ(distance(stage[j], placed[j] ? full[j] : rest[j]), 0) << k << " " << j;
      for (int j = 0; j + 1 < n; ++j) {
        if (placed[j] && placed[j + 1]) {
          EXPECT_NEAR(distance(stage[j], stage[j + 1]), distance(rest[j], rest[j + 1]), 1e-9);
        }
      }
    }
    // One step moves P_i alone; the edges beside it stretch until the walk reaches them.
    const auto moved = move_point_preserving_distances(rest, i, x, 1);
    EXPECT_EQ(distance(moved[i], rest[i] + x), 0);
  }
}

TEST(DistancePreservation, ThesisSinglePointMoveKeepsEveryEdge) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 8;
    const auto rest = random_polyline(rng, n);
    const std::size_t i = std::size_t(trial) % std::size_t(n);
    const Vec3d x{u(rng), u(rng), u(rng)};
    const auto out = move_point_preserving_distances(rest, i, x);
    EXPECT_NEAR(distance(out[i], rest[i] + x), 0, 1e-15);  // the moved point goes where asked
    expect_edges_kept(rest, out);
    // Each other point lies on the ray from its placed neighbour toward its old position.
    for (std::size_t j = 0; j < rest.size(); ++j) {
      if (j == i) continue;
      const std::size_t k = j < i ? j + 1 : j - 1;
      const Vec3d d1 = normalize(out[j] - out[k]), d2 = normalize(rest[j] - out[k]);
      EXPECT_NEAR(dot(d1, d2), 1, 1e-9);
    }
  }
}

TEST(DistancePreservation, GeneralisationFromAnyAnchor) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    const auto rest = random_polyline(rng, 5);
    std::vector<Vec3d> targets = rest;
    for (Vec3d& t : targets) t += Vec3d{u(rng), u(rng), u(rng)};
    for (std::size_t anchor = 0; anchor < rest.size(); ++anchor) {
      const auto out = preserve_distances(rest, targets, anchor);
      EXPECT_EQ(out[anchor].x, targets[anchor].x);
      expect_edges_kept(rest, out);
    }
    // Unmoved targets change nothing.
    const auto same = preserve_distances(rest, rest, 2);
    for (std::size_t j = 0; j < rest.size(); ++j) EXPECT_NEAR(distance(same[j], rest[j]), 0, 1e-14);
  }
}

TEST(DistancePreservation, MatchesThesisWhenOnePointMoved) {
  std::mt19937 rng(9);
  const auto rest = random_polyline(rng, 6);
  std::vector<Vec3d> targets = rest;
  targets[3] += Vec3d{0.1, 0.3, -0.2};
  const auto a = preserve_distances(rest, targets, most_moved_point(rest, targets));
  const auto b = move_point_preserving_distances(rest, 3, {0.1, 0.3, -0.2});
  for (std::size_t j = 0; j < rest.size(); ++j) EXPECT_NEAR(distance(a[j], b[j]), 0, 1e-15);
}

TEST(DistancePreservation, TargetOnPlacedNeighbourFallsBackToRestDirection) {
  const std::vector<Vec3d> rest = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const std::vector<Vec3d> targets = {{0, 0, 0}, {0, 0, 0}, {2, 0, 0}};
  const auto out = preserve_distances(rest, targets, 0);
  expect_edges_kept(rest, out);
  for (const Vec3d& p : out) EXPECT_TRUE(std::isfinite(p.x));
}

TEST(DistancePreservation, BadInputIsAnError) {
  const std::vector<Vec3d> rest = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(preserve_distances(rest, std::vector<Vec3d>{{0, 0, 0}}, 0), std::invalid_argument);
  EXPECT_THROW(preserve_distances(rest, rest, 2), std::invalid_argument);
  EXPECT_THROW(move_point_preserving_distances(rest, 5, {}), std::invalid_argument);
  EXPECT_THROW(move_point_preserving_distances(rest, 1, {std::nan(""), 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace finray::deform
