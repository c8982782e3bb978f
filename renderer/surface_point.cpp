// A ray's hit made ready for shading (surface_point.h).
#include "renderer/surface_point.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace finray::render {
namespace {

// A textured triangle at a hit: the point's uv, the width of the ray cone's
// footprint there in uv units (its `footprint` metres across the ray,
// stretched by the angle of incidence, scaled by the triangle's ratio of uv
// area to area), and the surface's derivatives dP/du and dP/dv. Worked out
// once for all the material's textures.
struct TexturedHit {
  Vec2f uv;
  float footprint_uv = 0;
  Vec3f dp_du, dp_dv;
  bool has_derivatives = false;

  // `shape` has the triangles and `uvs` (its uvs or uvs2), `positions` where its vertices are.
  TexturedHit(const Mesh& shape, const std::vector<Vec2f>& uvs, std::span<const Vec3f> positions, std::size_t tri,
              const Hit& hit, float footprint, float cos_incidence)
      : uv(interpolate_uv(shape, uvs, tri, hit.u, hit.v)) {
    const std::uint32_t i0 = shape.indices[3 * tri], i1 = shape.indices[3 * tri + 1], i2 = shape.indices[3 * tri + 2];
    const Vec3f e1 = positions[i1] - positions[i0], e2 = positions[i2] - positions[i0];
    const float du1 = uvs[i1].x - uvs[i0].x, dv1 = uvs[i1].y - uvs[i0].y;
    const float du2 = uvs[i2].x - uvs[i0].x, dv2 = uvs[i2].y - uvs[i0].y;
    const float det = du1 * dv2 - du2 * dv1;
    const float area = length(cross(e1, e2));
    if (area > 0 && std::abs(det) > 0)
      footprint_uv = footprint * std::sqrt(std::abs(det) / area) / std::max(cos_incidence, 0.1f);
    if (std::abs(det) > 0) {
      dp_du = (e1 * dv2 - e2 * dv1) / det, dp_dv = (e2 * du1 - e1 * du2) / det;
      has_derivatives = true;
    }
  }
  // The mip level at which the footprint is one texel of `tex`.
  float lod(const Texture& tex) const {
    return Texture::lod_for(footprint_uv * std::sqrt(float(tex.width()) * float(tex.height())));
  }
  Vec3f sample(const Texture& tex) const { return tex.sample(uv, lod(tex)); }
};

// The shading normal n bent toward a tangent-space normal c. The tangent
// frame is the triangle's own, from its (deformed) positions and uvs, so it
// follows the swimming mesh without tangents to deform: x along increasing
// u, y along decreasing v (glTF's convention), made orthonormal about the normal.
Vec3f bent_normal(const TexturedHit& at, Vec3f n, Vec3f c) {
  if (!at.has_derivatives) return n;
  const Vec3f t = normalize(at.dp_du - n * dot(n, at.dp_du));
  Vec3f b = cross(n, t);
  if (dot(b, at.dp_dv) > 0) b = -b;  // +y of the map runs against increasing v
  const Vec3f bent = normalize(t * c.x + b * c.y + n * c.z);
  return isfinite(bent) && length(bent) > 0 ? bent : n;
}
Vec3f normal_mapped(const Material& m, const TexturedHit& at, Vec3f n) {
  const Vec3f c = at.sample(*m.normal_texture) * 2.0f - Vec3f{1, 1, 1};
  return bent_normal(at, n, {c.x * m.normal_scale, c.y * m.normal_scale, c.z});
}
// A pattern's height slopes along u and v as a tangent-space normal.
Vec3f sloped_normal(const TexturedHit& at, Vec3f n, Vec2f slope) { return bent_normal(at, n, {-slope.x, slope.y, 1}); }

// An instance's placement at shutter time t (as Embree interpolates it).
Affine placement_at(const Placement& p, float t) {
  if (!p.moving) return p.open;
  return {lerp(p.open.x, p.close.x, t), lerp(p.open.y, p.close.y, t), lerp(p.open.z, p.close.z, t),
          lerp(p.open.offset, p.close.offset, t)};
}

}  // namespace

