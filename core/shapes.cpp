#include "core/shapes.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace finray {
namespace {

std::uint32_t add_vertex(Mesh& mesh, Vec3f p, Vec3f n) {
  mesh.positions.push_back(p);
  mesh.normals.push_back(n);
  if (!mesh.colors.empty()) mesh.colors.push_back({1, 1, 1});
  if (!mesh.uvs.empty()) mesh.uvs.push_back({0, 0});
  return std::uint32_t(mesh.positions.size() - 1);
}

void add_triangle(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t part) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
  mesh.triangle_part.push_back(part);
}

// Two quads' worth of triangles between rings [a, a + n) and [b, b + n), closed around.
void join_rings(Mesh& mesh, std::uint32_t a, std::uint32_t b, int n, std::uint32_t part) {
  for (int k = 0; k < n; ++k) {
    const std::uint32_t k1 = std::uint32_t((k + 1) % n);
    add_triangle(mesh, a + k, b + k1, b + k, part);
    add_triangle(mesh, a + k, a + k1, b + k1, part);
  }
}

// A flat cap: a centre vertex fanned to a ring; the fan turns with the ring's
// angle (its normal along d x ... = the tube's direction) unless `reverse`.
void cap(Mesh& mesh, Vec3f centre, Vec3f normal, std::span<const Vec3f> ring, bool reverse, std::uint32_t part) {
  const std::uint32_t c = add_vertex(mesh, centre, normal);
  const std::uint32_t first = std::uint32_t(mesh.positions.size());
  for (Vec3f p : ring) add_vertex(mesh, p, normal);
  const int n = int(ring.size());
  for (int k = 0; k < n; ++k) {
    const std::uint32_t a = first + k, b = first + std::uint32_t((k + 1) % n);
    reverse ? add_triangle(mesh, c, b, a, part) : add_triangle(mesh, c, a, b, part);
  }
}

// A right-handed frame (t, b = d x t) across a unit direction d.
void across(Vec3f d, Vec3f& t, Vec3f& b) {
  Vec3f unused;
  make_basis(d, t, unused);
  b = cross(d, t);
}

}  // namespace

void append_tube(Mesh& mesh, std::span<const Vec3f> line, float radius, std::uint32_t part, int sides) {
  if (line.size() < 2 || sides < 3) throw std::invalid_argument("append_tube: needs 2 points and 3 sides");
  const std::size_t n = line.size();
  // Each point's direction: the mitre of the segments beside it (the last
  // non-zero one carried over repeated points).
  std::vector<Vec3f> segment(n - 1);
  Vec3f last = {1, 0, 0};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3f d = line[i + 1] - line[i];
    if (length(d) > 0) last = normalize(d);
    segment[i] = last;
  }
  for (std::size_t i = n - 1; i-- > 0;)  // leading repeats take the first real direction
    if (length(line[i + 1] - line[i]) == 0 && i + 1 < n - 1) segment[i] = segment[i + 1];
  std::vector<Vec3f> dir(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f sum = segment[std::min(i, n - 2)] + segment[i > 0 ? i - 1 : 0];
    dir[i] = length(sum) > 1e-6f ? normalize(sum) : segment[std::min(i, n - 2)];
  }
  Vec3f t, b;
  across(dir[0], t, b);
  std::vector<Vec3f> ring(static_cast<std::size_t>(sides));
  std::vector<Vec3f> first_ring, last_ring;
  const std::uint32_t start = std::uint32_t(mesh.positions.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {  // parallel transport: remove the part of t along the new direction
      const Vec3f tt = t - dir[i] * dot(t, dir[i]);
      if (length(tt) > 1e-6f) t = normalize(tt), b = cross(dir[i], t);
      else across(dir[i], t, b);
    }
    for (int k = 0; k < sides; ++k) {
      const float a = 2 * kPi * float(k) / float(sides);
      const Vec3f nrm = t * std::cos(a) + b * std::sin(a);
      ring[std::size_t(k)] = line[i] + nrm * radius;
      add_vertex(mesh, ring[std::size_t(k)], nrm);
    }
    if (i == 0) first_ring = ring;
    if (i + 1 == n) last_ring = ring;
  }
  for (std::size_t i = 0; i + 1 < n; ++i)
    join_rings(mesh, start + std::uint32_t(i * std::size_t(sides)), start + std::uint32_t((i + 1) * std::size_t(sides)),
               sides, part);
  cap(mesh, line[0], -dir[0], first_ring, true, part);
  cap(mesh, line[n - 1], dir[n - 1], last_ring, false, part);
}

void append_arrow(Mesh& mesh, Vec3f from, Vec3f to, float radius, std::uint32_t part, float head_radius) {
  if (head_radius <= 0) head_radius = 2.5f * radius;
  const Vec3f neck = lerp(from, to, 0.8f);
  const std::array<Vec3f, 2> shaft = {from, neck};
  append_tube(mesh, shaft, radius, part);
  // The cone: a ring at the neck fanned to the tip (sloped normals), closed by a cap.
  constexpr int kSides = 12;
  Vec3f d = to - from;
  d = length(d) > 0 ? normalize(d) : Vec3f{1, 0, 0};
  Vec3f t, b;
  across(d, t, b);
  const float slope = head_radius / std::max(distance(neck, to), 1e-12f);
  std::array<Vec3f, kSides> ring;
  const std::uint32_t first = std::uint32_t(mesh.positions.size());
  for (int k = 0; k < kSides; ++k) {
    const float a = 2 * kPi * float(k) / kSides;
    const Vec3f out = t * std::cos(a) + b * std::sin(a);
    ring[std::size_t(k)] = neck + out * head_radius;
    add_vertex(mesh, ring[std::size_t(k)], normalize(out + d * slope));
  }
  for (int k = 0; k < kSides; ++k) {
    const std::uint32_t tip = add_vertex(
        mesh, to,
        normalize((t * std::cos(2 * kPi * (k + 0.5f) / kSides) + b * std::sin(2 * kPi * (k + 0.5f) / kSides)) +
                  d * slope));
    add_triangle(mesh, first + k, first + std::uint32_t((k + 1) % kSides), tip, part);
  }
  cap(mesh, neck, -d, ring, true, part);
}

void append_box(Mesh& mesh, Vec3f lo, Vec3f hi, std::array<int, 3> divisions, std::uint32_t part) {
  for (int d : divisions)
    if (d < 1) throw std::invalid_argument("append_box: every axis needs at least one division");
  // Each face: the axis it faces along (a) and the sign, gridded over the other two (u, v) with u x v = outward.
  for (int a = 0; a < 3; ++a)
    for (int sign : {-1, 1}) {
      int u = (a + 1) % 3, v = (a + 2) % 3;
      if (sign < 0) std::swap(u, v);
      Vec3f n = {};
      n[a] = float(sign);
      const std::uint32_t first = std::uint32_t(mesh.positions.size());
      const int nu = divisions[std::size_t(u)], nv = divisions[std::size_t(v)];
      for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
          Vec3f p;
          p[a] = sign > 0 ? hi[a] : lo[a];
          p[u] = lo[u] + (hi[u] - lo[u]) * float(i) / float(nu);
          p[v] = lo[v] + (hi[v] - lo[v]) * float(j) / float(nv);
          add_vertex(mesh, p, n);
        }
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
          const std::uint32_t c = first + std::uint32_t(j * (nu + 1) + i);
          add_triangle(mesh, c, c + 1, c + std::uint32_t(nu + 2), part);
          add_triangle(mesh, c, c + std::uint32_t(nu + 2), c + std::uint32_t(nu + 1), part);
        }
    }
}

}  // namespace finray
