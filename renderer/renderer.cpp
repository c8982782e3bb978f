#include "renderer/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "renderer/camera_rays.h"
#include "renderer/integrator.h"
#include "renderer/pixel_filter.h"
#include "renderer/sampler.h"

namespace finray::render {
namespace {

// Whether the material's alpha cuts the triangle away at (u, v), or, for a
// ray that passes through clear refracting bodies, whether it is one.
bool cut_away(const Material& material, const Mesh& mesh, std::uint32_t tri, float u, float v, bool past_clear) {
  if (past_clear && material.refraction_ior > 0) return true;
  if (material.alpha_mode == AlphaMode::opaque) return false;
  float alpha = material.alpha;
  if (material.alpha_texture && !mesh.uvs.empty())
    alpha *= material.alpha_texture->sample(interpolate_uv(mesh, tri, u, v)).x;
  if (material.alpha_mode == AlphaMode::mask) return alpha < material.alpha_cutoff;
  // Blend as stochastic transparency: a threshold hashed from the hit (its
  // triangle and barycentrics), so images stay deterministic.
  std::uint32_t bits[3] = {tri, 0, 0};
  std::memcpy(&bits[1], &u, 4);
  std::memcpy(&bits[2], &v, 4);
  const std::uint64_t h = mix64((std::uint64_t(bits[0]) << 32 | bits[1]) ^ mix64(bits[2]));
  return alpha <= float(h >> 40) * 0x1.0p-24f;
}

// What a pixel's samples add up to while a tile row renders.
struct PixelSum {
  Vec3f sum, sum2, albedo, normal;
  Vec3f smooth, smooth2, sharp2;  // for LightSplit
  int samples = 0, covered = 0;
  float nearest = std::numeric_limits<float>::infinity(), part = -1, sun = 0;
};

constexpr int kTile = 16;  // pixels: tiles are kTile x kTile, whatever the thread count
// Samples reach at most 1.5 pixels outside their pixel (the filter); a row
// this far from the scene's image rectangle meets nothing.
constexpr float kFilterReach = 2;
// Adaptive sampling: after the first min_spp samples, and every
// kAdaptiveStep after, a pixel whose mean is known well enough stops
// (AdaptiveSampling::converged). The decision reads the samples of the
// pixel's own tile row alone, so the image still does not depend on the
// thread count.
constexpr int kAdaptiveStep = 4;

// One frame's rendering, a tile row at a time. A row's pixels are rendered a
// sample at a time: the camera rays of its pixels for one sample index are
// traced together, as one coherent batch, and each path goes on from its own
// first hit. A pixel's samples are still summed in their own order, so the
// image does not depend on which thread renders which tile.
class FrameSampler {
 public:
  FrameSampler(const World& world, const PreparedLights& prepared, const CameraRays& rays_of,
               const RenderSettings& settings, std::uint32_t frame, bool moving, RenderedFrame& out, Image* variance,
               Layers* layers, LightSplit* split, const std::atomic<bool>* cancel)
      : world_(world),
        prepared_(prepared),
        rays_of_(rays_of),
        settings_(settings),
        frame_(frame),
        moving_(moving),
        w_(settings.width),
        to_ndc_x_(2.0f / float(settings.width)),
        to_ndc_y_(2.0f / float(settings.height)),
        reach_(rays_of.reach(world.rays.bounds(), settings.width, settings.height)),
        adaptive_(settings.adaptive.noise_threshold > 0),
        min_spp_(std::clamp(settings.adaptive.min_spp, 1, settings.spp)),
        image_(out.image),
        variance_(variance),
        layers_(layers),
        split_(split),
        cancel_(cancel) {}

  // What one thread keeps from row to row: the rows' seeds and samplers
  // (their storage reused), and the rays and camera paths it has traced.
  struct Work {
    std::vector<PixelSeed> seeds;
    std::vector<Sampler> samplers;
    std::uint64_t rays = 0, paths = 0;
    int fewest = std::numeric_limits<int>::max(), most = 0;  // samples a pixel took
    Work() { seeds.reserve(kTile), samplers.reserve(kTile); }
  };

