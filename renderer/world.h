// Everything a path needs to see: the ray scene and the shading data behind it.
// Shared by renderer.cpp (which builds it) and integrator.cpp (which reads it).
#pragma once

#include <optional>
#include <vector>

#include "core/mesh.h"
#include "renderer/ray_scene.h"
#include "renderer/scene.h"

namespace finray::render {

struct World {
  RayScene rays;
  std::vector<Mesh> meshes;                      // indexed by RayScene geometry id; normals at shutter open
  std::vector<std::vector<Vec3f>> normals_close; // per mesh: normals at shutter close, empty unless it moves
  std::vector<std::uint32_t> first_part;         // per mesh: the scene-wide id of its part 0
  std::vector<Material> materials;               // indexed by MeshPart::material
  std::optional<Medium> medium;                  // the water, if any

  explicit World(int threads) : rays(threads) {}
};

}  // namespace finray::render
