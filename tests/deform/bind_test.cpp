#include "deform/bind.h"

#include <gtest/gtest.h>

#include "deform/axis_fixtures.h"
#include "test_meshes.h"

namespace finray::deform {
namespace {

using finray::testing::test_point_sets;
using testing::rotate;
using testing::test_axes;

TEST(Bind, UnchangedAxisReconstructsEveryVertex) {
  for (const auto& a : test_axes()) {
    const ControlAxis axis = make_control_axis(a.points);
    for (const auto& set : test_point_sets()) {
      for (OutsidePolicy policy : {OutsidePolicy::carry_rigidly, OutsidePolicy::exclude}) {
        const Binding b = bind_to_axis(axis, set.positions, set.normals, policy);
        std::vector<Vec3f> p, n;
        deform_mesh(axis, b, set.positions, set.normals, p, n);
        for (std::size_t i = 0; i < p.size(); ++i) {
          ASSERT_NEAR(distance(p[i], set.positions[i]), 0, 1e-6f) << a.name << "/" << set.name << " vertex " << i;
          ASSERT_NEAR(distance(n[i], set.normals[i]), 0, 1e-5f);
        }
      }
    }
  }
}

TEST(Bind, ClosestPointIsGlobalAndPerpendicularInside) {
  for (const auto& a : test_axes()) {
    const ControlAxis axis = make_control_axis(a.points);
    for (const auto& set : test_point_sets()) {
      const Binding b = bind_to_axis(axis, set.positions);
      for (std::size_t i = 0; i < set.positions.size(); i += 7) {
        const BoundVertex& v = b.vertices[i];
        const Vec3d p = to_double(set.positions[i]);
        const double d = distance(eval_point(axis, v.t), p);
        for (int k = 0; k <= 2000; ++k)  // no curve point is nearer
          ASSERT_GE(distance(eval_point(axis, k / 2000.0), p), d - 1e-9) << a.name << "/" << set.name;
        if (!v.outside && v.t > 0 && v.t < 1) {
          EXPECT_NEAR(v.local.x, 0, 1e-9);  // (3.1): MP ⟂ e1
        }
      }
    }
  }
}

TEST(Bind, RigidAxisMotionMovesMeshRigidly) {
  const Vec3d k = normalize(Vec3d{1, 2, 3});
  const double angle = 1.1;
  const Vec3d shift{2, 0, -1};
  for (const auto& a : test_axes()) {
    const ControlAxis axis = make_control_axis(a.points);
    std::vector<Vec3d> moved;
    for (const Vec3d& p : a.points) moved.push_back(rotate(p, k, angle) + shift);
    const AxisOptions options{.up = rotate({0, 1, 0}, k, angle)};
    const ControlAxis axis2 = remake_control_axis(axis, moved, options);
    for (const auto& set : test_point_sets()) {
      const Binding b = bind_to_axis(axis, set.positions, set.normals);
      std::vector<Vec3f> p, n;
      deform_mesh(axis2, b, set.positions, set.normals, p, n);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3f expect = to_float(rotate(to_double(set.positions[i]), k, angle) + shift);
        ASSERT_NEAR(distance(p[i], expect), 0, 2e-6f) << a.name << "/" << set.name;
        ASSERT_NEAR(distance(n[i], to_float(rotate(to_double(set.normals[i]), k, angle))), 0, 1e-5f);
      }
    }
  }
}

TEST(Bind, OutsideVerticesFollowThePolicy) {
  const ControlAxis axis = make_control_axis(test_axes()[0].points);  // x from -0.52 to 0.5
  const std::vector<Vec3f> pts = {{-0.6f, 0.1f, 0}, {0, 0.1f, 0}, {0.55f, 0, 0.1f}};
  const Binding carried = bind_to_axis(axis, pts, {}, OutsidePolicy::carry_rigidly);
  const Binding excluded = bind_to_axis(axis, pts, {}, OutsidePolicy::exclude);
  EXPECT_EQ(carried.outside_count, 2u);
  EXPECT_TRUE(carried.vertices[0].outside && !carried.vertices[1].outside && carried.vertices[2].outside);
  EXPECT_NEAR(carried.t_min, carried.t_max, 1e-12);  // only the middle vertex is inside

  // Move the whole axis up by 1: carried vertices follow, excluded stay.
  std::vector<Vec3d> up = axis.points;
  for (Vec3d& p : up) p.y += 1;
  const ControlAxis moved = remake_control_axis(axis, up);
  std::vector<Vec3f> a, b;
  deform_positions(moved, carried, pts, a);
  deform_positions(moved, excluded, pts, b);
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_NEAR(a[i].y, pts[i].y + 1, 1e-6f);
  EXPECT_EQ(b[0], pts[0]);
  EXPECT_NEAR(b[1].y, pts[1].y + 1, 1e-6f);
  EXPECT_EQ(b[2], pts[2]);
}

TEST(Bind, TiesBreakDeterministicallyTowardSmallerT) {
  // A U-shaped curve symmetric about x = 0: the point on the symmetry axis,
  // above the U's opening, is equally far from both arms.
  const ControlAxis axis = make_control_axis({{-1, 1, 0}, {-1, -1, 0}, {0, -1.5, 0}, {1, -1, 0}, {1, 1, 0}},
                                             {.up = {0, 0, 1}});
  const Vec3f p{0, 2, 0};
  const double t = closest_parameter(axis, to_double(p));
  EXPECT_LT(t, 0.5);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(closest_parameter(axis, to_double(p)), t);
}

TEST(Bind, BadInputIsAnError) {
  const ControlAxis axis = make_control_axis(test_axes()[0].points);
  EXPECT_THROW(bind_to_axis(axis, std::vector<Vec3f>{{std::nanf(""), 0, 0}}), std::invalid_argument);
  EXPECT_THROW(bind_to_axis(axis, std::vector<Vec3f>{{0, 0, 0}}, std::vector<Vec3f>{{0, 1, 0}, {0, 1, 0}}),
               std::invalid_argument);
  const Binding b = bind_to_axis(axis, std::vector<Vec3f>{{0, 0.1f, 0}});
  std::vector<Vec3f> out;
  EXPECT_THROW(deform_positions(axis, b, std::vector<Vec3f>{{0, 0, 0}, {1, 1, 1}}, out), std::invalid_argument);
}

}  // namespace
}  // namespace finray::deform
