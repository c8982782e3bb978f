#include "core/mesh.h"

#include <cmath>
#include <stdexcept>

namespace finray {

void validate_mesh(const Mesh& mesh) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("invalid mesh: " + what); };
  const std::size_t nv = mesh.positions.size();
  if (nv == 0) fail("it has no vertices");
  if (mesh.indices.empty()) fail("it has no triangles");
  if (mesh.indices.size() % 3 != 0) fail(std::to_string(mesh.indices.size()) + " indices is not a multiple of 3");
  if (mesh.normals.size() != nv)
    fail(std::to_string(mesh.normals.size()) + " normals for " + std::to_string(nv) + " vertices");
  if (!mesh.colors.empty() && mesh.colors.size() != nv)
    fail(std::to_string(mesh.colors.size()) + " colours for " + std::to_string(nv) + " vertices");
  if (!mesh.uvs.empty() && mesh.uvs.size() != nv)
    fail(std::to_string(mesh.uvs.size()) + " texture coordinates for " + std::to_string(nv) + " vertices");
  if (!mesh.uvs2.empty() && mesh.uvs2.size() != nv)
    fail(std::to_string(mesh.uvs2.size()) + " second texture coordinates for " + std::to_string(nv) + " vertices");
  if (mesh.triangle_part.size() != triangle_count(mesh))
    fail(std::to_string(mesh.triangle_part.size()) + " triangle part ids for " + std::to_string(triangle_count(mesh)) +
         " triangles");
  if (mesh.parts.empty()) fail("it has no parts");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= nv)
      fail("index " + std::to_string(i) + " refers to vertex " + std::to_string(mesh.indices[i]) + " of " +
           std::to_string(nv));
  for (std::size_t i = 0; i < nv; ++i)
    if (!isfinite(mesh.positions[i]) || !isfinite(mesh.normals[i]))
      fail("vertex " + std::to_string(i) + " has a non-finite position or normal");
  for (std::size_t t = 0; t < mesh.triangle_part.size(); ++t)
    if (mesh.triangle_part[t] >= mesh.parts.size())
      fail("triangle " + std::to_string(t) + " has part " + std::to_string(mesh.triangle_part[t]) + " of " +
           std::to_string(mesh.parts.size()));
}

std::vector<Vec3f> compute_normals(const std::vector<Vec3f>& positions, const std::vector<std::uint32_t>& indices) {
  std::vector<Vec3f> normals(positions.size(), Vec3f{});
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    const Vec3f a = positions[indices[i]], b = positions[indices[i + 1]], c = positions[indices[i + 2]];
    const Vec3f n = cross(b - a, c - a);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) normals[indices[i + k]] += n;
  }
  for (Vec3f& n : normals) {
    const float l = length(n);
    n = l > 0 ? n / l : Vec3f{0, 1, 0};
  }
  return normals;
}

void append_geometry(Mesh& mesh, const Mesh& other) {
  const auto vertex_offset = static_cast<std::uint32_t>(mesh.positions.size());
  // Colours where either has them, white where the other has none.
  const bool colors = !mesh.colors.empty() || !other.colors.empty();
  if (colors) mesh.colors.resize(vertex_offset, {1, 1, 1});
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  mesh.normals.insert(mesh.normals.end(), other.normals.begin(), other.normals.end());
  if (colors) {
    if (other.colors.empty()) mesh.colors.resize(mesh.positions.size(), {1, 1, 1});
    else mesh.colors.insert(mesh.colors.end(), other.colors.begin(), other.colors.end());
  }
  for (auto set : {&Mesh::uvs, &Mesh::uvs2}) {
    std::vector<Vec2f>& to = mesh.*set;
    const std::vector<Vec2f>& from = other.*set;
    if (to.empty() && from.empty()) continue;
    to.resize(vertex_offset, Vec2f{});
    if (from.empty()) to.resize(mesh.positions.size(), Vec2f{});
    else to.insert(to.end(), from.begin(), from.end());
  }
  for (std::uint32_t i : other.indices) mesh.indices.push_back(i + vertex_offset);
  mesh.triangle_part.insert(mesh.triangle_part.end(), other.triangle_part.begin(), other.triangle_part.end());
}

Mesh keep_triangles(const Mesh& mesh, const std::vector<bool>& keep) {
  Mesh out;
  out.parts = mesh.parts;
  std::vector<std::uint32_t> index(mesh.positions.size(), UINT32_MAX);
  for (std::size_t t = 0; t < triangle_count(mesh); ++t)
    if (keep[t])
      for (int k = 0; k < 3; ++k) index[mesh.indices[3 * t + std::size_t(k)]] = 0;
  for (std::uint32_t i = 0; i < index.size(); ++i) {
    if (index[i] == UINT32_MAX) continue;
    index[i] = std::uint32_t(out.positions.size());
    out.positions.push_back(mesh.positions[i]);
    out.normals.push_back(mesh.normals[i]);
    if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[i]);
    if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[i]);
    if (!mesh.uvs2.empty()) out.uvs2.push_back(mesh.uvs2[i]);
  }
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    if (!keep[t]) continue;
    for (int k = 0; k < 3; ++k) out.indices.push_back(index[mesh.indices[3 * t + std::size_t(k)]]);
    out.triangle_part.push_back(mesh.triangle_part[t]);
  }
  return out;
}

Mesh make_uv_sphere(Vec3f centre, float radius, int rings, std::uint32_t part) {
  Mesh m;
  const int segs = 2 * rings;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segs; ++j) {
      const float th = kPi * float(i) / float(rings), ph = 2 * kPi * float(j) / float(segs);
      const Vec3f n = {std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
      m.positions.push_back(centre + n * radius);
      m.normals.push_back(n);
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const auto v = std::uint32_t(i * (segs + 1) + j), w = v + std::uint32_t(segs + 1);
      // The rings at the poles are one point repeated: their zero-area halves are left out.
      if (i != 0) m.indices.insert(m.indices.end(), {v, v + 1, w + 1});
      if (i != rings - 1) m.indices.insert(m.indices.end(), {v, w + 1, w});
    }
  m.triangle_part.assign(m.indices.size() / 3, part);
  return m;
}

Bounds3f compute_bounds(const std::vector<Vec3f>& positions) {
  Bounds3f b;
  for (const Vec3f& p : positions) {
    b.lo = min(b.lo, p);
    b.hi = max(b.hi, p);
  }
  return b;
}

}  // namespace finray
