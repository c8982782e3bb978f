#include "fish/species.h"

#include "fish/fins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace finray::fish {
namespace {

std::vector<std::uint32_t> part_vertices(const Mesh& m, const std::string& name) {
  std::uint32_t part = 0;
  while (part < m.parts.size() && m.parts[part].name != name) ++part;
  std::set<std::uint32_t> v;
  for (std::size_t t = 0; t < m.triangle_part.size(); ++t)
    if (m.triangle_part[t] == part)
      for (int k = 0; k < 3; ++k) v.insert(m.indices[3 * t + std::size_t(k)]);
  return {v.begin(), v.end()};
}

TEST(Tuna, IsAValidMeshWithNamedParts) {
  const FishModel f = make_tuna();
  EXPECT_NO_THROW(validate_mesh(f.mesh));
  std::set<std::string> names;
  for (const MeshPart& p : f.mesh.parts) {
    names.insert(p.name);
    EXPECT_LT(p.material, f.materials.size());
    EXPECT_FALSE(part_vertices(f.mesh, p.name).empty()) << p.name;
  }
  for (const char* n : {"body", "caudal_fin", "dorsal_fin_1", "dorsal_fin_2", "anal_fin", "finlets_dorsal",
                        "finlets_ventral", "pectoral_fin_left", "pectoral_fin_right", "eye_left", "eye_right"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(Tuna, ProportionsOfABluefin) {
  for (float length : {0.5f, 1.0f, 2.5f}) {
    const FishModel f = make_tuna({length, 80, 32});
    const Bounds3f b = compute_bounds(f.mesh.positions);
    EXPECT_NEAR(b.hi.x - b.lo.x, length, 1e-3f * length);
    const auto body = part_vertices(f.mesh, "body");
    float depth = 0;
    for (auto i : body) depth = std::max(depth, 2 * std::abs(f.mesh.positions[i].y));
    EXPECT_GT(depth / length, 0.2f);  // fusiform but deep: ~0.25 L
    EXPECT_LT(depth / length, 0.3f);
    EXPECT_NEAR(f.length, length, 1e-6f);
    EXPECT_LT(f.axis_start.x, b.lo.x);                  // axis starts in front of the snout
    EXPECT_NEAR(f.axis_end.x, b.hi.x, 1e-3f * length);  // and ends at the caudal tip
  }
}

TEST(Tuna, CountershadedDarkBackSilverBelly) {
  const FishModel f = make_tuna();
  float back = 0, belly = 0;
  int nb = 0, nl = 0;
  for (auto i : part_vertices(f.mesh, "body")) {
    const Vec3f p = f.mesh.positions[i], c = f.mesh.colors[i];
    if (p.x < -0.2f || p.x > 0.1f) continue;
    if (p.y > 0.09f) back += c.x + c.y + c.z, ++nb;
    if (p.y < -0.09f) belly += c.x + c.y + c.z, ++nl;
  }
  ASSERT_GT(nb, 0);
  ASSERT_GT(nl, 0);
  EXPECT_GT(belly / float(nl), 10 * back / float(nb));
  // The back is blue: its blue channel dominates.
  for (auto i : part_vertices(f.mesh, "body"))
    if (f.mesh.positions[i].y > 0.1f) {
      EXPECT_GT(f.mesh.colors[i].z, f.mesh.colors[i].x);
    }
}

TEST(Tuna, PectoralFinsAreAttachedToTheBody) {
  const FishModel f = make_tuna();
  const auto body = part_vertices(f.mesh, "body");
  for (const char* fin : {"pectoral_fin_left", "pectoral_fin_right"}) {
    const auto v = part_vertices(f.mesh, fin);
    // The fin's nearest vertex to the body lies on (within 2 mm of) the body surface.
    float nearest = 1e9f;
    for (auto i : v)
      for (auto j : body) nearest = std::min(nearest, distance(f.mesh.positions[i], f.mesh.positions[j]));
    EXPECT_LT(nearest, 0.01f) << fin;
    // And the two fins are mirror images across the midplane.
    const Bounds3f b = compute_bounds([&] {
      std::vector<Vec3f> p;
      for (auto i : v) p.push_back(f.mesh.positions[i]);
      return p;
    }());
    EXPECT_GT(std::max(std::abs(b.lo.z), std::abs(b.hi.z)), 0.05f) << fin << " stands off the midline";
  }
}

// Triangles wind counter-clockwise seen from outside (core/mesh.h), so the
// normals from the winding point out of the body, away from its axis, as the
// model's own normals do.
TEST(Tuna, BodyNormalsPointOutward) {
  const FishModel tuna = make_tuna({1.0f, 48, 16});
  const std::vector<Vec3f> from_winding = compute_normals(tuna.mesh.positions, tuna.mesh.indices);
  const std::vector<std::uint32_t> body = part_vertices(tuna.mesh, "body");
  ASSERT_FALSE(body.empty());
  for (std::uint32_t i : body) {
    const Vec3f p = tuna.mesh.positions[i];
    if (p.x < -0.45f || p.x > 0.45f) continue;  // the pointed ends: "away from the axis" is ill-defined
    const Vec3f out = {0, p.y, p.z};
    if (length(out) < 1e-4f) continue;
    EXPECT_GT(dot(from_winding[i], out), 0) << "vertex " << i;
    EXPECT_GT(dot(tuna.mesh.normals[i], out), 0) << "vertex " << i;
  }
}

TEST(Tuna, RejectsBadParameters) {
  EXPECT_THROW(make_tuna({0.0f}), std::invalid_argument);
  EXPECT_THROW(make_tuna({1.0f, 4, 64}), std::invalid_argument);
}

}  // namespace
}  // namespace finray::fish
