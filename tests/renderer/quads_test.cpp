#include "renderer/quads.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "fish/species.h"
#include "render_fixtures.h"
#include "renderer/ray_scene.h"

namespace finray::render {
namespace {

// A point of quad q at Embree's (u, v): on (v0, v1, v3) below the diagonal,
// on (v2, v3, v1) above it, each half flat (rtcore's quad geometry).
Vec3f quad_point(const std::vector<Vec3f>& p, const Quads& quads, std::size_t q, float u, float v) {
  const std::uint32_t* i = &quads.indices[4 * q];
  if (u + v <= 1) return p[i[0]] + (p[i[1]] - p[i[0]]) * u + (p[i[3]] - p[i[0]]) * v;
  return p[i[2]] + (p[i[3]] - p[i[2]]) * (1 - u) + (p[i[1]] - p[i[2]]) * (1 - v);
}

Vec3f triangle_point(const std::vector<Vec3f>& p, const std::vector<std::uint32_t>& idx, std::uint32_t t, float u,
                     float v) {
  return p[idx[3 * t]] * (1 - u - v) + p[idx[3 * t + 1]] * u + p[idx[3 * t + 2]] * v;
}

// Meshes to pair: a grid whose cells are split along either diagonal and
// written in either order and either rotation, then loose triangles; and the
// procedural tuna.
struct Soup {
  std::vector<Vec3f> positions;
  std::vector<std::uint32_t> indices;
};

Soup random_grid(unsigned seed) {
  std::mt19937 rng(seed);
  Soup s;
  const int n = 9;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      s.positions.push_back({float(x), float(y), 0.3f * std::uniform_real_distribution<float>(-1, 1)(rng)});
  auto at = [&](int x, int y) { return std::uint32_t(y * (n + 1) + x); };
  auto put = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const int r = int(rng() % 3);
    const std::uint32_t t[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) s.indices.push_back(t[(k + r) % 3]);
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::uint32_t a = at(x, y), b = at(x + 1, y), c = at(x + 1, y + 1), d = at(x, y + 1);
      const bool other_diagonal = rng() % 2, swap = rng() % 2;
      std::uint32_t t0[3] = {a, b, c}, t1[3] = {a, c, d};
      if (other_diagonal) t0[0] = b, t0[1] = c, t0[2] = d, t1[0] = b, t1[1] = d, t1[2] = a;
      if (swap) std::swap(t0, t1);
      if (rng() % 7 == 0) continue;  // a hole: the neighbours stay apart
      put(t0[0], t0[1], t0[2]);
      put(t1[0], t1[1], t1[2]);
    }
  put(at(0, 0), at(n, 0), at(n, n));  // loose triangles at the end
  put(at(0, n), at(n, 0), at(0, 0));
  return s;
}

// Every quad point lands on a triangle of the mesh at the same place, with
// barycentrics inside it, and every triangle is in exactly one quad.
void expect_quads_cover(const Soup& s, const char* name) {
  const Quads quads = pair_triangles(s.indices);
  const std::size_t triangles = s.indices.size() / 3;
  std::vector<int> covered(triangles, 0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> unit(0, 1);
  std::size_t paired = 0;
  for (std::size_t q = 0; q < quads.size(); ++q) {
    ++covered[quads.first[q]];
    const bool pair = quads.indices[4 * q + 2] != quads.indices[4 * q + 3];
    if (pair) ++covered[quads.first[q] + 1], ++paired;
    for (int k = 0; k < 20; ++k) {
      float u = unit(rng), v = unit(rng);
      if (!pair && u + v > 1) u = 1 - u, v = 1 - v;  // a lone triangle's other half is empty
      const Vec3f expect = quad_point(s.positions, quads, q, u, v);
      std::uint32_t t;
      quads.to_triangle(std::uint32_t(q), u, v, t);
      ASSERT_LT(t, triangles) << name;
      EXPECT_GE(u, -1e-6f) << name;
      EXPECT_GE(v, -1e-6f) << name;
      EXPECT_LE(u + v, 1 + 1e-6f) << name;
      const Vec3f got = triangle_point(s.positions, s.indices, t, u, v);
      EXPECT_LT(length(got - expect), 1e-4f) << name << " quad " << q << " triangle " << t;
    }
  }
  for (std::size_t t = 0; t < triangles; ++t) EXPECT_EQ(covered[t], 1) << name << " triangle " << t;
  EXPECT_GT(paired, triangles / 3) << name;
}

TEST(Quads, EveryQuadPointIsOnItsTriangleAndEveryTriangleInOneQuad) {
  for (unsigned seed = 1; seed <= 5; ++seed) expect_quads_cover(random_grid(seed), "grid");
  const fish::FishModel tuna = fish::make_tuna({1.0f, 40, 16});
  expect_quads_cover({tuna.mesh.positions, tuna.mesh.indices}, "tuna");
  EXPECT_LT(pair_triangles(tuna.mesh.indices).size(), 0.6 * double(tuna.mesh.indices.size() / 3));
}

// The same mesh as triangles (add_mesh) and as an instanced mesh (quads)
// under an identity instance answers every ray alike: the same triangle,
// distance and barycentrics up to rounding.
TEST(Quads, AnInstancedMeshIsHitOnTheSameTrianglesAsItsTriangles) {
  const fish::FishModel tuna = fish::make_tuna({1.0f, 40, 16});
  const Mesh& m = tuna.mesh;
  RayScene plain(1), instanced(1);
  plain.add_mesh(m.positions, m.indices, false);
  const std::uint32_t id = instanced.add_instanced_mesh(m.positions, m.indices, true);
  const Placement at{id, {}, {}, false};
  instanced.set_instances({&at, 1});
  plain.commit(), instanced.commit();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3f origin = normalize(Vec3f{u(rng), u(rng), u(rng)}) * 2.0f;
    const Vec3f target{0.5f * u(rng), 0.1f * u(rng), 0.05f * u(rng)};
    const Vec3f dir = normalize(target - origin);
    Hit a, b;
    const bool ha = plain.intersect(origin, dir, 0, std::numeric_limits<float>::infinity(), 0, a);
    const bool hb = instanced.intersect(origin, dir, 0, std::numeric_limits<float>::infinity(), 0, b);
    ASSERT_EQ(ha, hb) << i;
    if (!ha) continue;
    ++hits;
    EXPECT_NEAR(a.t, b.t, 2e-5f) << i;  // the instance's transform rounds too
    const Vec3f pa = triangle_point(m.positions, m.indices, a.primitive, a.u, a.v);
    const Vec3f pb = triangle_point(m.positions, m.indices, b.primitive, b.u, b.v);
    EXPECT_LT(length(pa - pb), 2e-5f) << i;
    EXPECT_EQ(b.instance, 0u);
    // Off the shared edges the triangle itself must agree.
    const float edge = std::min({a.u, a.v, 1 - a.u - a.v});
    if (edge > 1e-3f) {
      EXPECT_EQ(a.primitive, b.primitive) << i;
    }
  }
  EXPECT_GT(hits, 1000);
}

}  // namespace
}  // namespace finray::render
