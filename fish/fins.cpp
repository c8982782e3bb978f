#include "fish/fins.h"

#include <algorithm>
#include <cstring>
#include <numbers>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "core/components.h"
#include "core/texture.h"

namespace finray::fish {

namespace {

// Passes of refine_coarse_fins: each halves the fins' edges at most.
constexpr int kMaxRefinePasses = 8;

// The body's frame: d from snout to tail, y dorsal, z = d x y to the left.
struct BodyFrame {
  Vec3f start, d, y, z;
  float length;
  explicit BodyFrame(const FishModel& m) : start(m.axis_start) {
    length = distance(m.axis_start, m.axis_end);
    d = normalize(m.axis_end - m.axis_start);
    y = normalize(m.up - d * dot(m.up, d));
    z = cross(d, y);
  }
  Vec3f local(Vec3f p) const {
    const Vec3f r = p - start;
    return {dot(r, d), dot(r, y), dot(r, z)};
  }
  float radial(Vec3f p) const {
    const Vec3f l = local(p);
    return std::hypot(l.y, l.z);
  }
};

// Largest eigenvector of a symmetric 3x3 matrix, by power iteration.
Vec3f principal_direction(const float (&m)[3][3], Vec3f guess) {
  Vec3f v = guess;
  for (int it = 0; it < 64; ++it) {
    const Vec3f w = {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                     m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    if (length(w) < 1e-20f) return guess;
    v = normalize(w);
  }
  return v;
}

// sqrt(smallest / largest) eigenvalue of the points' covariance: 0 for a plane, 1 for a ball.
float flatness(const Mesh& mesh, const std::vector<std::uint32_t>& verts) {
  Vec3f mean{};
  for (std::uint32_t i : verts) mean += mesh.positions[i];
  mean = mean / float(verts.size());
  float m[3][3] = {};
  for (std::uint32_t i : verts) {
    const Vec3f r = mesh.positions[i] - mean;
    const float v[3] = {r.x, r.y, r.z};
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) m[p][q] += v[p] * v[q];
  }
  // Eigenvalues of the symmetric 3x3 matrix in closed form (Smith 1961).
  const double q = (double(m[0][0]) + m[1][1] + m[2][2]) / 3;
  const double p1 = double(m[0][1]) * m[0][1] + double(m[0][2]) * m[0][2] + double(m[1][2]) * m[1][2];
  const double p2 =
      (m[0][0] - q) * (m[0][0] - q) + (m[1][1] - q) * (m[1][1] - q) + (m[2][2] - q) * (m[2][2] - q) + 2 * p1;
  const double p = std::sqrt(p2 / 6);
  if (p <= 0) return 1.0f;  // isotropic
  double b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[i][j] = (m[i][j] - (i == j ? q : 0)) / p;
  const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                     b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
  const double phi = std::acos(std::clamp(det / 2, -1.0, 1.0)) / 3;
  const double largest = q + 2 * p * std::cos(phi), smallest = q + 2 * p * std::cos(phi + 2 * std::numbers::pi / 3);
  return largest > 0 ? float(std::sqrt(std::max(0.0, smallest) / largest)) : 1.0f;
}

// Vertices at the same place (UV and normal seams split them) join.
void join_coincident(const Mesh& mesh, Components& c) {
  std::unordered_map<std::uint64_t, std::uint32_t> seen;
  for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3f p = mesh.positions[i];
    std::uint32_t bits[3];
    std::memcpy(bits, &p, sizeof bits);
    const std::uint64_t key = (std::uint64_t(bits[0]) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(bits[1]) << 21) ^
                              (std::uint64_t(bits[2]) * 0xC2B2AE3D27D4EB4Full);
    auto [it, fresh] = seen.emplace(key, i);
    if (!fresh && mesh.positions[it->second] == p) c.join(i, it->second);
  }
}

// The mesh's connected surfaces (over its edges, and between vertices at the
// same place): each vertex's, and whether the piece of it the vertex is on
// (over the edges alone) has a boundary (an edge of one triangle).
struct Surfaces {
  std::vector<std::uint32_t> of;  // a representative vertex of each vertex's surface
  std::vector<bool> open;
};
Surfaces connected_surfaces(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::unordered_map<std::uint64_t, int> edges;
  Components c(n);
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t i = mesh.indices[t + std::size_t(a)], j = mesh.indices[t + std::size_t((a + 1) % 3)];
      c.join(i, j);
      ++edges[(std::uint64_t(std::min(i, j)) << 32) | std::max(i, j)];
    }
  std::vector<bool> open_root(n, false);
  for (const auto& [key, count] : edges)
    if (count == 1) open_root[c.find(std::uint32_t(key >> 32))] = true;
  Surfaces s{std::vector<std::uint32_t>(n), std::vector<bool>(n)};
  for (std::uint32_t i = 0; i < n; ++i) s.open[i] = open_root[c.find(i)];
  // Pieces split at seams (vertices at the same place) are one surface.
  join_coincident(mesh, c);
  for (std::uint32_t i = 0; i < n; ++i) s.of[i] = c.find(i);
  return s;
}

