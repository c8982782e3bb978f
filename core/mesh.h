// A triangle mesh with named parts: the one geometry type that the fish
// generator, the deformation and the renderer all speak.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vecmath.h"

namespace finray {

// A named group of triangles drawn with one material (a glTF primitive, a fin).
struct MeshPart {
  std::string name;            // e.g. "body", "pectoral_fin_left"
  std::uint32_t material = 0;  // index into the scene's material list
};

struct Mesh {
  std::vector<Vec3f> positions;              // metres
  std::vector<Vec3f> normals;                // unit, one per position
  std::vector<Vec3f> colors;                 // linear RGB per vertex, multiplies the material colour; may be empty
  std::vector<Vec2f> uvs;                    // texture coordinates per vertex; may be empty
  std::vector<Vec2f> uvs2;                   // a second set (glTF's TEXCOORD_1); may be empty
  std::vector<std::uint32_t> indices;        // three per triangle, counter-clockwise seen from outside
  std::vector<std::uint32_t> triangle_part;  // part index of each triangle
  std::vector<MeshPart> parts;               // at least one
};

inline std::size_t triangle_count(const Mesh& m) { return m.indices.size() / 3; }

// Throws std::invalid_argument naming the first problem: sizes that disagree,
// an index out of range, a non-finite position, a part index out of range.
void validate_mesh(const Mesh& mesh);

// The texture coordinates at a point of triangle `tri`, given by the
// barycentric weights u and v of its second and third vertices (Embree's).
// `uvs` must have a pair per vertex (the mesh's uvs or uvs2).
inline Vec2f interpolate_uv(const Mesh& mesh, const std::vector<Vec2f>& uvs, std::size_t tri, float u, float v) {
  const Vec2f a = uvs[mesh.indices[3 * tri]], b = uvs[mesh.indices[3 * tri + 1]], c = uvs[mesh.indices[3 * tri + 2]];
  const float w = 1 - u - v;
  return {a.x * w + b.x * u + c.x * v, a.y * w + b.y * u + c.y * v};
}
inline Vec2f interpolate_uv(const Mesh& mesh, std::size_t tri, float u, float v) {
  return interpolate_uv(mesh, mesh.uvs, tri, u, v);
}

// Area-weighted vertex normals from the triangles. A vertex no non-degenerate
// triangle touches gets +y, so the result is always finite and unit length.
std::vector<Vec3f> compute_normals(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices);

// Appends the vertices and triangles of `other` to `mesh`, offsetting its
// indices. Its triangle part ids are kept: they refer to `mesh.parts`, and
// `other.parts` is ignored.
void append_geometry(Mesh& mesh, const Mesh& other);

// The mesh with only the triangles t for which keep[t] holds, and only the
// vertices they use, in their order; its parts are kept as they are.
Mesh keep_triangles(const Mesh& mesh, const std::vector<bool>& keep);

// A latitude-longitude sphere of `rings` rings and 2 * rings segments, its
// triangles in part `part` (the caller supplies the parts list).
Mesh make_uv_sphere(Vec3f centre, float radius, int rings, std::uint32_t part);

// Axis-aligned bounds of the positions.
struct Bounds3f {
  Vec3f lo = {1e30f, 1e30f, 1e30f};
  Vec3f hi = {-1e30f, -1e30f, -1e30f};
  bool contains(Vec3f p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
};
Bounds3f compute_bounds(const std::vector<Vec3f>& positions);

}  // namespace finray
