// Binary PLY output of a mesh (positions and triangles), for handing the same
// mesh to another program (bench/blender_curve.py).
#pragma once

#include <filesystem>

#include "core/mesh.h"

namespace finray::app {

// Little-endian binary PLY, written atomically. Throws std::runtime_error on failure.
void write_ply(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace finray::app