  // The n (at most kTile) pixels from (x0, y): sampled, then stored.
  void render_row(int x0, int y, int n, Work& work) {
    PixelSum sums[kTile];
    sample_row(x0, y, n, sums, work);
    for (int i = 0; i < n; ++i)
      work.fewest = std::min(work.fewest, sums[i].samples), work.most = std::max(work.most, sums[i].samples);
    store_row(x0, y, n, sums);
  }

 private:
  void sample_row(int x0, int y, int n, PixelSum* sums, Work& work) const {
    std::vector<PixelSeed>& seeds = work.seeds;
    std::vector<Sampler>& samplers = work.samplers;
    std::uint64_t &rays = work.rays, &paths = work.paths;
    seeds.clear();
    RayQuery queries[kTile];
    Hit hits[kTile];
    bool found[kTile];
    int active[kTile];  // the pixels of the row still sampling
    for (int i = 0; i < n; ++i) seeds.emplace_back(settings_.seed, frame_, std::uint32_t(y * w_ + x0 + i));
    const bool may_meet = reach_.overlaps(float(x0), float(y), float(x0 + n), float(y + 1), kFilterReach);
    const PixelPositions positions(seeds);
    int m = n;  // active[0, m): the pixels still sampling, in order
    for (int i = 0; i < n; ++i) active[i] = i;
    for (int s = 0; s < settings_.spp && m > 0; ++s) {
      // Heard within a sample of a row, whatever the sample count.
      if (cancel_ && cancel_->load(std::memory_order_relaxed)) return;
      float pu[kTile], pv[kTile];
      positions.draw(std::uint32_t(s), pu, pv);
      samplers.clear();
      for (int k = 0; k < m; ++k) {
        const int i = active[k];
        Sampler& sampler = samplers.emplace_back(seeds[i], std::uint32_t(s), 1);
        const Vec2f at = filter_sample(settings_.filter, {pu[i], pv[i]});
        const Vec2f lens = rays_of_.has_lens() ? sampler.next2() : Vec2f{};
        const float time = moving_ ? sampler.next() : 0.0f;
        queries[k] =
            rays_of_.generate((float(x0 + i) + at.x) * to_ndc_x_ - 1, 1 - (float(y) + at.y) * to_ndc_y_, lens, time);
      }
      if (may_meet) {
        world_.rays.intersect_coherent({queries, std::size_t(m)}, {hits, std::size_t(m)}, {found, std::size_t(m)});
        rays += std::uint64_t(m);
      } else {
        std::fill(found, found + m, false);
      }
      paths += std::uint64_t(m);
      for (int k = 0; k < m; ++k) {
        const KnownHit known{found[k] ? &hits[k] : nullptr};
        const Ray ray = rays_of_.ray(queries[k]);
        FirstSurface first;
        Vec3f smooth;
        const Vec3f l = trace_radiance(world_, prepared_, ray, settings_, samplers[k], rays, layers_ ? &first : nullptr,
                                       &known, split_ ? &smooth : nullptr);
        PixelSum& p = sums[active[k]];
        ++p.samples;
        if (isfinite(l)) {  // a NaN or inf sample is dropped, not poisoning the pixel
          p.sum += l, p.sum2 += l * l;
          if (split_) {
            const Vec3f sharp = l - smooth;
            p.smooth += smooth, p.smooth2 += smooth * smooth, p.sharp2 += sharp * sharp;
          }
        }
        if (first.hit) {
          ++p.covered;
          p.albedo += first.albedo;
          p.normal += first.normal;
          p.sun += first.sun;
          const float z = first.distance * dot(ray.dir, rays_of_.forward());
          if (z < p.nearest) p.nearest = z, p.part = float(first.part);
        }
      }
      const int taken = s + 1;
      if (adaptive_ && taken >= min_spp_ && (taken - min_spp_) % kAdaptiveStep == 0) {
        // A pixel stops when it and its neighbours in the row seem
        // converged: a pixel that has not yet met the rare bright
        // samples its neighbours met (a caustic's, a firefly's) has a
        // low mean and a low variance both, and alone it would stop
        // too early and too dark.
        bool converged[kTile];
        for (int i = 0; i < n; ++i)
          converged[i] = sums[i].samples < taken || settings_.adaptive.converged(sums[i].sum, sums[i].sum2, taken);
        m = int(std::remove_if(active, active + m,
                               [&](int i) {
                                 return converged[i] && (i == 0 || converged[i - 1]) &&
                                        (i == n - 1 || converged[i + 1]);
                               }) -
                active);
      }
    }
  }

