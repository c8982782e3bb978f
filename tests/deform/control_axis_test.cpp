#include "deform/control_axis.h"

#include <gtest/gtest.h>

#include <numbers>

#include "deform/axis_fixtures.h"
#include "deform/body_wave.h"
#include "deform/distance.h"

namespace finray::deform {
namespace {

using testing::rotate;
using testing::test_axes;

void expect_orthonormal(const Frame& f) {
  EXPECT_NEAR(length(f.e1), 1, 1e-12);
  EXPECT_NEAR(length(f.e2), 1, 1e-12);
  EXPECT_NEAR(dot(f.e1, f.e2), 0, 1e-12);
  EXPECT_NEAR(distance(cross(f.e1, f.e2), f.e3), 0, 1e-12);  // right-handed
}

TEST(ControlAxis, FramesAreOrthonormalTangentAlignedAndContinuous) {
  for (const auto& a : test_axes()) {
    const ControlAxis axis = make_control_axis(a.points);
    Frame prev = eval_frame(axis, 0);
    for (int k = 0; k <= 1000; ++k) {
      const double t = k / 1000.0;
      const Frame f = eval_frame(axis, t);
      expect_orthonormal(f);
      const Vec3d tangent = normalize(eval_curve(axis.basis, axis.points, t).d1);
      EXPECT_NEAR(distance(f.e1, tangent), 0, 1e-12);
      // Continuity: neighbouring frames differ by a small rotation.
      EXPECT_LT(distance(f.e2, prev.e2), 0.02) << a.name << " at t = " << t;
      prev = f;
    }
  }
}

TEST(ControlAxis, StraightAxisHasNoTwist) {
  const ControlAxis axis = make_control_axis(test_axes()[0].points, {.up = {0, 1, 0.3}});
  const Vec3d up = normalize(Vec3d{0, 1, 0.3});
  for (double t : {0.0, 0.3, 0.5, 1.0}) EXPECT_NEAR(distance(eval_frame(axis, t).e2, up), 0, 1e-12);
}

TEST(ControlAxis, PlanarBendKeepsUpPerpendicularToThePlane) {
  // Rotation-minimizing transport of a normal to the bending plane leaves it fixed.
  std::vector<Vec3d> pts = {{0, 0, 0}, {1, 0, 0.2}, {2, 0, -0.4}, {3, 0, 0.5}, {4, 0, 0}};
  const ControlAxis axis = make_control_axis(pts);
  for (int k = 0; k <= 100; ++k) EXPECT_NEAR(eval_frame(axis, k / 100.0).e2.y, 1, 1e-9);
}

// A swimming spine has an inflection every half wavelength, where a Frenet
// frame would flip; the transported sub-axes must not.
TEST(ControlAxis, FramesDoNotFlipAtInflectionsOfASwimmingSpine) {
  const ControlAxis rest = make_control_axis(test_axes()[0].points);
  const BodyWave wave{.tail_amplitude = 0.15, .wavelength = 0.7};  // two inflections along the body
  for (int k = 0; k < 16; ++k) {
    const auto targets = body_wave_targets(rest, wave, 2 * std::numbers::pi * k / 16, 1.0);
    const ControlAxis swim = remake_control_axis(rest, preserve_distances(rest.points, targets, 0));
    Frame prev = eval_frame(swim, 0);
    for (int j = 0; j <= 2000; ++j) {
      const Frame f = eval_frame(swim, j / 2000.0);
      EXPECT_GT(f.e2.y, 0.999) << "phase " << k << " t " << j / 2000.0;  // up stays up
      EXPECT_LT(distance(f.e3, prev.e3), 0.01);
      prev = f;
    }
  }
}

TEST(ControlAxis, RigidMotionMovesFramesRigidly) {
  const Vec3d k = normalize(Vec3d{0.3, 1, -0.2});
  const double angle = 0.7;
  const Vec3d shift{0.4, -1, 2};
  for (const auto& a : test_axes()) {
    const ControlAxis axis = make_control_axis(a.points);
    std::vector<Vec3d> moved;
    for (const Vec3d& p : a.points) moved.push_back(rotate(p, k, angle) + shift);
    const ControlAxis axis2 = make_control_axis(moved, {.up = rotate({0, 1, 0}, k, angle)});
    for (double t : {0.0, 0.25, 0.6, 1.0}) {
      const Frame f = eval_frame(axis, t), g = eval_frame(axis2, t);
      EXPECT_NEAR(distance(rotate(f.e2, k, angle), g.e2), 0, 1e-9) << a.name;
      EXPECT_NEAR(distance(rotate(eval_point(axis, t), k, angle) + shift, eval_point(axis2, t)), 0, 1e-12);
    }
  }
}

TEST(ControlAxis, TwistRollsSubAxes) {
  const auto pts = test_axes()[0].points;
  const double quarter = std::numbers::pi / 2;
  const ControlAxis axis = make_control_axis(pts, {.twist = {quarter, quarter, quarter, quarter, quarter}});
  // Rolling +90 degrees about e1 = +x takes e2 = +y to +z.
  for (double t : {0.0, 0.5, 1.0}) EXPECT_NEAR(eval_frame(axis, t).e2.z, 1, 1e-12);
  EXPECT_THROW(make_control_axis(pts, {.twist = {0.1}}), std::invalid_argument);
}

TEST(ControlAxis, DegenerateAxesAreClearErrors) {
  const std::vector<Vec3d> same(5, Vec3d{1, 2, 3});
  EXPECT_THROW(make_control_axis(same), std::invalid_argument);
  std::vector<Vec3d> stacked = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(make_control_axis(stacked), std::invalid_argument);
  EXPECT_THROW(make_control_axis(test_axes()[0].points, {.up = {1, 0, 0}}), std::invalid_argument);
  std::vector<Vec3d> nan = test_axes()[0].points;
  nan[2].y = std::nan("");
  EXPECT_THROW(make_control_axis(nan), std::invalid_argument);
  EXPECT_THROW(make_control_axis({{0, 0, 0}, {1, 0, 0}}), std::invalid_argument);  // too few for cubic
}

TEST(ControlAxis, LengthOfStraightAxis) {
  EXPECT_NEAR(axis_length(make_control_axis(test_axes()[0].points)), 1.02, 1e-12);
}

}  // namespace
}  // namespace finray::deform
