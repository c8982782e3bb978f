// Simple closed solids appended to a mesh: what figures draw as helpers
// (curves as tubes, frames as arrows; spheres are core/mesh.h's
// make_uv_sphere) and what a
// test subject is made of (the fin box of Figs. 4.2/4.3). Each appends its
// vertices, smooth normals and triangles (counter-clockwise seen from
// outside) to `mesh`, every triangle in `part`; the vertex count of each
// depends only on its arguments' counts, never on where it is, so a helper
// rebuilt every frame keeps its topology.
#pragma once

#include <cstdint>
#include <array>
#include <span>

#include "core/mesh.h"

namespace finray {

// A tube of `sides` sides along a polyline (at least 2 points), its ends
// capped; its frames are carried along the line (parallel transport) so it
// does not twist. Coincident consecutive points are allowed.
void append_tube(Mesh& mesh, std::span<const Vec3f> line, float radius, std::uint32_t part, int sides = 10);

// A shaft from `from` toward `to`, ending in a cone a fifth of its length
// long and `head_radius` (default 2.5 radius) wide.
void append_arrow(Mesh& mesh, Vec3f from, Vec3f to, float radius, std::uint32_t part, float head_radius = 0);

// An axis-aligned box from `lo` to `hi`, each face a grid of `divisions`
// cells along each of its two axes (x, y, z cells), with flat normals.
void append_box(Mesh& mesh, Vec3f lo, Vec3f hi, std::array<int, 3> divisions, std::uint32_t part);

}  // namespace finray