// Each vertex's local thickness (fins.h, find_fins), and whether it is thin
// enough to grow a sheet through (`thin`) or to seed one (`fin_like`).
struct Thickness {
  std::vector<float> thickness;
  std::vector<bool> thin, fin_like;
};
Thickness measure_thickness(const FishModel& model, const BodyFrame& body, const RayCast& cast,
                            const FinSearch& search) {
  const Mesh& mesh = model.mesh;
  const std::size_t n = mesh.positions.size();
  // Normals from the triangles, turned outward where the model's own normals
  // say the winding is the other way round.
  std::vector<Vec3f> normals = compute_normals(mesh.positions, mesh.indices);
  if (mesh.normals.size() == n)
    for (std::uint32_t i = 0; i < n; ++i)
      if (dot(normals[i], mesh.normals[i]) < 0) normals[i] = normals[i] * -1.0f;

  const float eps = 1e-5f * body.length;
  const Surfaces surfaces = connected_surfaces(mesh);
  Thickness out{std::vector<float>(n, 0), std::vector<bool>(n, false), std::vector<bool>(n, false)};
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3f inward = normals[i] * -1.0f;
    // From an open sheet (a fin made as one surface, a card) a ray that
    // enters something, or meets another surface (the body the fin lies
    // along, or is sunk into), finds no thickness: the sheet has none.
    const std::optional<RayHit> hit = cast(mesh.positions[i] + inward * eps, inward, 10 * body.length);
    const bool elsewhere = hit && (dot(hit->ng, inward) < 0 ||
                                   surfaces.of[mesh.indices[3 * std::size_t(hit->triangle)]] != surfaces.of[i]);
    if (hit && !(surfaces.open[i] && elsewhere)) out.thickness[i] = hit->t + eps;
    const float limit =
        std::min(search.max_thickness * body.length, search.thin_ratio * body.radial(mesh.positions[i]));
    // Hysteresis: sheets are seeded where clearly thin and grow through
    // vertices up to twice as thick, so that a fin's thickening base joins it.
    out.thin[i] = out.thickness[i] < 2 * limit;
    out.fin_like[i] = out.thickness[i] < limit;
  }
  return out;
}

// The connected sheets of thin vertices (over the mesh's edges, and between
// vertices at the same place), keyed by a representative vertex.
std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> thin_sheets(const Mesh& mesh,
                                                                          const std::vector<bool>& thin) {
  const std::size_t n = mesh.positions.size();
  Components comp(n);
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t i = mesh.indices[t + std::size_t(a)], j = mesh.indices[t + std::size_t((a + 1) % 3)];
      if (thin[i] && thin[j]) comp.join(i, j);
    }
  {
    Components same(n);
    join_coincident(mesh, same);
    for (std::uint32_t i = 0; i < n; ++i)
      if (thin[i] && thin[same.find(i)]) comp.join(i, same.find(i));
  }
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> sheets;
  for (std::uint32_t i = 0; i < n; ++i)
    if (thin[i]) sheets[comp.find(i)].push_back(i);
  return sheets;
}

// Where a sheet is in the body's frame names its kind (our choice of bounds,
// from the species' and the models' fins): caudal in the last quarter,
// spanning both sides of the axis by kCaudalSpan of the length or reaching
// past kCaudalReach of it; pectoral on the flank; dorsal above; pelvic below
// the front half, anal below the back half.
constexpr float kCaudalFrom = 0.75f, kCaudalSpan = 0.03f, kCaudalReach = 0.95f;
FinKind fin_kind(const BodyFrame& body, Vec3f centre, Vec3f lo, Vec3f hi) {
  const float s = centre.x / body.length, span = kCaudalSpan * body.length;
  if (s > kCaudalFrom && ((lo.y < -span && hi.y > span) || hi.x > kCaudalReach * body.length)) return FinKind::caudal;
  if (std::abs(centre.z) >= std::abs(centre.y)) return FinKind::pectoral;
  if (centre.y > 0) return FinKind::dorsal;
  return s < 0.5f ? FinKind::pelvic : FinKind::anal;
}

