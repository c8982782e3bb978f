// The helper solids are closed, face outward and have the size asked for:
// their signed volume (divergence theorem over the triangles) matches the
// solid's, which it could not if a face were missing or turned inward.
#include "core/shapes.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace finray {
namespace {

Mesh empty_mesh() {
  Mesh m;
  m.parts = {{"helper", 0}};
  return m;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < triangle_count(m); ++t) {
    const Vec3d a = to_double(m.positions[m.indices[3 * t]]), b = to_double(m.positions[m.indices[3 * t + 1]]),
                c = to_double(m.positions[m.indices[3 * t + 2]]);
    v += dot(a, cross(b, c)) / 6;
  }
  return v;
}

// Every triangle's geometric normal agrees with its vertices' normals.
void expect_normals_agree(const Mesh& m) {
  for (std::size_t t = 0; t < triangle_count(m); ++t) {
    const std::uint32_t i = m.indices[3 * t], j = m.indices[3 * t + 1], k = m.indices[3 * t + 2];
    const Vec3f g = cross(m.positions[j] - m.positions[i], m.positions[k] - m.positions[i]);
    ASSERT_GT(length(g), 0) << "degenerate triangle " << t;
    EXPECT_GT(dot(g, m.normals[i] + m.normals[j] + m.normals[k]), 0) << "triangle " << t << " faces inward";
  }
}

TEST(Shapes, SphereIsClosedOutwardAndOfItsRadius) {
  Mesh m = empty_mesh();
  append_geometry(m, make_uv_sphere({1, 2, 3}, 0.5f, 32, 0));
  validate_mesh(m);
  expect_normals_agree(m);
  // An inscribed polyhedron: a little under 4/3 pi r^3.
  EXPECT_NEAR(signed_volume(m) / (4.0 / 3 * std::numbers::pi * 0.125), 1, 0.01);
  for (Vec3f p : m.positions) EXPECT_NEAR(distance(p, Vec3f{1, 2, 3}), 0.5f, 1e-5f);
}

TEST(Shapes, TubeFollowsACurveWithoutTwisting) {
  // A quarter circle of radius 1 in 33 points: volume pi r^2 (pi / 2).
  std::vector<Vec3f> arc;
  for (int i = 0; i <= 32; ++i) {
    const float a = 0.5f * kPi * float(i) / 32;
    arc.push_back({std::sin(a), 1 - std::cos(a), 0});
  }
  Mesh m = empty_mesh();
  append_tube(m, arc, 0.01f, 0, 48);
  validate_mesh(m);
  expect_normals_agree(m);
  EXPECT_NEAR(signed_volume(m) / (std::numbers::pi * 1e-4 * std::numbers::pi / 2), 1, 0.01);
  // A repeated point (a control point where its neighbour is) keeps the vertex count and the volume.
  arc.insert(arc.begin() + 16, arc[16]);
  Mesh repeated = empty_mesh();
  append_tube(repeated, arc, 0.01f, 0, 48);
  validate_mesh(repeated);
  EXPECT_EQ(repeated.positions.size(), m.positions.size() + 48);
  EXPECT_NEAR(signed_volume(repeated) / signed_volume(m), 1, 0.01);
}

TEST(Shapes, ArrowPointsWhereAsked) {
  Mesh m = empty_mesh();
  append_arrow(m, {0, 0, 0}, {0, 0, 2}, 0.02f, 0);
  validate_mesh(m);
  expect_normals_agree(m);
  float far = 0;
  for (Vec3f p : m.positions) far = std::max(far, p.z);
  EXPECT_FLOAT_EQ(far, 2);
  EXPECT_GT(signed_volume(m), 0);
}

TEST(Shapes, BoxHasItsVolumeAndGrid) {
  Mesh m = empty_mesh();
  append_box(m, {-1, 0, 0}, {1, 0.5f, 0.25f}, {8, 2, 3}, 0);
  validate_mesh(m);
  expect_normals_agree(m);
  EXPECT_NEAR(signed_volume(m), 2 * 0.5 * 0.25, 1e-6);
  EXPECT_EQ(triangle_count(m), std::size_t(2 * 2 * (8 * 2 + 2 * 3 + 8 * 3)));
  EXPECT_THROW(append_box(m, {}, {1, 1, 1}, {0, 1, 1}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace finray
