// The Embree 3 acceleration structure: triangle meshes in, ray queries out.
// This is the only file that sees embree3/rtcore.h (through ray_scene.cpp).
//
// Deformable meshes are built with RTC_BUILD_QUALITY_REFIT in a dynamic
// scene, so after update_positions() the next commit() refits the BVH
// instead of rebuilding it (Embree's dynamic_scene tutorial).
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "core/vecmath.h"

namespace finray::render {

struct Hit {
  float t = 0;                      // ray distance, metres
  std::uint32_t geometry = 0;       // id returned by add_mesh
  std::uint32_t primitive = 0;      // triangle index within the mesh
  float u = 0, v = 0;               // barycentrics of vertices 1 and 2
  Vec3f ng;                         // geometric normal, not normalised, from the winding
};

class RayScene {
 public:
  // threads = 0 lets Embree use every core.
  explicit RayScene(int threads = 0);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Copies positions and indices into Embree-owned buffers; returns the geometry id.
  std::uint32_t add_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                         bool deformable);
  // New positions for a deformable mesh (same count); takes effect at the next commit().
  void update_positions(std::uint32_t geometry, std::span<const Vec3f> positions);
  // Builds or refits the BVH. Must be called before tracing, after any change.
  void commit();

  // Closest hit in (tmin, tmax), or false.
  bool intersect(Vec3f origin, Vec3f dir, float tmin, float tmax, Hit& hit) const;
  // Whether anything lies in (tmin, tmax).
  bool occluded(Vec3f origin, Vec3f dir, float tmin, float tmax) const;

  struct Impl;  // Embree handles; defined in ray_scene.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace finray::render
