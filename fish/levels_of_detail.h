// Levels of detail stacked in one model file: game-ready fish often carry the
// same fish three or four times, at fewer triangles each, in one file. Drawn
// together they render on top of each other, and the fin finder takes the
// coarse copies' layers for fins.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.h"

namespace finray::fish {

// The meshes of a model are its parts grouped by name up to a '/' (a glTF
// mesh's primitives are "MESH/INDEX"). Two meshes are levels of detail of one
// another when their names differ only by a LOD token ("fish_LOD1",
// "Fish.lod2", "LOD_0") or when they lie in the same place: bounding boxes
// overlapping by at least kSameBoxOverlap of their union, each at least half
// the size of the whole model's, and nearly every vertex of the coarser one
// (kOnSurfaceFraction) within kOnSurfaceDistance of the model's diagonal of a
// vertex of the finer one. Of each set of levels the mesh with the most
// triangles is kept; the others' triangles and their vertices are removed.
// Returns one warning per set, naming the meshes dropped and fish.mesh.
std::vector<std::string> keep_finest_level_of_detail(Mesh& mesh, const std::string& file);

constexpr float kSameBoxOverlap = 0.8f;
constexpr float kOnSurfaceFraction = 0.9f;
constexpr float kOnSurfaceDistance = 0.02f;

}  // namespace finray::fish
