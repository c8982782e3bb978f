// The renderer's front door: meshes and materials in, images out.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "core/mesh.h"
#include "renderer/image.h"
#include "renderer/scene.h"
#include "renderer/world.h"

namespace finray::render {

struct RenderStats {
  std::uint64_t camera_paths = 0;  // pixels x spp
  std::uint64_t rays = 0;          // closest-hit and shadow rays
  double seconds = 0;              // wall time of render()
};

// Thrown by Renderer::render when its cancel flag is raised.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("render cancelled") {}
};

class Renderer {
 public:
  // threads = 0: every core. Otherwise the caller limits oneTBB's parallelism
  // (see app/render_job.cpp); Embree's BVH builder gets the same count.
  explicit Renderer(int threads = 0);

  void set_materials(std::vector<Material> materials);
  // Validates the mesh and its material ids; returns its id. A deformable mesh
  // gets a refittable BVH.
  std::uint32_t add_mesh(Mesh mesh, bool deformable);
  // New positions and normals for a deformable mesh; counts must match.
  void update_mesh(std::uint32_t id, std::span<const Vec3f> positions, std::span<const Vec3f> normals);
  // Builds or refits the acceleration structure; call after adding or updating meshes.
  void commit();

  // Renders one frame. `frame` seeds the sampler together with settings.seed.
  // When `cancel` becomes true, the tiles not yet started are skipped and
  // Cancelled is thrown. `variance`, when given, receives each pixel's
  // variance of the mean, s^2 / spp from the sample variance s^2 (an upper
  // bound for stratified samples): what a statistical image test needs.
  Image render(const Camera& camera, const Lights& lights, const RenderSettings& settings, std::uint32_t frame,
               RenderStats* stats = nullptr, const std::atomic<bool>* cancel = nullptr,
               Image* variance = nullptr) const;

 private:
  std::unique_ptr<World> world_;
  bool committed_ = false;
};

}  // namespace finray::render
