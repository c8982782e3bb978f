// Triangles paired into quads for Embree's quad geometry: a mesh of mostly
// quads (a fish's rings) has half as many primitives to build, refit and
// store. Each quad is a triangle and the next one in the mesh when they share
// an edge with matching windings, else the triangle alone (its last vertex
// repeated, which Embree's quads allow). Hits on a quad are turned back into
// hits on the mesh's own triangles, so nothing past the ray scene sees quads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace finray::render {

struct Quads {
  std::vector<std::uint32_t> indices;  // four per quad: v0 v1 v2 v3, Embree's order
  std::vector<std::uint32_t> first;    // per quad: the index of its first triangle
  // Per quad: how the triangles' vertices sit in it (see quads.cpp).
  std::vector<std::uint8_t> layout;

  std::size_t size() const { return first.size(); }
  // A hit at Embree's (u, v) on quad q as the triangle it lies in and that
  // triangle's barycentrics of its vertices 1 and 2.
  void to_triangle(std::uint32_t q, float& u, float& v, std::uint32_t& triangle) const;
};

// The quads of a triangle list (three indices per triangle).
Quads pair_triangles(std::span<const std::uint32_t> indices);

}  // namespace finray::render