// Head to tail, then left before right, so that names and order are
// deterministic; two sheets of one kind and side are told apart by number.
void order_and_number(std::vector<FoundFin>& found) {
  std::sort(found.begin(), found.end(), [](const FoundFin& a, const FoundFin& b) {
    return a.station != b.station ? a.station < b.station : a.fin.side > b.fin.side;
  });
  std::unordered_map<std::string, int> count;
  for (const FoundFin& f : found) ++count[f.fin.part];
  std::unordered_map<std::string, int> seen;
  for (FoundFin& f : found)
    if (count[f.fin.part] > 1) {
      const int n = ++seen[f.fin.part];
      f.fin.part += '_';  // appended in two steps: GCC 12 warns falsely (-Wrestrict) on "_" + a temporary
      f.fin.part += std::to_string(n);
    }
}

// Where a fin of `kind` whose outline is `vertices` joins the body: those of
// them sharing an edge with the rest of the mesh (outside the fin's `sheet`)
// or, for a separate sheet, the tenth of them nearest the body.
std::vector<std::uint32_t> fin_roots(const Mesh& mesh, const BodyFrame& body, FinKind kind,
                                     const std::vector<std::uint32_t>& sheet,
                                     const std::vector<std::uint32_t>& vertices) {
  std::vector<bool> in(mesh.positions.size(), false);
  for (std::uint32_t i : sheet) in[i] = true;

  std::vector<bool> root(mesh.positions.size(), false);
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t i = mesh.indices[t + std::size_t(a)], j = mesh.indices[t + std::size_t((a + 1) % 3)];
      if (in[i] != in[j]) root[in[i] ? i : j] = true;
    }
  std::vector<std::uint32_t> roots;
  for (std::uint32_t i : vertices)
    if (root[i]) roots.push_back(i);
  if (roots.size() < 2) {
    auto nearness = [&](std::uint32_t i) {
      const Vec3f l = body.local(mesh.positions[i]);
      switch (kind) {
        case FinKind::dorsal:
          return l.y;
        case FinKind::anal:
          return -l.y;
        case FinKind::caudal:
          return l.x;
        default:
          return std::hypot(l.y, l.z);
      }
    };
    roots = vertices;
    const std::size_t keep = std::max<std::size_t>(2, roots.size() / 10);
    std::nth_element(roots.begin(), roots.begin() + std::ptrdiff_t(keep - 1), roots.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return nearness(a) < nearness(b); });
    roots.resize(keep);
  }
  return roots;
}

}  // namespace

std::vector<std::uint32_t> part_vertices(const Mesh& mesh, std::string_view name) {
  std::uint32_t part = 0;
  while (part < mesh.parts.size() && mesh.parts[part].name != name) ++part;
  if (part == mesh.parts.size()) return {};
  std::vector<bool> in(mesh.positions.size(), false);
  for (std::size_t t = 0; t < mesh.triangle_part.size(); ++t)
    if (mesh.triangle_part[t] == part)
      for (int k = 0; k < 3; ++k) in[mesh.indices[3 * t + std::size_t(k)]] = true;
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < in.size(); ++i)
    if (in[i]) out.push_back(i);
  return out;
}

std::vector<std::uint32_t> select_vertices(const Mesh& mesh, const FinRegion& r) {
  std::vector<bool> in(mesh.positions.size(), true);
  if (!r.part.empty()) {
    std::fill(in.begin(), in.end(), false);
    for (std::uint32_t i : part_vertices(mesh, r.part)) in[i] = true;
  }
  if (!r.vertices.empty()) {
    std::vector<bool> listed(mesh.positions.size(), false);
    for (std::uint32_t i : r.vertices) {
      if (i >= mesh.positions.size())
        throw std::invalid_argument("fin \"" + r.name + "\": vertex " + std::to_string(i) +
                                    " is out of range (the mesh has " + std::to_string(mesh.positions.size()) + ")");
      listed[i] = true;
    }
    for (std::size_t i = 0; i < in.size(); ++i) in[i] = in[i] && listed[i];
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3f p = mesh.positions[i];
    if (!in[i]) continue;
    if (r.box && !(p.x >= r.box->first.x && p.y >= r.box->first.y && p.z >= r.box->first.z && p.x <= r.box->second.x &&
                   p.y <= r.box->second.y && p.z <= r.box->second.z))
      continue;
    if (r.sphere && distance(p, r.sphere->first) > r.sphere->second) continue;
    if (r.half_space && dot(p - r.half_space->first, r.half_space->second) < 0) continue;
    out.push_back(i);
  }
  if (out.size() < 3)
    throw std::invalid_argument("fin \"" + r.name + "\" selects " + std::to_string(out.size()) +
                                " vertices of the mesh: a fin needs at least 3");
  return out;
}

