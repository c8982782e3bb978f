#include "core/mesh.h"

#include <gtest/gtest.h>

namespace finray {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  m.normals = compute_normals(m.positions, m.indices);
  m.triangle_part = {0};
  m.parts = {{"tri", 0}};
  return m;
}

TEST(Mesh, ValidTriangle) {
  const Mesh m = triangle();
  EXPECT_NO_THROW(validate_mesh(m));
  for (const Vec3f& n : m.normals) EXPECT_FLOAT_EQ(n.z, 1.0f);  // counter-clockwise: +z
}

TEST(Mesh, ErrorsSayWhatIsWrong) {
  auto message = [](const Mesh& m) {
    try {
      validate_mesh(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Mesh m = triangle();
  m.indices[2] = 7;
  EXPECT_NE(message(m).find("refers to vertex 7"), std::string::npos);
  m = triangle();
  m.positions[1].x = std::nanf("");
  EXPECT_NE(message(m).find("vertex 1"), std::string::npos);
  m = triangle();
  m.indices.push_back(0);
  EXPECT_NE(message(m).find("multiple of 3"), std::string::npos);
  m = triangle();
  m.triangle_part[0] = 3;
  EXPECT_NE(message(m).find("part 3"), std::string::npos);
}

TEST(Mesh, NormalsOfIsolatedVerticesAreFinite) {
  const std::vector<Vec3f> n = compute_normals({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {5, 5, 5}}, {0, 1, 2});
  for (const Vec3f& v : n) EXPECT_NEAR(length(v), 1.0f, 1e-6f);
}

TEST(Mesh, AppendGeometryOffsetsIndicesKeepsParts) {
  Mesh a = triangle(), b = triangle();
  b.triangle_part = {0};
  append_geometry(a, b);
  EXPECT_EQ(a.positions.size(), 6u);
  EXPECT_EQ(a.indices[3], 3u);
  EXPECT_EQ(a.triangle_part[1], 0u);
  EXPECT_EQ(a.parts.size(), 1u);
  EXPECT_NO_THROW(validate_mesh(a));
}

// Colours survive whichever side has them, the first piece appended to an empty mesh included.
TEST(Mesh, AppendGeometryKeepsColoursFromEitherSide) {
  Mesh empty;
  Mesh coloured = triangle();
  coloured.colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  append_geometry(empty, coloured);
  EXPECT_EQ(empty.colors, coloured.colors);
  append_geometry(empty, triangle());  // no colours: white
  ASSERT_EQ(empty.colors.size(), 6u);
  EXPECT_EQ(empty.colors[4], (Vec3f{1, 1, 1}));
  Mesh plain = triangle();
  append_geometry(plain, coloured);
  ASSERT_EQ(plain.colors.size(), 6u);
  EXPECT_EQ(plain.colors[0], (Vec3f{1, 1, 1}));
  EXPECT_EQ(plain.colors[5], (Vec3f{0, 0, 1}));
}

}  // namespace
}  // namespace finray
