#include "renderer/world.h"

namespace finray::render {

Emitters make_emitters(const World& world) {
  const std::vector<WorldMesh>& meshes = world.meshes;
  const std::vector<Material>& materials = world.materials;
  Emitters e;
  e.index.resize(meshes.size());
  std::vector<float> power;
  for (std::uint32_t g = 0; g < meshes.size(); ++g) {
    const Mesh& mesh = meshes[g].mesh;
    if (meshes[g].instanced) continue;
    bool emits = false;
    for (const MeshPart& part : mesh.parts) emits = emits || luminance(materials[part.material].emission) > 0;
    if (!emits) continue;  // most meshes: no per-triangle pass each frame
    for (std::uint32_t t = 0; t < triangle_count(mesh); ++t) {
      const float lum = luminance(materials[mesh.parts[mesh.triangle_part[t]].material].emission);
      if (!(lum > 0)) continue;
      const std::span<const Vec3f> p = world.rays.positions(g);
      const Vec3f a = p[mesh.indices[3 * t]], b = p[mesh.indices[3 * t + 1]], c = p[mesh.indices[3 * t + 2]];
      const float area = 0.5f * length(cross(b - a, c - a));
      if (!(area > 0)) continue;
      if (e.index[g].empty()) e.index[g].assign(triangle_count(mesh), -1);
      e.index[g][t] = std::int32_t(e.triangles.size());
      e.triangles.push_back({g, t, area});
      power.push_back(lum * area);
    }
  }
  double total = 0;
  e.cdf.push_back(0);
  for (float p : power) e.cdf.push_back(float(total += p));
  for (float& c : e.cdf) c = float(c / total);
  return e;
}

}  // namespace finray::render