namespace {

// Each vertex's share of the mesh's area: a third of each triangle's it is in.
std::vector<float> vertex_areas(const Mesh& mesh) {
  std::vector<float> area(mesh.positions.size(), 0);
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const std::uint32_t* v = &mesh.indices[3 * t];
    const float a =
        0.5f * length(cross(mesh.positions[v[1]] - mesh.positions[v[0]], mesh.positions[v[2]] - mesh.positions[v[0]]));
    for (int k = 0; k < 3; ++k) area[v[k]] += a / 3;
  }
  return area;
}

// Whether each vertex is seen: false only where every triangle through it has
// a cut-out material (alpha mask or blend) transparent at the vertex.
std::vector<bool> opaque_vertices(const FishModel& model) {
  const Mesh& mesh = model.mesh;
  std::vector<int> seen(mesh.positions.size(), -1);  // -1 no cut-out triangle, 0 transparent, 1 opaque
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const Material* m =
        mesh.triangle_part[t] < mesh.parts.size() && mesh.parts[mesh.triangle_part[t]].material < model.materials.size()
            ? &model.materials[mesh.parts[mesh.triangle_part[t]].material]
            : nullptr;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
      if (!m || m->alpha_mode == AlphaMode::opaque) {
        seen[i] = 1;
        continue;
      }
      float alpha = m->alpha;
      if (m->alpha_texture && !mesh.uvs.empty()) alpha *= m->alpha_texture->sample(mesh.uvs[i]).x;
      const bool shows = alpha >= (m->alpha_mode == AlphaMode::mask ? m->alpha_cutoff : 0.5f);
      seen[i] = std::max(seen[i], shows ? 1 : 0);
    }
  }
  std::vector<bool> out(seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) out[i] = seen[i] != 0;
  return out;
}

// The fin axis of the sheet `vertices` (ascending), fitted to the part of it
// that is the fin's visible `outline` (the whole sheet but for a card's
// transparent texels).
FinAxis fit_axis(const FishModel& model, FinKind kind, std::vector<std::uint32_t> vertices,
                 const std::vector<std::uint32_t>& outline, std::string name, float side) {
  if (outline.size() < 3) throw std::invalid_argument("fin \"" + name + "\" has fewer than 3 vertices");
  const Mesh& mesh = model.mesh;
  const BodyFrame body(model);
  std::vector<std::uint32_t> roots = fin_roots(mesh, body, kind, vertices, outline);
  Vec3f c{}, centroid{};
  for (std::uint32_t i : roots) c += mesh.positions[i];
  c = c / float(roots.size());
  for (std::uint32_t i : outline) centroid += mesh.positions[i];
  centroid = centroid / float(outline.size());

  FinAxis fin{.part = std::move(name), .kind = kind, .vertices = std::move(vertices), .roots = roots};
  fin.hinge = body.y;
  const float margin = 0.005f * body.length;
  if (kind == FinKind::pectoral || kind == FinKind::pelvic) {
    float far = 0;
    Vec3f tip = c;
    for (std::uint32_t i : outline)
      if (distance(mesh.positions[i], c) > far) far = distance(mesh.positions[i], c), tip = mesh.positions[i];
    if (far < 1e-6f * body.length) throw std::invalid_argument("fin \"" + fin.part + "\" has no extent");
    const Vec3f a = normalize(tip - c);
    // V: the fin's widest direction across its axis.
    float m[3][3] = {};
    for (std::uint32_t i : outline) {
      Vec3f r = mesh.positions[i] - c;
      r = r - a * dot(r, a);
      const float v[3] = {r.x, r.y, r.z};
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) m[p][q] += v[p] * v[q];
    }
    Vec3f guess = body.d - a * dot(body.d, a);
    if (length(guess) < 1e-3f) guess = body.y - a * dot(body.y, a);
    fin.reference = principal_direction(m, normalize(guess));
    fin.root = c;
    fin.tip = tip + a * margin;
    fin.side = side != 0 ? side : (dot(centroid - body.start, body.z) >= 0 ? 1.0f : -1.0f);
    return fin;
  }
  // Median and caudal fins: the axis runs through the root along the body
  // (median) or across it, dorsal to ventral (caudal), over the fin's extent.
  const Vec3f along = kind == FinKind::caudal ? body.y : body.d;
  float lo = 1e30f, hi = -1e30f;
  for (std::uint32_t i : outline) {
    const float p = dot(mesh.positions[i] - c, along);
    lo = std::min(lo, p), hi = std::max(hi, p);
  }
  if (hi - lo < 1e-6f * body.length) throw std::invalid_argument("fin \"" + fin.part + "\" has no extent");
  fin.root = c + along * (lo - margin);
  fin.tip = c + along * (hi + margin);
  Vec3f out = kind == FinKind::caudal ? body.d : centroid - c;
  out = out - along * dot(out, along);
  if (length(out) < 1e-6f * body.length) out = kind == FinKind::anal ? body.y * -1.0f : body.y;
  fin.reference = normalize(out);
  fin.side = 0;
  return fin;
}

}  // namespace

