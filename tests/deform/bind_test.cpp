#include "deform/bind.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "deform/axis_fixtures.h"
#include "test_meshes.h"

namespace finray::deform {
namespace {

using finray::testing::test_point_sets;
using testing::rotate;
using testing::test_axes;

constexpr Stations kModes[] = {Stations::parameter, Stations::arc_length};

struct Deformed {
  std::vector<Vec3f> positions, normals;
};

Deformed deform(const SampledAxis& rest, const SampledAxis& moved, const Binding& b,
                const finray::testing::NamedPoints& set) {
  Deformed d{std::vector<Vec3f>(set.positions.size()), std::vector<Vec3f>(set.positions.size())};
  deform_mesh(rest, moved, b, set.positions, set.normals, d.positions, d.normals);
  return d;
}

// Issue 3: within 1e-5 of the body length (1 m here).
TEST(Bind, UnchangedAxisReconstructsEveryVertex) {
  for (Stations mode : kModes)
    for (const auto& a : test_axes()) {
      const SampledAxis axis = sample_axis(make_control_axis(a.points), {.stations = mode});
      for (const auto& set : test_point_sets())
        for (OutsidePolicy policy : {OutsidePolicy::carry_rigidly, OutsidePolicy::exclude}) {
          const Binding b = bind_to_axis(axis, set.positions, policy);
          const Deformed d = deform(axis, axis, b, set);
          for (std::size_t i = 0; i < d.positions.size(); ++i) {
            ASSERT_NEAR(distance(d.positions[i], set.positions[i]), 0, 1e-6f) << a.name << "/" << set.name << " " << i;
            ASSERT_NEAR(distance(d.normals[i], set.normals[i]), 0, 1e-5f);
          }
        }
    }
}

TEST(Bind, ClosestPointIsGlobalAndPerpendicularInside) {
  for (Stations mode : kModes)
    for (const auto& a : test_axes()) {
      const ControlAxis exact = make_control_axis(a.points);
      const SampledAxis axis = sample_axis(exact, {.stations = mode});
      for (const auto& set : test_point_sets()) {
        const Binding b = bind_to_axis(axis, set.positions);
        for (std::size_t i = 0; i < set.positions.size(); i += 5) {
          const BoundVertex& v = b.vertices[i];
          const Vec3d p = to_double(set.positions[i]);
          const double d = distance(to_double(eval_sampled(axis, v.station).origin), p);
          // No point of the exact curve is nearer, beyond the sampling's 1e-7.
          const double nearest = distance(eval_point(exact, closest_parameter(exact, p)), p);
          ASSERT_LE(d, nearest + 1e-6) << a.name << "/" << set.name << " vertex " << i;
          const bool inside = !std::binary_search(b.outside.begin(), b.outside.end(), std::uint32_t(i));
          if (inside) {
            EXPECT_LE(std::abs(v.w), 1e-3 * d + 1e-6);  // (3.1): MP ⟂ e1 up to the sampling
          }
        }
      }
    }
}

TEST(Bind, SampledReconstructionMatchesExactEquation32) {
  // Parameter stations: the station is t, and (3.2) can be evaluated exactly.
  const auto axes = test_axes();
  const ControlAxis rest = make_control_axis(axes[0].points);
  const SampledAxis rest_s = sample_axis(rest, {.stations = Stations::parameter});
  for (const auto& a : axes) {
    const ControlAxis moved = remake_control_axis(rest, a.points);
    const SampledAxis moved_s = sample_axis_like(rest_s, moved);
    for (const auto& set : test_point_sets()) {
      const Binding b = bind_to_axis(rest_s, set.positions);
      const Deformed d = deform(rest_s, moved_s, b, set);
      for (std::size_t i = 0; i < d.positions.size(); ++i) {
        const BoundVertex& v = b.vertices[i];
        const Frame f = eval_frame(moved, v.station);
        const Vec3d exact = eval_point(moved, v.station) + f.e1 * v.w + f.e2 * v.u + f.e3 * v.v;
        ASSERT_NEAR(distance(to_double(d.positions[i]), exact), 0, 1e-6) << a.name << "/" << set.name;
      }
    }
  }
}

TEST(Bind, RigidAxisMotionMovesMeshRigidly) {
  const Vec3d k = normalize(Vec3d{1, 2, 3});
  const double angle = 1.1;
  const Vec3d shift{2, 0, -1};
  for (Stations mode : kModes)
    for (const auto& a : test_axes()) {
      const ControlAxis axis = make_control_axis(a.points);
      const SampledAxis rest = sample_axis(axis, {.stations = mode});
      std::vector<Vec3d> moved;
      for (const Vec3d& p : a.points) moved.push_back(rotate(p, k, angle) + shift);
      const SampledAxis moved_s =
          sample_axis_like(rest, remake_control_axis(axis, moved, {.up = rotate({0, 1, 0}, k, angle)}));
      for (const auto& set : test_point_sets()) {
        const Binding b = bind_to_axis(rest, set.positions);
        const Deformed d = deform(rest, moved_s, b, set);
        for (std::size_t i = 0; i < d.positions.size(); ++i) {
          const Vec3f expect = to_float(rotate(to_double(set.positions[i]), k, angle) + shift);
          ASSERT_NEAR(distance(d.positions[i], expect), 0, 4e-6f) << a.name << "/" << set.name;
          ASSERT_NEAR(distance(d.normals[i], to_float(rotate(to_double(set.normals[i]), k, angle))), 0, 1e-5f);
        }
      }
    }
}

TEST(Bind, OutsideVerticesFollowThePolicy) {
  const ControlAxis axis = make_control_axis(test_axes()[0].points);  // x from -0.52 to 0.5
  const SampledAxis rest = sample_axis(axis);
  const std::vector<Vec3f> pts = {{-0.6f, 0.1f, 0}, {0, 0.1f, 0}, {0.55f, 0, 0.1f}};
  const Binding carried = bind_to_axis(rest, pts, OutsidePolicy::carry_rigidly);
  const Binding excluded = bind_to_axis(rest, pts, OutsidePolicy::exclude);
  EXPECT_EQ(carried.outside, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_NEAR(carried.station_min, carried.station_max, 1e-12);  // only the middle vertex is inside
  EXPECT_NEAR(carried.station_min, 0.52, 1e-6);

  // Move the whole axis up by 1: carried vertices follow, excluded stay.
  std::vector<Vec3d> up = axis.points;
  for (Vec3d& p : up) p.y += 1;
  const SampledAxis moved = sample_axis_like(rest, remake_control_axis(axis, up));
  std::vector<Vec3f> a(3), b(3);
  deform_positions(moved, carried, pts, a);
  deform_positions(moved, excluded, pts, b);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(distance(a[i], pts[i] + Vec3f{0, 1, 0}), 0, 1e-6f);
  EXPECT_EQ(b[0], pts[0]);
  EXPECT_NEAR(b[1].y, pts[1].y + 1, 1e-6f);
  EXPECT_EQ(b[2], pts[2]);
}

TEST(Bind, WeightsBlendRestAndDeformed) {
  const ControlAxis axis = make_control_axis(test_axes()[0].points);
  const SampledAxis rest = sample_axis(axis);
  std::vector<Vec3d> up = axis.points;
  for (Vec3d& p : up) p.y += 1;
  const SampledAxis moved = sample_axis_like(rest, remake_control_axis(axis, up));
  const std::vector<Vec3f> pts = {{0, 0.1f, 0}, {0.2f, 0, 0.1f}, {-0.3f, 0, -0.1f}};
  const std::vector<float> w = {0, 0.5f, 1};
  std::vector<Vec3f> out(3);
  deform_positions(moved, bind_to_axis(rest, pts), pts, out, w);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(out[i].y, pts[i].y + w[i], 1e-6f);
}

TEST(Bind, RebindAtStationsKeepsStationsAndTakesNewPositions) {
  const ControlAxis axis = make_control_axis(test_axes()[1].points);
  const SampledAxis rest = sample_axis(axis);
  const auto set = test_point_sets()[2];
  Binding b = bind_to_axis(rest, set.positions);
  std::vector<Vec3f> moved = set.positions;
  const std::vector<std::uint32_t> some = {3, 10, 200};
  for (std::uint32_t i : some) moved[i] += Vec3f{0.01f, -0.02f, 0.015f};
  const Binding before = b;
  rebind_at_stations(rest, b, some, moved);
  std::vector<Vec3f> out(moved.size());
  deform_positions(rest, b, moved, out);  // unchanged axis: reproduces the moved positions
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(b.vertices[i].station, before.vertices[i].station);
    EXPECT_NEAR(distance(out[i], moved[i]), 0, 1e-6f) << i;
  }
}

TEST(Bind, DeterministicWhateverTheThreadCount) {
  const SampledAxis axis = sample_axis(make_control_axis(test_axes()[2].points));
  const fish::FishModel tuna = fish::make_tuna({1.0f, 160, 64});
  const Binding many = bind_to_axis(axis, tuna.mesh.positions);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Binding single = bind_to_axis(axis, tuna.mesh.positions);
  for (std::size_t i = 0; i < many.vertices.size(); ++i) {
    ASSERT_EQ(many.vertices[i].station, single.vertices[i].station);
    ASSERT_EQ(many.vertices[i].u, single.vertices[i].u);
  }
}

TEST(Bind, TiesBreakTowardTheSmallerStation) {
  // A U-shaped curve symmetric about x = 0: the point on the symmetry axis,
  // above the opening, is equally far from both arms.
  const ControlAxis u =
      make_control_axis({{-1, 1, 0}, {-1, -1, 0}, {0, -1.5, 0}, {1, -1, 0}, {1, 1, 0}}, {.up = {0, 0, 1}});
  const std::vector<Vec3f> p = {{0, 2, 0}};
  for (Stations mode : kModes) {
    const SampledAxis axis = sample_axis(u, {.stations = mode});
    const double s = bind_to_axis(axis, p).vertices[0].station;
    EXPECT_LT(s, 0.5 * axis.last_station());
    EXPECT_EQ(bind_to_axis(axis, p).vertices[0].station, s);
  }
  EXPECT_LT(closest_parameter(u, {0, 2, 0}), 0.5);
}

TEST(Bind, BadInputIsAnError) {
  const SampledAxis axis = sample_axis(make_control_axis(test_axes()[0].points));
  EXPECT_THROW(bind_to_axis(axis, std::vector<Vec3f>{{std::nanf(""), 0, 0}}), std::invalid_argument);
  const std::vector<Vec3f> one = {{0, 0.1f, 0}};
  const Binding b = bind_to_axis(axis, one);
  std::vector<Vec3f> out(2);
  EXPECT_THROW(deform_positions(axis, b, std::vector<Vec3f>{{0, 0, 0}, {1, 1, 1}}, out), std::invalid_argument);
  std::vector<Vec3f> out1(1);
  EXPECT_THROW(deform_positions(axis, b, one, out1, std::vector<float>{0.5f, 0.5f}), std::invalid_argument);
  EXPECT_THROW(sample_axis(make_control_axis(test_axes()[0].points), {.samples = 4}), std::invalid_argument);
}

}  // namespace
}  // namespace finray::deform
