// Levels of detail stacked in one model: found by name or by place, the
// finest kept; meshes that are not levels of detail are left alone.
#include "fish/levels_of_detail.h"

#include <gtest/gtest.h>

#include <set>

#include "fish/species.h"

namespace finray::fish {
namespace {

// The tuna's body at `rings` rings, all of it one part named `name`.
Mesh tuna_body(int rings, int ring_vertices, const std::string& name) {
  Mesh m = make_tuna({1.0f, rings, ring_vertices}).mesh;
  std::vector<bool> keep(triangle_count(m));
  for (std::size_t t = 0; t < keep.size(); ++t) keep[t] = m.parts[m.triangle_part[t]].name == "body";
  m = keep_triangles(m, keep);
  m.parts = {{name, 0}};
  std::fill(m.triangle_part.begin(), m.triangle_part.end(), 0u);
  m.colors.clear();
  return m;
}

// The meshes of `parts` in one mesh, each its own part.
Mesh stack(const std::vector<Mesh>& meshes) {
  Mesh out;
  for (const Mesh& m : meshes) {
    Mesh piece = m;
    for (std::uint32_t& p : piece.triangle_part) p = std::uint32_t(out.parts.size());
    out.parts.push_back(m.parts[0]);
    append_geometry(out, piece);
  }
  return out;
}

TEST(LevelsOfDetail, MeshesInTheSamePlaceKeepOnlyTheFinest) {
  const Mesh fine = tuna_body(64, 24, "a"), mid = tuna_body(32, 12, "b"), coarse = tuna_body(16, 8, "c");
  Mesh mesh = stack({mid, fine, coarse});
  const std::vector<std::string> w = keep_finest_level_of_detail(mesh, "fish.fbx");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("fish.fbx"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("\"b\", \"c\" are coarser levels of detail of \"a\""), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("fish.mesh"), std::string::npos) << w[0];
  EXPECT_EQ(triangle_count(mesh), triangle_count(fine));
  EXPECT_EQ(mesh.positions.size(), fine.positions.size());
  for (std::uint32_t p : mesh.triangle_part) EXPECT_EQ(mesh.parts[p].name, "a");
  validate_mesh(mesh);
}

// Named levels are levels wherever they are (a file may lay them out side
// by side); the rest of the model is kept.
TEST(LevelsOfDetail, LodNamesAreLevelsWhereverTheyLie) {
  Mesh far = tuna_body(16, 8, "Fish_LOD1");
  for (Vec3f& p : far.positions) p.z += 2;
  Mesh eye = make_uv_sphere({-0.4f, 0.02f, 0.05f}, 0.02f, 6, 0);
  eye.parts = {{"eye", 0}};
  Mesh mesh = stack({tuna_body(40, 16, "Fish_LOD0"), far, eye});
  const std::vector<std::string> w = keep_finest_level_of_detail(mesh, "f.glb");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("mesh \"Fish_LOD1\" is a coarser level of detail of \"Fish_LOD0\""), std::string::npos) << w[0];
  std::set<std::string> kept;
  for (std::uint32_t p : mesh.triangle_part) kept.insert(mesh.parts[p].name);
  EXPECT_EQ(kept, (std::set<std::string>{"Fish_LOD0", "eye"}));
}

// Not levels of detail: a fish's body and its fins as separate meshes (the
// procedural tuna's parts), two fish side by side, a body and its inner
// shell at half the size.
TEST(LevelsOfDetail, OtherMeshesAreLeftAlone) {
  Mesh tuna = make_tuna({1.0f, 40, 16}).mesh;
  const std::size_t triangles = triangle_count(tuna);
  EXPECT_TRUE(keep_finest_level_of_detail(tuna, "t").empty());
  EXPECT_EQ(triangle_count(tuna), triangles);

  Mesh other = tuna_body(16, 8, "second");
  for (Vec3f& p : other.positions) p.y += 0.5f;
  Mesh two = stack({tuna_body(40, 16, "first"), other});
  EXPECT_TRUE(keep_finest_level_of_detail(two, "t").empty());

  Mesh inner = tuna_body(16, 8, "inner");
  for (Vec3f& p : inner.positions) p = p * 0.5f;
  Mesh shell = stack({tuna_body(40, 16, "outer"), inner});
  EXPECT_TRUE(keep_finest_level_of_detail(shell, "t").empty());
}

}  // namespace
}  // namespace finray::fish