FinAxis fit_fin_axis(const FishModel& model, FinKind kind, std::vector<std::uint32_t> vertices, std::string name,
                     float side) {
  std::sort(vertices.begin(), vertices.end());
  return fit_axis(model, kind, vertices, vertices, std::move(name), side);
}

std::vector<FoundFin> find_fins(const FishModel& model, const RayCast& cast, const FinSearch& search,
                                std::vector<std::string>* skipped) {
  const Mesh& mesh = model.mesh;
  const BodyFrame body(model);
  const std::size_t n = mesh.positions.size();
  const Thickness thick = measure_thickness(model, body, cast, search);
  const std::size_t min_size = std::max<std::size_t>(8, std::size_t(search.min_fraction * float(n)));
  const std::vector<float> area = vertex_areas(mesh);
  const float min_area = search.min_area * std::accumulate(area.begin(), area.end(), 0.0f);
  const std::vector<bool> opaque = opaque_vertices(model);
  auto fit = [&](FinKind kind, std::vector<std::uint32_t> verts, const std::vector<std::uint32_t>& outline,
                 const std::string& name, float side) -> std::optional<FinAxis> {
    try {
      return fit_axis(model, kind, std::move(verts), outline, name, side);
    } catch (const std::invalid_argument& e) {
      if (skipped) skipped->push_back(std::string(e.what()) + ": it is left on the body");
      return std::nullopt;
    }
  };
  std::vector<FoundFin> found;
  std::vector<std::uint32_t> caudal, caudal_outline;  // a tail's lobes may be separate sheets: one fin
  float caudal_thickness = 0;
  bool caudal_coarse = false;
  for (auto& [key, verts] : thin_sheets(mesh, thick.thin)) {
    const auto like =
        std::size_t(std::count_if(verts.begin(), verts.end(), [&](std::uint32_t i) { return thick.fin_like[i]; }));
    float sheet_area = 0;
    for (std::uint32_t i : verts) sheet_area += area[i];
    // Many thin vertices, or a few spanning a fin's area (a card).
    const bool coarse = like < min_size;
    if (coarse && !(like >= 3 && sheet_area >= min_area)) continue;
    // The alpha's outline, once there are vertices enough to draw it.
    std::vector<std::uint32_t> outline;
    for (std::uint32_t i : verts)
      if (opaque[i] || coarse) outline.push_back(i);
    if (outline.size() < 3) continue;
    Vec3f centre{}, lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
    for (std::uint32_t i : outline) {
      const Vec3f l = body.local(mesh.positions[i]);
      centre += l, lo = min(lo, l), hi = max(hi, l);
    }
    centre = centre / float(outline.size());
    std::vector<float> t;
    for (std::uint32_t i : verts) t.push_back(thick.thickness[i]);
    std::nth_element(t.begin(), t.begin() + std::ptrdiff_t(t.size() / 2), t.end());
    const float median = t[t.size() / 2];
    // A sheet is much wider than it is thick, and flat (an eye, say, is neither).
    if (length(hi - lo) < search.min_aspect * median || flatness(mesh, verts) > search.max_flatness) continue;
    const FinKind kind = fin_kind(body, centre, lo, hi);
    if (kind == FinKind::caudal) {
      caudal.insert(caudal.end(), verts.begin(), verts.end());
      caudal_outline.insert(caudal_outline.end(), outline.begin(), outline.end());
      caudal_thickness = std::max(caudal_thickness, median);
      caudal_coarse = caudal_coarse || coarse;
      continue;
    }
    const bool paired = kind == FinKind::pectoral || kind == FinKind::pelvic;
    const float side = paired ? (centre.z >= 0 ? 1.0f : -1.0f) : 0.0f;
    std::string name = name_of(kind);
    if (paired) name += side > 0 ? "_left" : "_right";
    if (std::optional<FinAxis> fin = fit(kind, std::move(verts), outline, name, side))
      found.push_back({std::move(*fin), median, centre.x / body.length, coarse});
  }
  if (!caudal.empty()) {
    std::sort(caudal.begin(), caudal.end());
    float x = 0;
    for (std::uint32_t i : caudal_outline) x += body.local(mesh.positions[i]).x;
    const float s = x / float(caudal_outline.size()) / body.length;
    if (std::optional<FinAxis> fin = fit(FinKind::caudal, std::move(caudal), caudal_outline, "caudal", 0))
      found.push_back({std::move(*fin), caudal_thickness, s, caudal_coarse});
  }
  order_and_number(found);
  return found;
}

