#include "fish/levels_of_detail.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <regex>
#include <unordered_map>

#include "core/components.h"

namespace finray::fish {
namespace {

struct Group {
  std::string name;
  std::vector<std::uint32_t> vertices;  // ascending
  std::size_t triangles = 0;
  Bounds3f box;
  bool lod_named = false;  // the name has a LOD token...
  std::string base;        // ...and this is the name without it
};

// The model's meshes, and which of them each part belongs to.
struct Groups {
  std::vector<Group> groups;
  std::vector<std::size_t> of_part;
};

Groups mesh_groups(const Mesh& mesh) {
  static const std::regex lod_token("(^|[_.\\- ])lod[_.\\- ]?[0-9]+", std::regex::icase);
  Groups out;
  std::vector<Group>& groups = out.groups;
  std::vector<std::size_t>& group_of_part = out.of_part;
  std::unordered_map<std::string, std::size_t> of_name;
  for (const MeshPart& part : mesh.parts) {
    const std::string name = part.name.substr(0, part.name.find('/'));
    const auto [it, added] = of_name.try_emplace(name, groups.size());
    if (added) {
      Group g{.name = name};
      g.lod_named = std::regex_search(name, lod_token);
      if (g.lod_named) g.base = std::regex_replace(name, lod_token, "");
      groups.push_back(std::move(g));
    }
    group_of_part.push_back(it->second);
  }
  std::vector<std::size_t> group_of_vertex(mesh.positions.size(), SIZE_MAX);
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const std::size_t g = group_of_part[mesh.triangle_part[t]];
    ++groups[g].triangles;
    for (int k = 0; k < 3; ++k) group_of_vertex[mesh.indices[3 * t + std::size_t(k)]] = g;
  }
  for (std::uint32_t i = 0; i < group_of_vertex.size(); ++i)
    if (const std::size_t g = group_of_vertex[i]; g != SIZE_MAX) {
      groups[g].vertices.push_back(i);
      groups[g].box.lo = min(groups[g].box.lo, mesh.positions[i]);
      groups[g].box.hi = max(groups[g].box.hi, mesh.positions[i]);
    }
  return out;
}

// Intersection over union of two boxes, each side at least `floor` long (a
// flat mesh has a box of no volume).
float box_overlap(const Bounds3f& a, const Bounds3f& b, float floor) {
  float inter = 1, va = 1, vb = 1;
  for (int k = 0; k < 3; ++k) {
    const float alo = a.lo[k], ahi = std::max(a.hi[k], alo + floor), blo = b.lo[k],
                bhi = std::max(b.hi[k], blo + floor);
    inter *= std::max(0.0f, std::min(ahi, bhi) - std::max(alo, blo));
    va *= ahi - alo, vb *= bhi - blo;
  }
  return inter / (va + vb - inter);
}

// Whether nearly all of `coarse`'s vertices (up to 2,000 of them, evenly
// chosen) lie within `reach` of a vertex of `fine`.
bool lies_on(const Mesh& mesh, const Group& coarse, const Group& fine, float reach) {
  auto cell = [&](Vec3f p) {
    return std::array<long, 3>{long(std::floor(p.x / reach)), long(std::floor(p.y / reach)),
                               long(std::floor(p.z / reach))};
  };
  auto key = [](const std::array<long, 3>& c) {
    return std::uint64_t(c[0] & 0x1fffff) << 42 | std::uint64_t(c[1] & 0x1fffff) << 21 | std::uint64_t(c[2] & 0x1fffff);
  };
  std::unordered_multimap<std::uint64_t, std::uint32_t> grid;
  for (std::uint32_t i : fine.vertices) grid.emplace(key(cell(mesh.positions[i])), i);
  const std::size_t step = std::max<std::size_t>(1, coarse.vertices.size() / 2000);
  std::size_t tried = 0, near = 0;
  for (std::size_t j = 0; j < coarse.vertices.size(); j += step) {
    const Vec3f p = mesh.positions[coarse.vertices[j]];
    const std::array<long, 3> c = cell(p);
    bool found = false;
    for (long dx = -1; dx <= 1 && !found; ++dx)
      for (long dy = -1; dy <= 1 && !found; ++dy)
        for (long dz = -1; dz <= 1 && !found; ++dz) {
          const auto [lo, hi] = grid.equal_range(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          for (auto it = lo; it != hi && !found; ++it) found = distance(mesh.positions[it->second], p) <= reach;
        }
    ++tried, near += found;
  }
  return float(near) >= kOnSurfaceFraction * float(tried);
}

}  // namespace

std::vector<std::string> keep_finest_level_of_detail(Mesh& mesh, const std::string& file) {
  const Groups grouped = mesh_groups(mesh);
  const std::vector<Group>& groups = grouped.groups;
  if (groups.size() < 2 || groups.size() > 1000) return {};
  const Bounds3f all = compute_bounds(mesh.positions);
  const float diagonal = length(all.hi - all.lo);
  if (!(diagonal > 0)) return {};
  auto big = [&](const Group& g) { return length(g.box.hi - g.box.lo) >= 0.5f * diagonal; };

  Components sets(groups.size());
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      const Group& ga = groups[a];
      const Group& gb = groups[b];
      if (ga.vertices.empty() || gb.vertices.empty()) continue;
      const bool named = ga.lod_named && gb.lod_named && ga.base == gb.base;
      const Group& coarse = ga.triangles <= gb.triangles ? ga : gb;
      const Group& fine = ga.triangles <= gb.triangles ? gb : ga;
      const bool placed = big(ga) && big(gb) && box_overlap(ga.box, gb.box, 1e-3f * diagonal) >= kSameBoxOverlap &&
                          lies_on(mesh, coarse, fine, kOnSurfaceDistance * diagonal);
      if (named || placed) sets.join(std::uint32_t(a), std::uint32_t(b));
    }

  std::vector<bool> keep_group(groups.size(), true);
  std::vector<std::string> warnings;
  for (std::size_t r = 0; r < groups.size(); ++r) {
    std::vector<std::size_t> set;
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (sets.find(std::uint32_t(g)) == r) set.push_back(g);
    if (set.size() < 2) continue;
    const std::size_t finest = *std::max_element(set.begin(), set.end(), [&](std::size_t a, std::size_t b) {
      return groups[a].triangles < groups[b].triangles;
    });
    std::string dropped;
    for (std::size_t g : set)
      if (g != finest) {
        keep_group[g] = false;
        dropped += (dropped.empty() ? "\"" : ", \"") + groups[g].name + "\"";
      }
    warnings.push_back(file + ": " + (set.size() > 2 ? "meshes " : "mesh ") + dropped +
                       (set.size() > 2 ? " are coarser levels" : " is a coarser level") + " of detail of \"" +
                       groups[finest].name + "\" (the same fish in the same place): only \"" + groups[finest].name +
                       "\" is used; fish.mesh chooses another");
  }
  if (warnings.empty()) return warnings;

  std::vector<bool> keep(triangle_count(mesh));
  for (std::size_t t = 0; t < keep.size(); ++t) keep[t] = keep_group[grouped.of_part[mesh.triangle_part[t]]];
  mesh = keep_triangles(mesh, keep);
  return warnings;
}

}  // namespace finray::fish
