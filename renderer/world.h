// Everything a path needs to see: the ray scene and the shading data behind it.
// Shared by renderer.cpp (which builds it) and integrator.cpp (which reads it).
#pragma once

#include <optional>
#include <vector>

#include "core/mesh.h"
#include "renderer/ray_scene.h"
#include "renderer/scene.h"

namespace finray::render {

// The emissive triangles, sampled in proportion to their power (emitted
// radiance's luminance times area) for next-event estimation.
struct Emitters {
  struct Triangle {
    std::uint32_t geometry, primitive;
    float area;
  };
  std::vector<Triangle> triangles;
  std::vector<float> cdf;  // triangles.size() + 1, from 0 to 1
  // Per geometry, per triangle: its index in `triangles`, or -1; empty for a mesh without emitters.
  std::vector<std::vector<std::int32_t>> index;
  // The probability of choosing triangle i.
  float probability(std::size_t i) const { return cdf[i + 1] - cdf[i]; }
};

// The emissive triangles of `meshes` (as they are now), their materials
// indexed by MeshPart::material; those marked in `skip` are left out.
Emitters make_emitters(const std::vector<Mesh>& meshes, const std::vector<Material>& materials,
                       const std::vector<bool>& skip);

// One appearance of an instanced mesh (Renderer::set_instances).
struct Instance {
  Placement placement;
  Vec3f tint = {1, 1, 1};  // multiplies the mesh's colour there
};

struct World {
  RayScene rays;
  std::vector<Mesh> meshes;                       // indexed by RayScene geometry id; normals at shutter open
  std::vector<std::vector<Vec3f>> normals_close;  // per mesh: normals at shutter close, empty unless it moves
  std::vector<std::uint32_t> first_part;          // per mesh: the scene-wide id of its part 0
  std::vector<bool> instanced;                    // per mesh: seen only through instances
  std::vector<Instance> instances;                // where the instanced meshes are (Hit::instance)
  std::vector<Material> materials;                // indexed by MeshPart::material
  std::optional<Medium> medium;                   // the water, if any
  Emitters emitters;                              // rebuilt at every commit (meshes move)

  explicit World(int threads) : rays(threads) {}
};

}  // namespace finray::render