bool refine_coarse_fins(FishModel& model, const std::vector<FoundFin>& found, float max_edge) {
  Mesh& mesh = model.mesh;
  std::vector<bool> in_fin(mesh.positions.size(), false);
  for (const FoundFin& f : found)
    if (f.coarse)
      for (std::uint32_t i : f.fin.vertices) in_fin[i] = true;
  const float longest = max_edge * model.length;
  bool refined = false;
  for (int pass = 0; pass < kMaxRefinePasses; ++pass) {
    // The fins' edges too long, each given its midpoint (a new vertex).
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
    auto key = [](std::uint32_t a, std::uint32_t b) { return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b); };
    for (std::size_t t = 0; t < triangle_count(mesh); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = mesh.indices[3 * t + std::size_t(k)],
                            b = mesh.indices[3 * t + std::size_t((k + 1) % 3)];
        if (in_fin[a] && in_fin[b] && distance(mesh.positions[a], mesh.positions[b]) > longest &&
            midpoint.emplace(key(a, b), std::uint32_t(mesh.positions.size())).second) {
          mesh.positions.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
          mesh.normals.push_back(normalize(mesh.normals[a] + mesh.normals[b]));
          for (std::vector<Vec2f>* uvs : {&mesh.uvs, &mesh.uvs2})
            if (!uvs->empty()) uvs->push_back({0.5f * ((*uvs)[a].x + (*uvs)[b].x), 0.5f * ((*uvs)[a].y + (*uvs)[b].y)});
          if (!mesh.colors.empty()) mesh.colors.push_back(0.5f * (mesh.colors[a] + mesh.colors[b]));
          in_fin.push_back(true);
        }
      }
    if (midpoint.empty()) break;
    refined = true;
    // Every triangle with a split edge is split: into four with all three,
    // else fanned from its first midpoint (no triangle is degenerate).
    std::vector<std::uint32_t> indices, parts;
    for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
      std::uint32_t v[3], m[3];
      int split = 0;
      for (int k = 0; k < 3; ++k) v[k] = mesh.indices[3 * t + std::size_t(k)];
      for (int k = 0; k < 3; ++k) {
        const auto it = midpoint.find(key(v[k], v[(k + 1) % 3]));
        m[k] = it == midpoint.end() ? UINT32_MAX : it->second;
        split += it != midpoint.end();
      }
      auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        indices.insert(indices.end(), {a, b, c});
        parts.push_back(mesh.triangle_part[t]);
      };
      if (split == 3) {
        add(v[0], m[0], m[2]), add(m[0], v[1], m[1]), add(m[2], m[1], v[2]), add(m[0], m[1], m[2]);
        continue;
      }
      // The polygon's corners in order, from the first midpoint.
      std::vector<std::uint32_t> ring;
      for (int k = 0; k < 3; ++k) {
        ring.push_back(v[k]);
        if (m[k] != UINT32_MAX) ring.push_back(m[k]);
      }
      if (split > 0) {
        const int first = m[0] != UINT32_MAX ? 1 : m[1] != UINT32_MAX ? 2 : 3;
        std::rotate(ring.begin(), ring.begin() + first, ring.end());
      }
      for (std::size_t k = 1; k + 1 < ring.size(); ++k) add(ring[0], ring[k], ring[k + 1]);
    }
    mesh.indices = std::move(indices);
    mesh.triangle_part = std::move(parts);
  }
  return refined;
}

}  // namespace finray::fish
