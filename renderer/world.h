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
  // Its density by area: the probability of a point of triangle i per square metre.
  float density(std::size_t i) const { return probability(i) / triangles[i].area; }
};

// One appearance of an instanced mesh (Renderer::set_instances).
struct Instance {
  Placement placement;
  Vec3f tint = {1, 1, 1};  // multiplies the mesh's colour there
};

// A mesh as the shading sees it. Its positions are the ray scene's
// (RayScene::positions), never here.
struct WorldMesh {
  Mesh mesh;                // normals at shutter open; a copy (Renderer::add_instanced_copy) holds only these
  std::uint32_t shape = 0;  // the mesh with its triangles, parts, uvs and colours: itself, or a copy's original
  std::vector<Vec3f> normals_close;  // normals at shutter close, empty unless it moves
  std::uint32_t first_part = 0;      // the scene-wide id of its part 0
  bool instanced = false;            // seen only through instances
};

struct World {
  RayScene rays;
  std::vector<WorldMesh> meshes;  // by RayScene geometry id
  // The mesh with mesh `id`'s triangles, parts, uvs and colours.
  const Mesh& shape_of(std::uint32_t id) const { return meshes[meshes[id].shape].mesh; }
  std::vector<Instance> instances;  // where the instanced meshes are (Hit::instance)
  std::vector<Material> materials;  // indexed by MeshPart::material
  std::optional<Medium> medium;     // the water, if any
  Emitters emitters;                // rebuilt at every commit (meshes move)

  explicit World(int threads) : rays(threads) {}
};

// The emissive triangles of the world's meshes as they are now, but for the
// instanced ones (they are not sampled as lights).
Emitters make_emitters(const World& world);

// A point drawn on the emissive triangles, for next-event estimation.
struct EmitterPoint {
  std::size_t triangle = 0;  // in Emitters::triangles
  Vec3f p;                   // the point
  Vec3f normal;              // its triangle's unit geometric normal
  Vec2f barycentrics;        // the weights of the triangle's second and third vertices
};
// One emissive triangle chosen by power with `u`, a uniform point on it from
// `uv` (Turk 1990's square-root map). The world must have emitters.
EmitterPoint sample_emitter(const World& world, float u, Vec2f uv);
// The radiance the point emits: its material's emission, times the emission
// texture there.
Vec3f emission_at(const World& world, const EmitterPoint& point);
// The solid-angle density with which sample_emitter would have chosen the
// point `hit` of an emissive triangle, reached along the unit direction
// `dir`; 0 where `hit` is not on one.
float emitter_pdf(const World& world, const Hit& hit, Vec3f dir);

}  // namespace finray::render
