#include "app/shot/props.h"

#include <cmath>

#include "core/hash.h"

namespace finray::app {
namespace {

// Value noise on the integer lattice, smoothly interpolated, in [0, 1).
float value_noise(float x, float z, std::uint32_t seed) {
  const float fx = std::floor(x), fz = std::floor(z);
  const int ix = int(fx), iz = int(fz);
  auto lattice = [&](int i, int k) {
    const std::uint64_t h = mix64((std::uint64_t(std::uint32_t(i)) << 32 | std::uint32_t(k)) ^
                                  (std::uint64_t(seed) * 0x9e3779b97f4a7c15ull));
    return float(h >> 40) * 0x1.0p-24f;
  };
  const float u = smoothstep(0.0f, 1.0f, x - fx), v = smoothstep(0.0f, 1.0f, z - fz);
  return lerp(lerp(lattice(ix, iz), lattice(ix + 1, iz), u), lerp(lattice(ix, iz + 1), lattice(ix + 1, iz + 1), u), v);
}

// Fractal sum of octaves, each twice the frequency and half the amplitude; about [0, 1).
float fbm(float x, float z, int octaves, std::uint32_t seed) {
  float sum = 0, amp = 0.5f, total = 0;
  for (int o = 0; o < octaves; ++o, x *= 2.03f, z *= 2.03f, amp *= 0.5f) {
    sum += amp * value_noise(x, z, seed + std::uint32_t(o));
    total += amp;
  }
  return sum / total;
}

// Height above the mean floor (metres) and a colour factor at (x, z).
struct FloorPoint {
  float height;
  Vec3f shade;
};

// Rounded stones, one to a square cell `cell` metres across, each at its own
// place in its cell with its own radius, flatness and tint: the highest
// stone's dome over (x, z), and its tint (0 where no stone is).
struct Stone {
  float height = 0, tint = 0;
};
Stone stones(float x, float z, float cell, std::uint32_t seed) {
  const int ix = int(std::floor(x / cell)), iz = int(std::floor(z / cell));
  Stone best;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dx = -1; dx <= 1; ++dx) {
      const int i = ix + dx, k = iz + dz;
      std::uint64_t h = mix64((std::uint64_t(std::uint32_t(i)) << 32 | std::uint32_t(k)) ^ (std::uint64_t(seed) << 1));
      auto uniform = [&h] { h = mix64(h); return float(h >> 40) * 0x1.0p-24f; };
      const float cx = (float(i) + 0.2f + 0.6f * uniform()) * cell, cz = (float(k) + 0.2f + 0.6f * uniform()) * cell;
      const float flat = 0.2f + 0.3f * uniform(), tint = 0.6f + 0.4f * uniform();
      // An irregular outline: the radius wanders with the direction from the centre.
      const float r = cell * (0.3f + 0.4f * uniform()) *
                      (0.8f + 0.4f * fbm(3 * (x - cx) / cell + float(i), 3 * (z - cz) / cell + float(k), 2, seed + 1));
      const float d2 = (x - cx) * (x - cx) + (z - cz) * (z - cz);
      if (d2 >= r * r) continue;
      const float dome = flat * std::sqrt(r * r - d2) * (0.85f + 0.3f * fbm(6 * x / cell, 6 * z / cell, 2, seed + 2));
      if (dome > best.height) best = {dome, tint};
    }
  return best;
}

FloorPoint sample_floor(FloorKind kind, float x, float z) {
  if (kind == FloorKind::sand) {
    // Wave ripples, ~9 cm apart, their crests wandering, over gentle dunes.
    const float wander = 0.6f * (fbm(0.7f * x, 0.7f * z, 3, 11) - 0.5f);
    const float ripple = std::sin(2 * kPi * (x + 0.35f * z) / 0.09f + 9 * wander);
    const float crest = ripple * ripple * ripple;  // sharper crests than troughs
    const float dune = fbm(0.25f * x, 0.25f * z, 4, 5) - 0.5f;
    const float grain = fbm(40 * x, 40 * z, 2, 3);
    const float shade = 0.85f + 0.2f * grain + 0.08f * ripple;
    return {0.004f * crest + 0.12f * dune, {shade, shade, shade}};
  }
  // A rocky bottom: boulders (cells of 0.6 m) and cobbles (0.22 m) on uneven
  // gravel, each stone its own grey-brown, the gravel between them darker
  // and greener (silt and algae). No octave finer than the mesh can carry.
  const float ground = 0.12f * (fbm(0.5f * x, 0.5f * z, 3, 7) - 0.5f);
  const Stone boulder = stones(x, z, 0.6f, 21), cobble = stones(x, z, 0.22f, 23);
  const float rough = 0.006f * fbm(9 * x, 9 * z, 2, 29);  // the stones' own grain, a few centimetres across
  const bool on_boulder = boulder.height >= cobble.height;
  const Stone& top = on_boulder ? boulder : cobble;
  const float mottle = 0.75f + 0.5f * fbm(3 * x, 3 * z, 3, 17);
  if (top.height <= 0) {  // gravel
    const float g = 0.45f * mottle;
    return {ground + rough, {0.9f * g, g, 0.75f * g}};
  }
  const float t = top.tint * mottle;
  return {ground + top.height + rough, {t, 0.96f * t, 0.9f * t}};
}

}  // namespace

Material floor_material(FloorKind kind) {
  Material m;
  m.name = kind == FloorKind::sand ? "sand" : "rock";
  m.base_color = kind == FloorKind::sand ? Vec3f{0.62f, 0.55f, 0.40f} : Vec3f{0.32f, 0.30f, 0.27f};
  m.roughness = kind == FloorKind::sand ? 0.9f : 0.8f;  // wet stone keeps a faint sheen
  m.specular = kind == FloorKind::sand ? 0.2f : 0.3f;
  return m;
}

Mesh make_floor_mesh(const FloorDesc& desc, Vec3f centre, std::uint32_t material) {
  Mesh mesh;
  const int n = desc.resolution;
  const float step = desc.size / float(n - 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = centre.x - 0.5f * desc.size + step * float(i);
      const float z = centre.z - 0.5f * desc.size + step * float(j);
      const FloorPoint f = sample_floor(desc.kind, x, z);
      mesh.positions.push_back({x, desc.height + f.height, z});
      mesh.colors.push_back(f.shade);
      mesh.uvs.push_back({float(i) / float(n - 1), float(j) / float(n - 1)});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto a = std::uint32_t(j * n + i), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
      // Counter-clockwise seen from above (+y).
      mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
      mesh.triangle_part.insert(mesh.triangle_part.end(), {0, 0});
    }
  mesh.normals = compute_normals(mesh.positions, mesh.indices);
  mesh.parts = {{"floor", material}};
  return mesh;
}

}  // namespace finray::app
