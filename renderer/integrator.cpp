#include "renderer/integrator.h"

#include <cmath>

#include "renderer/bsdf.h"

namespace finray::render {
namespace {

// Where the ray hit, ready for shading.
struct SurfacePoint {
  Vec3f p;        // position
  Vec3f ng;       // unit geometric normal, facing the incoming ray
  Vec3f ns;       // unit shading normal, on the same side as ng
  Vec3f color;    // interpolated vertex colour
  const Material* material = nullptr;
};

SurfacePoint make_surface_point(const World& world, Vec3f origin, Vec3f dir, const Hit& hit) {
  const Mesh& mesh = world.meshes[hit.geometry];
  const std::size_t tri = hit.primitive;
  const std::uint32_t i0 = mesh.indices[3 * tri], i1 = mesh.indices[3 * tri + 1], i2 = mesh.indices[3 * tri + 2];
  const float w0 = 1 - hit.u - hit.v;
  SurfacePoint sp;
  sp.p = origin + dir * hit.t;
  sp.ng = normalize(hit.ng);
  sp.ns = normalize(mesh.normals[i0] * w0 + mesh.normals[i1] * hit.u + mesh.normals[i2] * hit.v);
  // Every surface is treated as two-sided: thin fins are single sheets.
  if (dot(sp.ng, dir) > 0) sp.ng = -sp.ng;
  if (dot(sp.ns, sp.ng) < 0) sp.ns = -sp.ns;
  if (!isfinite(sp.ns) || length(sp.ns) == 0) sp.ns = sp.ng;
  sp.color = mesh.colors.empty() ? Vec3f{1, 1, 1}
                                 : mesh.colors[i0] * w0 + mesh.colors[i1] * hit.u + mesh.colors[i2] * hit.v;
  sp.material = &world.materials[mesh.parts[mesh.triangle_part[tri]].material];
  return sp;
}

// Uniform direction in the cone of half-angle acos(cos_max) around the unit vector axis.
Vec3f sample_cone(Vec3f axis, float cos_max, Vec2f u) {
  const float cos_t = lerp(1.0f, cos_max, u.x);
  const float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
  const float phi = 2 * kPi * u.y;
  Vec3f t, b;
  make_basis(axis, t, b);
  return normalize(t * (sin_t * std::cos(phi)) + b * (sin_t * std::sin(phi)) + axis * cos_t);
}

// Offset along the geometric normal that escapes self-intersection at this scale.
Vec3f offset_origin(const SurfacePoint& sp, Vec3f toward) {
  const float eps = 1e-4f * (1 + max_component(Vec3f{std::abs(sp.p.x), std::abs(sp.p.y), std::abs(sp.p.z)}));
  return sp.p + sp.ng * (dot(toward, sp.ng) > 0 ? eps : -eps);
}

}  // namespace

PreparedLights prepare_lights(const Lights& lights) {
  PreparedLights out{{}, lights.sky};
  for (const Sun& sun : lights.suns)
    out.suns.push_back({normalize(sun.direction), std::cos(0.5f * radians(sun.angular_diameter_deg)), sun.irradiance});
  return out;
}

Vec3f trace_radiance(const World& world, const PreparedLights& lights, Vec3f origin, Vec3f dir, int max_depth,
                     Sampler& sampler, std::uint64_t& rays) {
  Vec3f radiance, throughput{1, 1, 1};
  for (int depth = 0;; ++depth) {
    Hit hit;
    ++rays;
    if (!world.rays.intersect(origin, dir, 0.0f, 1e30f, hit)) {
      // Suns are reached only by next-event estimation, so escaping rays see the sky alone.
      radiance += throughput * eval_sky(lights.sky, dir);
      break;
    }
    if (depth >= max_depth) break;
    const SurfacePoint sp = make_surface_point(world, origin, dir, hit);
    Vec3f t, b;
    make_basis(sp.ns, t, b);
    auto to_local = [&](Vec3f v) { return Vec3f{dot(v, t), dot(v, b), dot(v, sp.ns)}; };
    const Vec3f wo = to_local(-dir);
    const SurfaceParams surface = make_surface(*sp.material, sp.color);

    for (const SunCone& sun : lights.suns) {
      const Vec3f wi = sample_cone(sun.axis, sun.cos_max, sampler.next2());
      if (dot(wi, sp.ng) <= 0) continue;
      const Vec3f f = eval_bsdf(surface, wo, to_local(wi));
      if (max_component(f) <= 0) continue;
      ++rays;
      if (world.rays.occluded(offset_origin(sp, wi), wi, 0.0f, 1e30f)) continue;
      // Uniform cone sampling: L = E / Ω and pdf = 1 / Ω, so f cos L / pdf = f cos E.
      radiance += throughput * f * sun.irradiance * to_local(wi).z;
    }

    const float u_lobe = sampler.next();
    const BsdfSample bs = sample_bsdf(surface, wo, u_lobe, sampler.next2());
    if (!(bs.pdf > 0)) break;
    const Vec3f wi = t * bs.wi.x + b * bs.wi.y + sp.ns * bs.wi.z;
    if (dot(wi, sp.ng) <= 0) break;  // below the true surface: shading-normal artefact
    throughput *= bs.weight;
    // Russian roulette after three bounces, survival by throughput (at most 0.95).
    if (depth >= 3) {
      const float q = std::min(0.95f, max_component(throughput));
      if (sampler.next() >= q) break;
      throughput = throughput / q;
    }
    origin = offset_origin(sp, wi);
    dir = wi;
  }
  return radiance;
}

}  // namespace finray::render
