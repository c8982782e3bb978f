// What each pixel's centre sees, and how it moves to a neighbouring frame:
// the exact labels a vision dataset needs, from the same ray scene the paths
// are traced in.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "renderer/camera_rays.h"
#include "renderer/renderer.h"

namespace finray::render {

namespace {

// The point (u, v) of triangle `tri` of `mesh`'s index list in `positions`.
Vec3f point_on(const Mesh& shape, std::span<const Vec3f> positions, std::uint32_t tri, float u, float v) {
  const std::uint32_t* t = &shape.indices[std::size_t(tri) * 3];
  return positions[t[0]] * (1 - u - v) + positions[t[1]] * u + positions[t[2]] * v;
}

SurfaceSeen first_surface(const RayScene& rays, Vec3f origin, Vec3f dir) {
  Hit hit;
  if (!rays.intersect(origin, dir, 0.0f, std::numeric_limits<float>::infinity(), 0.0f, hit)) return {};
  return {hit.geometry, hit.instance, hit.primitive, hit.u, hit.v, hit.t};
}

}  // namespace

std::vector<SurfaceSeen> Renderer::surfaces_seen(const Camera& camera, const RenderSettings& settings) const {
  if (!committed_) throw std::logic_error("Renderer::surfaces_seen before commit()");
  const int w = settings.width, h = settings.height;
  const CameraRays rays_of(camera, settings);
  std::vector<SurfaceSeen> seen(std::size_t(w) * std::size_t(h));
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const RayQuery q = rays_of.generate((float(x) + 0.5f) * 2 / float(w) - 1, 1 - (float(y) + 0.5f) * 2 / float(h),
                                          {0.5f, 0.5f}, 0.0f);
      seen[std::size_t(y) * std::size_t(w) + std::size_t(x)] = first_surface(world_->rays, q.origin, q.dir);
    }
  });
  return seen;
}

SurfaceSeen Renderer::surface_toward(const Camera& camera, Vec3f point, float& distance_to_point) const {
  if (!committed_) throw std::logic_error("Renderer::surface_toward before commit()");
  const Vec3f forward = normalize(camera.look_at - camera.position);
  Vec3f origin = camera.position, dir = forward;
  if (camera.projection == Projection::orthographic) origin = point - forward * dot(point - camera.position, forward);
  else dir = normalize(point - origin);
  distance_to_point = dot(point - origin, dir);
  return first_surface(world_->rays, origin, dir);
}

std::vector<PixelThen> Renderer::follow(std::span<const SurfaceSeen> seen, const Camera& now, const SceneThen& then,
                                        const RenderSettings& settings) const {
  const int w = settings.width, h = settings.height;
  if (seen.size() != std::size_t(w) * std::size_t(h))
    throw std::invalid_argument("follow: the surfaces seen are not of the settings' size");
  const CameraRays from(now, settings), to(then.camera, settings);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  const bool parallel_then = then.camera.projection == Projection::orthographic;
  std::vector<PixelThen> out(seen.size(), PixelThen{{kNaN, kNaN}, {kNaN, kNaN}, kNaN});
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const SurfaceSeen& s = seen[i];
      std::optional<Vec2f> a, b;
      float distance = std::numeric_limits<float>::infinity();
      if (s.mesh == kNoMesh) {
        const Vec3f dir = from.generate((float(x) + 0.5f) * 2 / float(w) - 1, 1 - (float(y) + 0.5f) * 2 / float(h),
                                        {0.5f, 0.5f}, 0.0f)
                              .dir;
        a = from.project(dir, w, h, true), b = to.project(dir, w, h, true);
      } else {
        const Mesh& shape = world_->shape_of(s.mesh);
        const std::span<const Vec3f> here = world_->rays.positions(s.mesh);
        const bool moved = s.mesh < then.positions.size() && !then.positions[s.mesh].empty();
        if (moved && then.positions[s.mesh].size() != here.size())
          throw std::invalid_argument("follow: mesh " + std::to_string(s.mesh) + "'s vertex count differs then");
        Vec3f p = point_on(shape, here, s.triangle, s.u, s.v);
        Vec3f q = moved ? point_on(shape, then.positions[s.mesh], s.triangle, s.u, s.v) : p;
        if (s.instance != kNoInstance) {
          const Affine& open = world_->instances[s.instance].placement.open;
          p = open.point(p);
          q = (s.instance < then.placements.size() ? then.placements[s.instance] : open).point(q);
        }
        a = from.project(p, w, h), b = to.project(q, w, h);
        distance = parallel_then ? dot(q - then.camera.position, to.forward()) : length(q - then.camera.position);
      }
      if (a) out[i].now = *a;
      if (a && b) out[i].then = *b, out[i].distance = distance;
    }
  });
  return out;
}

std::vector<Vec2f> Renderer::motion_to(std::span<const SurfaceSeen> seen, const Camera& now, const SceneThen& then,
                                       const RenderSettings& settings) const {
  const std::vector<PixelThen> followed = follow(seen, now, then, settings);
  std::vector<Vec2f> motion(followed.size());
  for (std::size_t i = 0; i < followed.size(); ++i) motion[i] = followed[i].motion();
  return motion;
}

}  // namespace finray::render
