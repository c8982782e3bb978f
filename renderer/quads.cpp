#include "renderer/quads.h"

#include <stdexcept>

namespace finray::render {

// Two triangles t0 = (a, b, c) and t1 = (a, c, d), each rotated from its own
// vertex order so that they share the diagonal a-c, make the quad
// (v0, v1, v2, v3) = (b, c, d, a). Embree splits it into (v0, v1, v3) and
// (v2, v3, v1) along that same diagonal and parametrises it from v0 along
// u toward v1 and v toward v3 (rtcore's quad geometry), so that a hit is
//   on (b, c, a) when u + v <= 1, weights b: 1 - u - v, c: u, a: v;
//   on (d, a, c) otherwise,        weights d: u + v - 1, a: 1 - u, c: 1 - v.
// layout: bits 0-1, the slot of a in t0 (t0's vertex order is a b c from
// there); bits 2-3, the slot of a in t1; bit 4, whether t1 exists. A lone
// triangle is (o0, o1, o2, o2), hit only on its first half as itself.
namespace {

constexpr std::uint8_t kPaired = 16;

// The slot in triangle t (three indices) where edge p -> q starts, or -1.
int edge_slot(const std::uint32_t* t, std::uint32_t p, std::uint32_t q) {
  for (int s = 0; s < 3; ++s)
    if (t[s] == p && t[(s + 1) % 3] == q) return s;
  return -1;
}

}  // namespace

Quads pair_triangles(std::span<const std::uint32_t> indices) {
  if (indices.size() % 3 != 0) throw std::invalid_argument("pair_triangles: not three indices per triangle");
  const std::size_t triangles = indices.size() / 3;
  Quads q;
  q.indices.reserve(4 * (triangles / 2 + 1));
  for (std::size_t t = 0; t < triangles;) {
    const std::uint32_t* t0 = &indices[3 * t];
    bool paired = false;
    if (t + 1 < triangles) {
      const std::uint32_t* t1 = &indices[3 * t + 3];
      // An edge c -> a of t0 that t1 runs a -> c; a is t0's slot after it.
      for (int s = 0; s < 3 && !paired; ++s) {
        const std::uint32_t c = t0[s], a = t0[(s + 1) % 3];
        const int s1 = edge_slot(t1, a, c);
        if (s1 < 0) continue;
        const int r0 = (s + 1) % 3;
        const std::uint32_t b = t0[(r0 + 1) % 3], d = t1[(s1 + 2) % 3];
        if (d == b) continue;  // the same triangle twice, flipped
        q.indices.insert(q.indices.end(), {b, c, d, a});
        q.first.push_back(std::uint32_t(t));
        q.layout.push_back(std::uint8_t(r0 | s1 << 2 | kPaired));
        paired = true;
      }
    }
    if (paired) {
      t += 2;
    } else {
      q.indices.insert(q.indices.end(), {t0[0], t0[1], t0[2], t0[2]});
      q.first.push_back(std::uint32_t(t));
      q.layout.push_back(0);
      t += 1;
    }
  }
  return q;
}

void Quads::to_triangle(std::uint32_t quad, float& u, float& v, std::uint32_t& triangle) const {
  const std::uint8_t l = layout[quad];
  triangle = first[quad];
  if (!(l & kPaired)) return;  // a lone triangle: Embree's (u, v) are its own
  float w[3];                  // weights of the triangle's a, then the two after it
  int slot;                    // where a sits in the triangle's own order
  if (u + v <= 1) {
    w[0] = v, w[1] = 1 - u - v, w[2] = u;  // a, b, c
    slot = l & 3;
  } else {
    w[0] = 1 - u, w[1] = 1 - v, w[2] = u + v - 1;  // a, c, d
    slot = (l >> 2) & 3;
    triangle += 1;
  }
  // The weight at the triangle's own slots 1 and 2.
  u = w[(4 - slot) % 3];
  v = w[(5 - slot) % 3];
}

}  // namespace finray::render