  void store_row(int x0, int y, int n, const PixelSum* sums) const {
    for (int i = 0; i < n; ++i) {
      const int x = x0 + i;
      const auto pixel = std::size_t(y) * std::size_t(w_) + std::size_t(x);
      const PixelSum& p = sums[i];
      const float spp = float(p.samples);
      image_.at(x, y) = p.sum / spp;
      if (variance_) variance_->at(x, y) = variance_of_mean(p.sum, p.sum2, p.samples);
      if (split_) {
        split_->smooth.at(x, y) = p.smooth / spp;
        split_->smooth_variance.at(x, y) = variance_of_mean(p.smooth, p.smooth2, p.samples);
        split_->sharp_variance.at(x, y) = variance_of_mean(p.sum - p.smooth, p.sharp2, p.samples);
      }
      if (layers_ && !layers_->samples.empty()) layers_->samples[pixel] = spp;
      if (layers_ && p.covered > 0) {
        layers_->alpha[pixel] = float(p.covered) / spp;
        layers_->albedo.at(x, y) = p.albedo / float(p.covered);
        layers_->normal.at(x, y) = p.normal / float(p.covered);
        layers_->depth[pixel] = p.nearest;
        layers_->part[pixel] = p.part;
        layers_->sun[pixel] = p.sun / float(p.covered);
      }
    }
  }

