#include "app/props.h"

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
  float shade;
};

FloorPoint sample_floor(FloorKind kind, float x, float z) {
  if (kind == FloorKind::sand) {
    // Wave ripples, ~9 cm apart, their crests wandering, over gentle dunes.
    const float wander = 0.6f * (fbm(0.7f * x, 0.7f * z, 3, 11) - 0.5f);
    const float ripple = std::sin(2 * kPi * (x + 0.35f * z) / 0.09f + 9 * wander);
    const float crest = ripple * ripple * ripple;  // sharper crests than troughs
    const float dune = fbm(0.25f * x, 0.25f * z, 4, 5) - 0.5f;
    const float grain = fbm(40 * x, 40 * z, 2, 3);
    return {0.004f * crest + 0.12f * dune, 0.85f + 0.2f * grain + 0.08f * ripple};
  }
  const float bumps = fbm(1.5f * x, 1.5f * z, 6, 7);
  const float ridges = 1 - std::abs(2 * fbm(0.6f * x, 0.6f * z, 4, 13) - 1);
  return {0.25f * bumps + 0.12f * ridges * ridges - 0.15f, 0.6f + 0.6f * fbm(8 * x, 8 * z, 3, 17)};
}

}  // namespace

Material floor_material(FloorKind kind) {
  Material m;
  m.name = kind == FloorKind::sand ? "sand" : "rock";
  m.base_color = kind == FloorKind::sand ? Vec3f{0.62f, 0.55f, 0.40f} : Vec3f{0.32f, 0.30f, 0.27f};
  m.roughness = 0.9f;
  m.specular = 0.2f;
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
      mesh.colors.push_back({f.shade, f.shade, f.shade});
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
