// Everything a path needs to see: the ray scene and the shading data behind it.
// Shared by renderer.cpp (which builds it) and integrator.cpp (which reads it).
#pragma once

#include <vector>

#include "core/mesh.h"
#include "renderer/ray_scene.h"
#include "renderer/scene.h"

namespace finray::render {

struct World {
  RayScene rays;
  std::vector<Mesh> meshes;         // indexed by RayScene geometry id
  std::vector<Material> materials;  // indexed by MeshPart::material

  explicit World(int threads) : rays(threads) {}
};

}  // namespace finray::render
