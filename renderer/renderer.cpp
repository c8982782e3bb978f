#include "renderer/renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "renderer/integrator.h"

namespace finray::render {

Renderer::Renderer(int threads) : world_(std::make_unique<World>(threads)) {}

void Renderer::set_materials(std::vector<Material> materials) { world_->materials = std::move(materials); }

std::uint32_t Renderer::add_mesh(Mesh mesh, bool deformable) {
  validate_mesh(mesh);
  for (const MeshPart& part : mesh.parts)
    if (part.material >= world_->materials.size())
      throw std::invalid_argument("mesh part \"" + part.name + "\" uses material " + std::to_string(part.material) +
                                  " of " + std::to_string(world_->materials.size()));
  const std::uint32_t id = world_->rays.add_mesh(mesh.positions, mesh.indices, deformable);
  world_->meshes.push_back(std::move(mesh));
  committed_ = false;
  return id;
}

void Renderer::update_mesh(std::uint32_t id, std::span<const Vec3f> positions, std::span<const Vec3f> normals) {
  if (id >= world_->meshes.size()) throw std::invalid_argument("update_mesh: no mesh " + std::to_string(id));
  Mesh& mesh = world_->meshes[id];
  if (positions.size() != mesh.positions.size() || normals.size() != mesh.normals.size())
    throw std::invalid_argument("update_mesh: vertex count changed");
  std::copy(positions.begin(), positions.end(), mesh.positions.begin());
  std::copy(normals.begin(), normals.end(), mesh.normals.begin());
  world_->rays.update_positions(id, positions);
  committed_ = false;
}

void Renderer::commit() {
  world_->rays.commit();
  committed_ = true;
}

Image Renderer::render(const Camera& camera, const Lights& lights, const RenderSettings& settings,
                       std::uint32_t frame, RenderStats* stats, const std::atomic<bool>* cancel,
                       Image* variance) const {
  if (!committed_) throw std::logic_error("Renderer::render before commit()");
  if (settings.width <= 0 || settings.height <= 0 || settings.spp <= 0 || settings.max_depth < 0)
    throw std::invalid_argument("render settings need a positive size and sample count");
  const auto start = std::chrono::steady_clock::now();
  Image image = make_image(settings.width, settings.height);
  if (variance) *variance = make_image(settings.width, settings.height);

  // Pinhole camera; the image plane at distance 1 spans tan(fov/2) vertically.
  const Vec3f forward = normalize(camera.look_at - camera.position);
  const Vec3f right = normalize(cross(forward, camera.up));
  const Vec3f up = cross(right, forward);
  const float half_h = std::tan(0.5f * radians(camera.fov_deg));
  const float half_w = half_h * float(settings.width) / float(settings.height);

  const PreparedLights prepared = prepare_lights(lights);
  std::atomic<std::uint64_t> total_rays{0};
  constexpr int kTile = 16;
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, settings.height, kTile, 0, settings.width, kTile),
      [&](const tbb::blocked_range2d<int>& tile) {
        if (cancel && cancel->load(std::memory_order_relaxed)) return;
        std::uint64_t rays = 0;
        for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
          for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
            const auto pixel = std::uint32_t(y * settings.width + x);
            Vec3f sum, sum2;
            for (int s = 0; s < settings.spp; ++s) {
              Sampler sampler(settings.seed, frame, pixel, std::uint32_t(s));
              const Vec2f jitter = sampler.next2();  // box filter over the pixel
              const float px = (2 * (float(x) + jitter.x) / float(settings.width) - 1) * half_w;
              const float py = (1 - 2 * (float(y) + jitter.y) / float(settings.height)) * half_h;
              const Vec3f dir = normalize(forward + right * px + up * py);
              const Vec3f l = trace_radiance(*world_, prepared, camera.position, dir, settings.max_depth, sampler, rays);
              if (isfinite(l)) sum += l, sum2 += l * l;  // a NaN or inf sample is dropped, not poisoning the pixel
            }
            const float n = float(settings.spp);
            image.at(x, y) = sum / n;
            if (variance) {
              const Vec3f mean = sum / n;
              const Vec3f s2 = settings.spp > 1 ? (sum2 - mean * mean * n) / (n - 1) : Vec3f{};
              variance->at(x, y) = max(s2, Vec3f{}) / n;
            }
          }
        total_rays += rays;
      });

  if (cancel && cancel->load()) throw Cancelled();
  if (stats) {
    stats->camera_paths = std::uint64_t(settings.width) * std::uint64_t(settings.height) * std::uint64_t(settings.spp);
    stats->rays = total_rays;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

}  // namespace finray::render
