#include "renderer/world.h"

#include <algorithm>
#include <cmath>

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

EmitterPoint sample_emitter(const World& world, float u, Vec2f uv) {
  const Emitters& e = world.emitters;
  const auto it = std::upper_bound(e.cdf.begin(), e.cdf.end(), u);
  const std::size_t i =
      std::min(e.triangles.size() - 1, std::size_t(std::max<std::ptrdiff_t>(0, it - e.cdf.begin() - 1)));
  const Emitters::Triangle& tri = e.triangles[i];
  const Mesh& mesh = world.meshes[tri.geometry].mesh;
  const std::uint32_t* idx = &mesh.indices[3 * std::size_t(tri.primitive)];
  const std::span<const Vec3f> p = world.rays.positions(tri.geometry);
  const Vec3f a = p[idx[0]], b = p[idx[1]], c = p[idx[2]];
  const float r = std::sqrt(uv.x);
  const Vec2f bary = {r * (1 - uv.y), r * uv.y};
  return {i, a * (1 - r) + b * bary.x + c * bary.y, normalize(cross(b - a, c - a)), bary};
}

Vec3f emission_at(const World& world, const EmitterPoint& point) {
  const Emitters::Triangle& tri = world.emitters.triangles[point.triangle];
  const Mesh& mesh = world.meshes[tri.geometry].mesh;
  const Material& m = world.materials[mesh.parts[mesh.triangle_part[tri.primitive]].material];
  Vec3f emission = m.emission;
  if (m.emission_texture && !mesh.uvs.empty())
    emission *=
        m.emission_texture->sample(interpolate_uv(mesh, tri.primitive, point.barycentrics.x, point.barycentrics.y));
  return emission;
}

float emitter_pdf(const World& world, const Hit& hit, Vec3f dir) {
  const Emitters& e = world.emitters;
  const std::vector<std::int32_t>& index = e.index[hit.geometry];
  if (index.empty() || index[hit.primitive] < 0) return 0;
  const std::size_t i = std::size_t(index[hit.primitive]);
  const float cos_light = std::abs(dot(normalize(hit.ng), dir));
  const float d = hit.t;
  return cos_light > 0 ? e.density(i) * d * d / cos_light : 0.0f;
}

}  // namespace finray::render
