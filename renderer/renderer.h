// The renderer's front door: meshes, materials and water in, images out.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "renderer/image.h"
#include "renderer/scene.h"
#include "renderer/world.h"

namespace finray::render {

struct RenderStats {
  std::uint64_t camera_paths = 0;            // the samples taken (pixels x spp, or fewer under adaptive sampling)
  std::uint64_t rays = 0;                    // closest-hit and shadow rays
  double seconds = 0;                        // wall time of render()
  std::uint64_t pixels = 0;                  // in the image
  int fewest_samples = 0, most_samples = 0;  // taken by a pixel: the range adaptive sampling chose
  // Another render's counted in (a frame traced with its neighbours).
  void add(const RenderStats& o) {
    fewest_samples = pixels ? std::min(fewest_samples, o.fewest_samples) : o.fewest_samples;
    most_samples = std::max(most_samples, o.most_samples);
    camera_paths += o.camera_paths, rays += o.rays, seconds += o.seconds, pixels += o.pixels;
  }
};

// What a render makes besides the image, when asked.
struct FrameExtras {
  // Each pixel's variance of the mean, s^2 / spp from the sample variance s^2
  // (an upper bound for stratified samples): what a statistical image test
  // and the denoiser need.
  bool variance = false;
  bool layers = false;  // albedo, normal, depth, part, alpha (and spp when adaptive)
  // The smooth light apart from the sharp light (LightSplit), each with its
  // variance of the mean (what the denoiser filters apart: RenderedFrame::split).
  bool split = false;
};

struct RenderedFrame {
  Image image;       // the beauty
  Image variance;    // with FrameExtras::variance, else empty
  Layers layers;     // with FrameExtras::layers, else empty
  LightSplit split;  // with FrameExtras::split, else empty
  RenderStats stats;
  // The camera is in the medium: where its rays meet no surface it sees
  // open water (DenoiseSettings::open_water).
  bool camera_in_medium = false;
};

// What the centre of a pixel sees, exactly: the ray through the pixel's
// centre and the lens's at shutter open, to the first surface (a cut-out's
// holes let it through, as they do the paths). What a vision dataset's labels
// are drawn from: no filter, no noise, one surface a pixel.
inline constexpr std::uint32_t kNoMesh = 0xFFFFFFFFu;
struct SurfaceSeen {
  std::uint32_t mesh = kNoMesh;          // an id from add_mesh or add_instanced_*; kNoMesh: nothing met
  std::uint32_t instance = kNoInstance;  // index in set_instances' list for an instanced mesh
  std::uint32_t triangle = 0;
  float u = 0, v = 0;  // barycentrics of the triangle's vertices 1 and 2
  float distance = 0;  // metres along the ray
};

// The scene at another time (a neighbouring frame), for motion vectors: the
// camera then, each mesh's positions then by mesh id (in its own space for an
// instanced mesh; an empty list: where it is now) and each instance's
// placement then (empty: as now).
struct SceneThen {
  Camera camera;
  std::vector<std::vector<Vec3f>> positions;
  std::vector<Affine> placements;
};

// Where the point a pixel's centre sees (SurfaceSeen) appears at another
// time: in pixels (x right, y down; a pixel's centre at half-integers) now
// and then, and how far it is then from the camera, along the ray that would
// meet it. A pixel that sees nothing follows its direction (its distance is
// infinite); `then` and `distance` are NaN where the point is behind the
// camera then, or a parallel camera's view of nothing.
struct PixelThen {
  Vec2f now, then;
  float distance;
  Vec2f motion() const { return {then.x - now.x, then.y - now.y}; }  // Renderer::motion_to's
};

// Thrown by Renderer::render when its cancel flag is raised.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("render cancelled") {}
};

class Renderer {
 public:
  // threads = 0: every core. Otherwise the caller limits oneTBB's parallelism
  // (see app/jobs/render_job.cpp); Embree's BVH builder gets the same count.
  explicit Renderer(int threads = 0);

