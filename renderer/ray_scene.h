// The Embree 3 acceleration structure: triangle meshes in, ray queries out.
// This is the only file that sees embree3/rtcore.h (through ray_scene.cpp).
//
// Deformable meshes are built with RTC_BUILD_QUALITY_REFIT in a dynamic
// scene, so after update_positions() the next commit() refits the BVH
// instead of rebuilding it (Embree's dynamic_scene tutorial). A moving mesh
// has two time steps, its positions at shutter open and close; a ray carries
// its time in [0, 1] and sees the mesh interpolated between them.
//
// An instanced mesh has a BVH of its own and appears only where instances
// place it, under the top-level BVH with the other meshes (Embree's
// two-level scenes, its instanced_geometry tutorial): a school's fish share
// a few posed meshes, or each has its own and only the top level is rebuilt.
// An instanced mesh is stored as quads (renderer/quads.h) in a compact BVH,
// and its copies share its index buffer; hits still name its triangles.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>

#include "core/mesh.h"
#include "core/vecmath.h"

namespace finray::render {

// A transform by columns: p -> x p.x + y p.y + z p.z + offset.
struct Affine {
  Vec3f x = {1, 0, 0}, y = {0, 1, 0}, z = {0, 0, 1}, offset;
  Vec3f point(Vec3f p) const { return x * p.x + y * p.y + z * p.z + offset; }
  Vec3f vector(Vec3f v) const { return x * v.x + y * v.y + z * v.z; }
};

// Where an instance puts an instanced mesh at shutter open and close.
struct Placement {
  std::uint32_t mesh = 0;  // an id from add_instanced_mesh
  Affine open, close;      // close is used when `moving`
  bool moving = false;
};

inline constexpr std::uint32_t kNoInstance = 0xFFFFFFFFu;

struct Hit {
  float t = 0;                           // ray distance, metres
  std::uint32_t geometry = 0;            // id returned by add_mesh or add_instanced_mesh
  std::uint32_t instance = kNoInstance;  // index in set_instances' list when the mesh is instanced
  std::uint32_t primitive = 0;           // triangle index within the mesh
  float u = 0, v = 0;                    // barycentrics of vertices 1 and 2
  Vec3f ng;  // geometric normal, not normalised, from the winding (an instanced mesh's: in its own space)
};

// One ray of a batch: its origin, unit direction, interval and shutter time.
struct RayQuery {
  Vec3f origin, dir;
  float tmin = 0, tmax = 0, time = 0;
};

class RayScene {
 public:
  // threads = 0 lets Embree use every core.
  explicit RayScene(int threads = 0);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Copies positions and indices into Embree-owned buffers; returns the geometry id.
  // A moving mesh starts with the same positions at both time steps.
  std::uint32_t add_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices, bool deformable,
                         bool moving = false);
  // The same for a mesh seen only through instances (set_instances), in its own space.
  std::uint32_t add_instanced_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                                   bool deformable, bool moving = false);
  // Another instanced mesh with the triangles of instanced mesh `of` (the
  // same index buffer, shared) and positions of its own.
  std::uint32_t add_instanced_copy(std::uint32_t of, std::span<const Vec3f> positions, bool deformable,
                                   bool moving = false);
  // Where the instanced meshes appear, replacing the last call's list; takes
  // effect at the next commit(). A list of the same length and meshes only
  // moves the instances.
  void set_instances(std::span<const Placement> instances);
  // New positions for a deformable mesh (same count) at shutter open and, for
  // a moving mesh, at close (empty: the same); takes effect at the next commit().
  void update_positions(std::uint32_t geometry, std::span<const Vec3f> positions,
                        std::span<const Vec3f> positions_close = {});
  // The next commit() builds every deformable mesh's BVH afresh at its
  // positions then, instead of refitting the last build: a BVH refitted
  // from another frame's build can send a rare ray to another triangle, so
  // a shot that must not depend on where a process started builds at fixed
  // frames (app/jobs/render_job.cpp).
  void rebuild_deformable();
  // A mesh's positions at shutter open, as the rays see them (in its own
  // space for an instanced mesh); valid while the scene lives. `geometry` must be an id it gave.
  std::span<const Vec3f> positions(std::uint32_t geometry) const;
  // Whether a hit on a triangle (its index, barycentrics u and v of vertices
  // 1 and 2) passes through it: a cut-out. Embree calls it while it
  // traverses, for closest-hit and shadow rays, from many threads at once,
  // so it must only read. `past_clear` is the query's own (intersect,
  // occluded): whether it passes through clear refracting bodies.
  using CutOut = std::function<bool(std::uint32_t primitive, float u, float v, bool past_clear)>;
  void set_cut_out(std::uint32_t geometry, CutOut cut_out);
  // Builds or refits the BVH. Must be called before tracing, after any change.
  void commit();
  // A box holding every mesh at every shutter time (after commit()).
  Bounds3f bounds() const;

  // Closest hit in (tmin, tmax) at shutter time `time`, or false.
  // `past_clear`: the cut-outs are told that this ray passes through clear
  // refracting bodies (the integrator's rule: only the camera's rays and
  // those that have met nothing but such bodies since see them).
  bool intersect(Vec3f origin, Vec3f dir, float tmin, float tmax, float time, Hit& hit, bool past_clear = false) const;
  // The closest hits of a batch of rays that start near one another and point
  // about the same way (the camera rays of neighbouring pixels), traced as one
  // coherent stream that Embree packs into SIMD packets: found[i] says whether
  // ray i hit, and hits[i] is then its hit. Each ray's answer is the one
  // intersect() would give it, up to rounding in the last bits.
  void intersect_coherent(std::span<const RayQuery> rays, std::span<Hit> hits, std::span<bool> found) const;
  // Whether anything lies in (tmin, tmax) at shutter time `time`.
  bool occluded(Vec3f origin, Vec3f dir, float tmin, float tmax, float time, bool past_clear = false) const;

  struct Impl;  // Embree handles; defined in ray_scene.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace finray::render
