// Meshes out to other programs: binary PLY (positions and triangles, for
// bench/blender_curve.py) and Wavefront OBJ with its MTL (for Embree's
// pathtracer and other peers). Both are written atomically.
#pragma once

#include <filesystem>
#include <vector>

#include "core/material.h"
#include "core/mesh.h"

namespace finray::app {

// Little-endian binary PLY, written atomically. Throws std::runtime_error on failure.
void write_ply(const std::filesystem::path& path, const Mesh& mesh);

// OBJ with normals, one group per mesh part, and OUT.mtl beside it: each part's
// material as Kd (base colour times the part's mean vertex colour), Ks and Ns.
void write_obj(const std::filesystem::path& path, const std::vector<Mesh>& meshes,
               const std::vector<Material>& materials);

}  // namespace finray::app