  void set_materials(std::vector<Material> materials);
  void set_medium(std::optional<Medium> medium);
  // Validates the mesh and its material ids; returns its id. A deformable mesh
  // gets a refittable BVH; a moving one is seen at two shutter times (motion blur).
  std::uint32_t add_mesh(Mesh mesh, bool deformable, bool moving = false);
  // A mesh seen only where instances place it (set_instances), with a BVH of
  // its own: its positions are in its own space. Emissive parts of it light
  // what they are seen from, but are not sampled as lights.
  std::uint32_t add_instanced_mesh(Mesh mesh, bool deformable, bool moving = false);
  // Another instanced mesh with the triangles, parts, uvs and colours of
  // instanced mesh `of`, shared rather than copied (a school's fish of one
  // kind), starting at its positions and normals; update_mesh moves it.
  std::uint32_t add_instanced_copy(std::uint32_t of, bool deformable, bool moving = false);
  // Where the instanced meshes appear, replacing the last call's list. Each
  // placement must be a similarity (a rotation, one scale and a move); a
  // tint multiplies the colour of its mesh there.
  void set_instances(std::vector<Instance> instances);
  // New positions and normals for a deformable mesh at shutter open, and for
  // a moving one at shutter close (empty: the same); counts must match.
  void update_mesh(std::uint32_t id, std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                   std::span<const Vec3f> positions_close = {}, std::span<const Vec3f> normals_close = {});
  // Builds or refits the acceleration structure; call after adding or updating meshes.
  void commit();
  // The next commit() builds the deformable meshes' BVHs afresh (RayScene::rebuild_deformable).
  void rebuild_deformable();
  // "mesh part" names by scene-wide part id: what Layers::part refers to.
  std::vector<std::string> part_names() const;

  // What each pixel's centre sees (row-major), at settings' size; after commit().
  std::vector<SurfaceSeen> surfaces_seen(const Camera& camera, const RenderSettings& settings) const;
  // The first surface on the line of sight from the camera (its lens's
  // centre, or its plane for a parallel camera) toward `point`, and in
  // `distance_to_point` how far along that line the point lies.
  SurfaceSeen surface_toward(const Camera& camera, Vec3f point, float& distance_to_point) const;
  // The motion of what each pixel sees, from `now` to `then`, in pixels
  // (x right, y down): where that point of that surface appears then, less
  // where it appears now. A pixel that sees nothing moves as the direction
  // it looks along (the sky, the open water); NaN where the point is behind
  // the camera then, or a parallel camera's view of nothing.
  std::vector<Vec2f> motion_to(std::span<const SurfaceSeen> seen, const Camera& now, const SceneThen& then,
                               const RenderSettings& settings) const;
  // Each pixel's point now and then, and its distance then (PixelThen):
  // what motion_to is the difference of, and what a frame's neighbours'
  // samples are brought to it by (renderer/sample_pool.h).
  std::vector<PixelThen> follow(std::span<const SurfaceSeen> seen, const Camera& now, const SceneThen& then,
                                const RenderSettings& settings) const;

  // Renders one frame. `frame` seeds the sampler together with settings.seed.
  // When `cancel` becomes true, the tiles not yet started are skipped and
  // Cancelled is thrown. `progress`, when given, holds the share of the
  // frame's tiles done, from 0 to 1, as they finish (for a progress bar).
  RenderedFrame render(const Camera& camera, const Lights& lights, const RenderSettings& settings, std::uint32_t frame,
                       FrameExtras extras = {}, const std::atomic<bool>* cancel = nullptr,
                       std::atomic<float>* progress = nullptr) const;

 private:
  std::uint32_t add(Mesh mesh, bool deformable, bool moving, bool instanced);
  std::uint32_t add_record(Mesh mesh, std::uint32_t id, std::uint32_t shape, bool moving, bool instanced);
  std::unique_ptr<World> world_;
  std::uint32_t part_count_ = 0;  // scene-wide part ids handed out so far
  bool committed_ = false;
};

}  // namespace finray::render