SurfacePoint make_surface_point(const World& world, const Ray& ray, const Hit& hit, float footprint) {
  const WorldMesh& record = world.meshes[hit.geometry];
  const Mesh& mesh = record.mesh;                    // its normals
  const Mesh& shape = world.shape_of(hit.geometry);  // its triangles, parts, uvs and colours
  const std::size_t tri = hit.primitive;
  const std::uint32_t i0 = shape.indices[3 * tri], i1 = shape.indices[3 * tri + 1], i2 = shape.indices[3 * tri + 2];
  const float w0 = 1 - hit.u - hit.v;
  // An instanced mesh's normals and derivatives are in its own space: a
  // similarity turns them into the world's, and its scale shrinks the footprint.
  const Instance* instance = hit.instance == kNoInstance ? nullptr : &world.instances[hit.instance];
  const Affine to_world = instance ? placement_at(instance->placement, ray.time) : Affine{};
  auto world_vector = [&](Vec3f v) { return instance ? to_world.vector(v) : v; };
  if (instance) footprint /= length(to_world.x);
  SurfacePoint sp;
  sp.p = ray.origin + ray.dir * hit.t;
  sp.ng = normalize(world_vector(hit.ng));
  auto normal = [&](const std::vector<Vec3f>& n) { return n[i0] * w0 + n[i1] * hit.u + n[i2] * hit.v; };
  const std::vector<Vec3f>& close = record.normals_close;
  sp.ns = normalize(
      world_vector(close.empty() ? normal(mesh.normals) : lerp(normal(mesh.normals), normal(close), ray.time)));
  // Every surface is treated as two-sided: thin fins are single sheets. A
  // refracting body tells inside from outside by its vertex normals.
  sp.in.from_inside = dot(sp.ns, ray.dir) > 0;
  if (dot(sp.ng, ray.dir) > 0) sp.ng = -sp.ng;
  if (dot(sp.ns, sp.ng) < 0) sp.ns = -sp.ns;
  if (!isfinite(sp.ns) || length(sp.ns) == 0) sp.ns = sp.ng;
  Vec3f& color = sp.in.color;
  color = shape.colors.empty() ? Vec3f{1, 1, 1} : normal(shape.colors);
  if (instance) color *= instance->tint;
  const std::uint32_t part = shape.triangle_part[tri];
  sp.material = &world.materials[shape.parts[part].material];
  const Material& m = *sp.material;
  sp.emission = m.emission;
  if ((m.base_color_texture || m.normal_texture || m.metallic_roughness_texture || m.emission_texture || m.pattern) &&
      !shape.uvs.empty()) {
    const std::span<const Vec3f> positions = world.rays.positions(hit.geometry);
    const float cos_incidence = std::abs(dot(sp.ng, ray.dir));
    TexturedHit at(shape, shape.uvs, positions, tri, hit, footprint, cos_incidence);
    at.dp_du = world_vector(at.dp_du), at.dp_dv = world_vector(at.dp_dv);
    if (m.base_color_texture) color *= at.sample(*m.base_color_texture);
    if (m.metallic_roughness_texture) {
      const Vec3f rm = at.sample(*m.metallic_roughness_texture);
      sp.in.roughness_metallic = {rm.y, rm.z};
    }
    if (m.emission_texture) sp.emission *= at.sample(*m.emission_texture);
    if (m.normal_texture) sp.ns = normal_mapped(m, at, sp.ns);
    if (m.pattern) {
      std::optional<TexturedHit> at2;
      if (!shape.uvs2.empty() && m.pattern->reads_uv2()) {
        at2.emplace(shape, shape.uvs2, positions, tri, hit, footprint, cos_incidence);
        at2->dp_du = world_vector(at2->dp_du), at2->dp_dv = world_vector(at2->dp_dv);
      }
      const PatternSample ps =
          m.pattern->at(at.uv, at.footprint_uv, at2 ? at2->uv : Vec2f{}, at2 ? at2->footprint_uv : 0.0f);
      color *= ps.color;
      sp.in.roughness_metallic.x *= ps.roughness;
      sp.in.roughness_metallic.y *= ps.metallic;
      sp.in.film = ps.film, sp.in.iridescence = ps.iridescence, sp.in.transmission = ps.transmission;
      if (ps.slope.x != 0 || ps.slope.y != 0) sp.ns = sloped_normal(at, sp.ns, ps.slope);
      if (at2 && (ps.slope2.x != 0 || ps.slope2.y != 0)) sp.ns = sloped_normal(*at2, sp.ns, ps.slope2);
    }
    if (dot(sp.ns, sp.ng) < 0) sp.ns = normalize(sp.ns - sp.ng * (1.01f * dot(sp.ns, sp.ng)));  // keep it on ng's side
  }
  sp.part = record.first_part + part;
  return sp;
}

}  // namespace finray::render