  const World& world_;
  const PreparedLights& prepared_;
  const CameraRays& rays_of_;
  const RenderSettings& settings_;
  const std::uint32_t frame_;
  const bool moving_;
  const int w_;
  const float to_ndc_x_, to_ndc_y_;
  const CameraRays::PixelRect reach_;  // where in the image rays can meet the scene
  const bool adaptive_;
  const int min_spp_;
  Image& image_;
  Image* variance_;
  Layers* layers_;
  LightSplit* split_;
  const std::atomic<bool>* cancel_;  // raised: the rows in flight stop at their next sample
};

}  // namespace

Renderer::Renderer(int threads) : world_(std::make_unique<World>(threads)) {}

void Renderer::set_materials(std::vector<Material> materials) { world_->materials = std::move(materials); }

void Renderer::set_medium(std::optional<Medium> medium) {
  if (medium) {
    const Vec3f a = medium->absorption, s = medium->scattering;
    if (!isfinite(a) || !isfinite(s) || std::min({a.x, a.y, a.z, s.x, s.y, s.z}) < 0)
      throw std::invalid_argument("the medium's absorption and scattering must be finite and not negative");
    if (!(std::abs(medium->anisotropy) < 1)) throw std::invalid_argument("the medium's anisotropy must be in (-1, 1)");
  }
  world_->medium = std::move(medium);
}

std::uint32_t Renderer::add_mesh(Mesh mesh, bool deformable, bool moving) {
  return add(std::move(mesh), deformable, moving, false);
}

std::uint32_t Renderer::add_instanced_mesh(Mesh mesh, bool deformable, bool moving) {
  return add(std::move(mesh), deformable, moving, true);
}

void Renderer::set_instances(std::vector<Instance> instances) {
  std::vector<Placement> placements;
  for (const Instance& i : instances) {
    if (i.placement.mesh >= world_->meshes.size() || !world_->meshes[i.placement.mesh].instanced)
      throw std::invalid_argument("set_instances: mesh " + std::to_string(i.placement.mesh) + " is not instanced");
    for (const Affine& a : {i.placement.open, i.placement.close}) {
      const float s = length(a.x), tolerance = 1e-3f * s;
      if (!(s > 0) || !isfinite(a.offset) || std::abs(length(a.y) - s) > tolerance ||
          std::abs(length(a.z) - s) > tolerance || std::abs(dot(a.x, a.y)) > tolerance * s ||
          std::abs(dot(a.x, a.z)) > tolerance * s || std::abs(dot(a.y, a.z)) > tolerance * s)
        throw std::invalid_argument("set_instances: a placement is not a rotation, one scale and a move");
    }
    placements.push_back(i.placement);
  }
  world_->rays.set_instances(placements);
  world_->instances = std::move(instances);
  committed_ = false;
}

std::uint32_t Renderer::add(Mesh mesh, bool deformable, bool moving, bool instanced) {
  validate_mesh(mesh);
  for (const MeshPart& part : mesh.parts)
    if (part.material >= world_->materials.size())
      throw std::invalid_argument("mesh part \"" + part.name + "\" uses material " + std::to_string(part.material) +
                                  " of " + std::to_string(world_->materials.size()));
  const std::uint32_t id = instanced ? world_->rays.add_instanced_mesh(mesh.positions, mesh.indices, deformable, moving)
                                     : world_->rays.add_mesh(mesh.positions, mesh.indices, deformable, moving);
  return add_record(std::move(mesh), id, id, moving, instanced);
}

std::uint32_t Renderer::add_instanced_copy(std::uint32_t of, bool deformable, bool moving) {
  if (of >= world_->meshes.size() || !world_->meshes[of].instanced)
    throw std::invalid_argument("add_instanced_copy: mesh " + std::to_string(of) + " is not instanced");
  const std::uint32_t shape = world_->meshes[of].shape;
  Mesh copy;
  copy.normals = world_->meshes[of].mesh.normals;
  const std::uint32_t id = world_->rays.add_instanced_copy(shape, world_->rays.positions(of), deformable, moving);
  return add_record(std::move(copy), id, shape, moving, true);
}

// Files a mesh that the ray scene holds as `id` under its shading data; a
// copy (shape != id) has its parts' ids and cut-outs from its shape.
std::uint32_t Renderer::add_record(Mesh mesh, std::uint32_t id, std::uint32_t shape, bool moving, bool instanced) {
  const Mesh& parts = shape == id ? mesh : world_->meshes[shape].mesh;
  bool cut = false;
  for (const MeshPart& part : parts.parts) {
    const Material& material = world_->materials[part.material];
    cut = cut || material.alpha_mode != AlphaMode::opaque || material.refraction_ior > 0;
  }
  if (cut) {
    // The World is held by pointer, so this stays valid as meshes are added.
    const World* world = world_.get();
    world_->rays.set_cut_out(id, [world, shape](std::uint32_t tri, float u, float v, bool past_clear) {
      const Mesh& m = world->meshes[shape].mesh;
      const Material& material = world->materials[m.parts[m.triangle_part[tri]].material];
      return cut_away(material, m, tri, u, v, past_clear);
    });
  }
  const std::uint32_t first_part = shape == id ? part_count_ : world_->meshes[shape].first_part;
  if (shape == id) part_count_ += std::uint32_t(mesh.parts.size());
  std::vector<Vec3f> normals_close = moving ? mesh.normals : std::vector<Vec3f>{};
  mesh.positions = {};  // the ray scene holds them
  world_->meshes.push_back({std::move(mesh), shape, std::move(normals_close), first_part, instanced});
  committed_ = false;
  return id;
}

void Renderer::update_mesh(std::uint32_t id, std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                           std::span<const Vec3f> positions_close, std::span<const Vec3f> normals_close) {
  if (id >= world_->meshes.size()) throw std::invalid_argument("update_mesh: no mesh " + std::to_string(id));
  Mesh& mesh = world_->meshes[id].mesh;
  std::vector<Vec3f>& close = world_->meshes[id].normals_close;
  if (positions.size() != mesh.normals.size() || normals.size() != mesh.normals.size() ||
      positions_close.size() != normals_close.size() ||
      (!positions_close.empty() && positions_close.size() != positions.size()))
    throw std::invalid_argument("update_mesh: vertex count changed");
  if (!positions_close.empty() && close.empty())
    throw std::invalid_argument("update_mesh: shutter-close positions for a mesh that was not added as moving");
  std::copy(normals.begin(), normals.end(), mesh.normals.begin());
  if (!close.empty()) {
    const std::span<const Vec3f> n = normals_close.empty() ? normals : normals_close;
    std::copy(n.begin(), n.end(), close.begin());
  }
  world_->rays.update_positions(id, positions, positions_close);
  committed_ = false;
}

void Renderer::rebuild_deformable() {
  world_->rays.rebuild_deformable();
  committed_ = false;
}

void Renderer::commit() {
  world_->rays.commit();
  // The emitters at shutter open, for next-event estimation.
  world_->emitters = make_emitters(*world_);
  committed_ = true;
}

std::vector<std::string> Renderer::part_names() const {
  std::vector<std::string> names;
  for (const WorldMesh& m : world_->meshes)  // a copy has no parts of its own
    for (const MeshPart& part : m.mesh.parts) names.push_back(part.name);
  return names;
}

RenderedFrame Renderer::render(const Camera& camera, const Lights& lights, const RenderSettings& settings,
                               std::uint32_t frame, FrameExtras extras, const std::atomic<bool>* cancel,
                               std::atomic<float>* progress) const {
  if (!committed_) throw std::logic_error("Renderer::render before commit()");
  if (settings.width <= 0 || settings.height <= 0 || settings.spp <= 0 || settings.max_depth < 0)
    throw std::invalid_argument("render settings need a positive size and sample count");
  if (camera.projection == Projection::orthographic && !(camera.ortho_height > 0))
    throw std::invalid_argument("an orthographic camera needs a positive height");
  const auto start = std::chrono::steady_clock::now();
  const int w = settings.width, h = settings.height;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  RenderedFrame out;
  out.image = make_image(w, h);
  Image* variance = extras.variance ? &out.variance : nullptr;
  Layers* layers = extras.layers ? &out.layers : nullptr;
  if (variance) *variance = make_image(w, h);
  LightSplit* split = extras.split ? &out.split : nullptr;
  if (split) *split = {make_image(w, h), make_image(w, h), make_image(w, h)};
  if (layers) {
    *layers = {std::vector<float>(pixels),
               make_image(w, h),
               make_image(w, h),
               std::vector<float>(pixels),
               std::vector<float>(pixels, -1.0f),
               std::vector<float>(settings.adaptive.noise_threshold > 0 ? pixels : 0),
               std::vector<float>(pixels)};
  }

  const CameraRays rays_of(camera, settings);
  // Shutter times are drawn only when something moves during the shutter.
  bool moving = !(camera.shutter_travel == Vec3f{});
  for (const WorldMesh& m : world_->meshes) moving = moving || !m.normals_close.empty();
  const PreparedLights prepared = prepare_lights(lights, world_->medium);
  FrameSampler sampler(*world_, prepared, rays_of, settings, frame, moving, out, variance, layers, split, cancel);
  std::atomic<std::uint64_t> total_rays{0}, total_paths{0};
  std::atomic<int> fewest{std::numeric_limits<int>::max()}, most{0};
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::atomic<int> tiles_done{0};
  if (progress) progress->store(0);
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& tiles) {
    FrameSampler::Work work;
    for (int tile = tiles.begin(); tile < tiles.end(); ++tile) {
      if (cancel && cancel->load(std::memory_order_relaxed)) break;
      const int x0 = tile % tiles_x * kTile, y0 = tile / tiles_x * kTile;
      for (int y = y0; y < std::min(h, y0 + kTile); ++y) sampler.render_row(x0, y, std::min(w - x0, kTile), work);
      if (progress) progress->store(float(++tiles_done) / float(tiles_x * tiles_y), std::memory_order_relaxed);
    }
    total_rays += work.rays;
    total_paths += work.paths;
    for (int f = fewest.load(); work.fewest < f && !fewest.compare_exchange_weak(f, work.fewest);) {}
    for (int m = most.load(); work.most > m && !most.compare_exchange_weak(m, work.most);) {}
  });

  if (cancel && cancel->load()) throw Cancelled();
  out.stats.camera_paths = total_paths;
  out.stats.rays = total_rays;
  out.stats.pixels = pixels;
  out.stats.fewest_samples = std::min(fewest.load(), most.load()), out.stats.most_samples = most;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.camera_in_medium = world_->medium && world_->medium->region.contains(camera.position);
  return out;
}

}  // namespace finray::render
