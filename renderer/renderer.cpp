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

#include "renderer/integrator.h"
#include "renderer/sampler.h"

namespace finray::render {
namespace {

// Camera rays from image-plane coordinates: pinhole or thin lens
// (perspective), or parallel (orthographic).
class CameraRays {
 public:
  CameraRays(const Camera& c, const RenderSettings& s) : c_(c) {
    forward_ = normalize(c.look_at - c.position);
    right_ = normalize(cross(forward_, c.up));
    up_ = cross(right_, forward_);
    const float aspect = float(s.width) / float(s.height);
    half_h_ = c.projection == Projection::orthographic ? 0.5f * c.ortho_height : std::tan(0.5f * radians(c.fov_deg));
    half_w_ = half_h_ * aspect;
    focus_ = c.focus_distance > 0 ? c.focus_distance : length(c.look_at - c.position);
    // A pixel's size: its angle (perspective) or its width in metres (orthographic).
    pixel_ = 2 * half_h_ / float(s.height);
  }
  Vec3f forward() const { return forward_; }
  bool has_lens() const { return c_.projection == Projection::perspective && c_.aperture_radius > 0; }

  // A rectangle of the image, in pixels (x right, y down from the top left).
  struct PixelRect {
    float x0, y0, x1, y1;
    // Whether it overlaps [x0, x1) x [y0, y1) widened by `margin` on every side.
    bool overlaps(float ax0, float ay0, float ax1, float ay1, float margin) const {
      return ax0 - margin < x1 && ax1 + margin > x0 && ay0 - margin < y1 && ay1 + margin > y0;
    }
  };
  // Where in a w x h image a ray can meet anything inside `box`: the bounding
  // rectangle of the box's corners as the camera sees them (a convex box
  // projects inside its corners' hull). The whole plane when that is not a
  // bound: a lens or a moving camera, or a corner behind a pinhole.
  PixelRect reach(const Bounds3f& box, int w, int h) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const PixelRect all{-kInf, -kInf, kInf, kInf};
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z))
      return {kInf, kInf, -kInf, -kInf};  // nothing to meet
    if (has_lens() || !(c_.shutter_travel == Vec3f{})) return all;
    PixelRect r{kInf, kInf, -kInf, -kInf};
    for (int k = 0; k < 8; ++k) {
      const Vec3f d =
          Vec3f{k & 1 ? box.hi.x : box.lo.x, k & 2 ? box.hi.y : box.lo.y, k & 4 ? box.hi.z : box.lo.z} - c_.position;
      float sx = dot(d, right_) / half_w_, sy = dot(d, up_) / half_h_;
      if (c_.projection == Projection::perspective) {
        const float z = dot(d, forward_);
        if (!(z > 0)) return all;
        sx /= z, sy /= z;
      }
      const float x = (sx + 1) * 0.5f * float(w), y = (1 - sy) * 0.5f * float(h);
      if (!std::isfinite(x) || !std::isfinite(y)) return all;
      r = {std::min(r.x0, x), std::min(r.y0, y), std::max(r.x1, x), std::max(r.y1, y)};
    }
    return r;
  }

  // (sx, sy) in [-1, 1]^2 across the image, x right and y up; `lens` and
  // `time` uniform in [0, 1).
  // The ray as a batch query: from its start over its whole length.
  RayQuery generate(float sx, float sy, Vec2f lens, float time) const {
    Vec3f origin = c_.position + c_.shutter_travel * time, dir;
    const Vec3f across = right_ * (sx * half_w_) + up_ * (sy * half_h_);
    if (c_.projection == Projection::orthographic) {
      origin = origin + across, dir = forward_;
    } else {
      dir = normalize(forward_ + across);
      if (has_lens()) {
        // Thin lens: every ray through the pixel's point on the focus plane.
        const Vec3f focus_point = origin + dir * (focus_ / dot(dir, forward_));
        const Vec2f d = concentric_disk(lens);
        origin = origin + (right_ * d.x + up_ * d.y) * c_.aperture_radius;
        dir = normalize(focus_point - origin);
      }
    }
    return {origin, dir, 0.0f, std::numeric_limits<float>::infinity(), time};
  }
  // The camera ray of a query, with its footprint: one pixel wide at the
  // start (orthographic), or widening by a pixel's angle (perspective).
  Ray ray(const RayQuery& q) const {
    const bool parallel = c_.projection == Projection::orthographic;
    return {q.origin, q.dir, q.time, parallel ? pixel_ : 0.0f, parallel ? 0.0f : pixel_};
  }

 private:
  // Shirley & Chiu's concentric map of the square onto the unit disc.
  static Vec2f concentric_disk(Vec2f u) {
    const float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {};
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
      r = a, phi = (kPi / 4) * (b / a);
    } else {
      r = b, phi = kPi / 2 - (kPi / 4) * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
  }

  Camera c_;
  Vec3f forward_, right_, up_;
  float half_w_ = 1, half_h_ = 1, focus_ = 1, pixel_ = 0;
};

// A sample position in the pixel, relative to its top-left corner, drawn
// from the reconstruction filter itself (a Gaussian of standard deviation 0.5
// pixel, or the box) (filter importance sampling: every
// sample stays in its own pixel with equal weight, so the image does not
// depend on the order in which tiles finish).
// The Gaussian is separable: each coordinate is drawn by its own inverse
// CDF, tabulated once (which keeps the sampler's 2D stratification). It is
// truncated at 3 standard deviations.
class GaussianTable {
 public:
  static constexpr int kSize = 512;
  static constexpr float kSigma = 0.5f;  // pixels
  GaussianTable() {
    // Inverse of the truncated normal CDF by bisection on erf.
    const double lo = std::erf(-3 / std::sqrt(2.0)), hi = -lo;
    for (int i = 0; i <= kSize; ++i) {
      const double target = lo + (hi - lo) * i / kSize;
      double a = -3, b = 3;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (a + b);
        (std::erf(m / std::sqrt(2.0)) < target ? a : b) = m;
      }
      inverse_[i] = float(0.5 * (a + b)) * kSigma;
    }
  }
  float offset(float u) const {
    const float x = u * kSize;
    const int i = std::min(int(x), kSize - 1);
    return lerp(inverse_[i], inverse_[i + 1], x - float(i));
  }

 private:
  float inverse_[kSize + 1];
};

Vec2f filter_sample(PixelFilter filter, Vec2f u) {
  if (filter == PixelFilter::box) return u;
  static const GaussianTable table;
  return {0.5f + table.offset(u.x), 0.5f + table.offset(u.y)};
}

// Whether the material's alpha cuts the triangle away at (u, v).
bool cut_away(const Material& material, const Mesh& mesh, std::uint32_t tri, float u, float v) {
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
  validate_mesh(mesh);
  for (const MeshPart& part : mesh.parts)
    if (part.material >= world_->materials.size())
      throw std::invalid_argument("mesh part \"" + part.name + "\" uses material " + std::to_string(part.material) +
                                  " of " + std::to_string(world_->materials.size()));
  const std::uint32_t id = world_->rays.add_mesh(mesh.positions, mesh.indices, deformable, moving);
  bool cut = false;
  for (const MeshPart& part : mesh.parts) cut = cut || world_->materials[part.material].alpha_mode != AlphaMode::opaque;
  if (cut) {
    // The World is held by pointer, so this stays valid as meshes are added.
    const World* world = world_.get();
    world_->rays.set_cut_out(id, [world, id](std::uint32_t tri, float u, float v) {
      const Mesh& m = world->meshes[id];
      const Material& material = world->materials[m.parts[m.triangle_part[tri]].material];
      return cut_away(material, m, tri, u, v);
    });
  }
  const std::uint32_t first =
      world_->meshes.empty() ? 0 : world_->first_part.back() + std::uint32_t(world_->meshes.back().parts.size());
  world_->first_part.push_back(first);
  world_->normals_close.push_back(moving ? mesh.normals : std::vector<Vec3f>{});
  world_->meshes.push_back(std::move(mesh));
  committed_ = false;
  return id;
}

void Renderer::update_mesh(std::uint32_t id, std::span<const Vec3f> positions, std::span<const Vec3f> normals,
                           std::span<const Vec3f> positions_close, std::span<const Vec3f> normals_close) {
  if (id >= world_->meshes.size()) throw std::invalid_argument("update_mesh: no mesh " + std::to_string(id));
  Mesh& mesh = world_->meshes[id];
  std::vector<Vec3f>& close = world_->normals_close[id];
  if (positions.size() != mesh.positions.size() || normals.size() != mesh.normals.size() ||
      positions_close.size() != normals_close.size() ||
      (!positions_close.empty() && positions_close.size() != positions.size()))
    throw std::invalid_argument("update_mesh: vertex count changed");
  if (!positions_close.empty() && close.empty())
    throw std::invalid_argument("update_mesh: shutter-close positions for a mesh that was not added as moving");
  std::copy(positions.begin(), positions.end(), mesh.positions.begin());
  std::copy(normals.begin(), normals.end(), mesh.normals.begin());
  if (!close.empty()) {
    const std::span<const Vec3f> n = normals_close.empty() ? normals : normals_close;
    std::copy(n.begin(), n.end(), close.begin());
  }
  world_->rays.update_positions(id, positions, positions_close);
  committed_ = false;
}

void Renderer::commit() {
  world_->rays.commit();
  // The emitters at shutter open, for next-event estimation.
  Emitters& e = world_->emitters;
  e = {};
  e.index.resize(world_->meshes.size());
  std::vector<float> power;
  for (std::uint32_t g = 0; g < world_->meshes.size(); ++g) {
    const Mesh& mesh = world_->meshes[g];
    bool emits = false;
    for (const MeshPart& part : mesh.parts) emits = emits || luminance(world_->materials[part.material].emission) > 0;
    if (!emits) continue;  // most meshes: no per-triangle pass each frame
    for (std::uint32_t t = 0; t < triangle_count(mesh); ++t) {
      const float lum = luminance(world_->materials[mesh.parts[mesh.triangle_part[t]].material].emission);
      if (!(lum > 0)) continue;
      const Vec3f a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                  c = mesh.positions[mesh.indices[3 * t + 2]];
      const float area = 0.5f * length(cross(b - a, c - a));
      if (!(area > 0)) continue;
      if (e.index[g].empty()) e.index[g].assign(triangle_count(mesh), -1);
      e.index[g][t] = std::int32_t(e.triangles.size());
      e.triangles.push_back({g, t, area});
      power.push_back(lum * area);
    }
  }
  double total = 0;
  e.cdf.push_back(0);
  for (float p : power) e.cdf.push_back(float(total += p));
  for (float& c : e.cdf) c = float(c / total);
  committed_ = true;
}

std::vector<std::string> Renderer::part_names() const {
  std::vector<std::string> names;
  for (const Mesh& mesh : world_->meshes)
    for (const MeshPart& part : mesh.parts) names.push_back(part.name);
  return names;
}

Image Renderer::render(const Camera& camera, const Lights& lights, const RenderSettings& settings, std::uint32_t frame,
                       RenderStats* stats, const std::atomic<bool>* cancel, Image* variance, Layers* layers) const {
  if (!committed_) throw std::logic_error("Renderer::render before commit()");
  if (settings.width <= 0 || settings.height <= 0 || settings.spp <= 0 || settings.max_depth < 0)
    throw std::invalid_argument("render settings need a positive size and sample count");
  if (camera.projection == Projection::orthographic && !(camera.ortho_height > 0))
    throw std::invalid_argument("an orthographic camera needs a positive height");
  const auto start = std::chrono::steady_clock::now();
  const int w = settings.width, h = settings.height;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  Image image = make_image(w, h);
  if (variance) *variance = make_image(w, h);
  if (layers) {
    *layers = {std::vector<float>(pixels),
               make_image(w, h),
               make_image(w, h),
               std::vector<float>(pixels),
               std::vector<float>(pixels, -1.0f),
               std::vector<float>(settings.adaptive.noise_threshold > 0 ? pixels : 0)};
  }

  const CameraRays rays_of(camera, settings);
  // Shutter times are drawn only when something moves during the shutter.
  bool moving = !(camera.shutter_travel == Vec3f{});
  for (const auto& close : world_->normals_close) moving = moving || !close.empty();
  const PreparedLights prepared = prepare_lights(lights, world_->medium);
  std::atomic<std::uint64_t> total_rays{0};
  const float to_ndc_x = 2.0f / float(w), to_ndc_y = 2.0f / float(h);
  // The image is cut into fixed tiles, whatever the thread count, and each
  // tile's rows are rendered a sample at a time: the camera rays of a row's
  // pixels for one sample index are traced together, as one coherent batch,
  // and each path goes on from its own first hit. A pixel's samples are
  // still summed in their own order, so the image does not depend on which
  // thread renders which tile.
  //
  // Rows whose samples cannot reach the scene's bounds (the pixel filter
  // spreads them at most 1.5 pixels outside their pixels; 2 is kept) are not
  // traced: every one of their camera rays misses.
  const CameraRays::PixelRect scene_reach = rays_of.reach(world_->rays.bounds(), w, h);
  constexpr float kFilterReach = 2;
  constexpr int kTile = 16;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  struct PixelSum {
    Vec3f sum, sum2, albedo, normal;
    int samples = 0, covered = 0;
    float nearest = std::numeric_limits<float>::infinity(), part = -1;
  };
  // Adaptive sampling: after the first min_spp samples, and every
  // kAdaptiveStep after, a pixel whose mean is known well enough stops
  // (AdaptiveSampling::converged, below). The decision reads the samples of
  // the pixel's own tile row alone, so the image still does not depend on
  // the thread count.
  constexpr int kAdaptiveStep = 4;
  const bool adaptive = settings.adaptive.noise_threshold > 0;
  const int min_spp = std::clamp(settings.adaptive.min_spp, 1, settings.spp);
  std::atomic<std::uint64_t> total_paths{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& tiles) {
    std::uint64_t rays = 0, paths = 0;
    std::vector<PixelSeed> seeds;
    std::vector<Sampler> samplers;
    seeds.reserve(kTile), samplers.reserve(kTile);
    PixelSum sums[kTile];
    RayQuery queries[kTile];
    Hit hits[kTile];
    bool found[kTile];
    int active[kTile];  // the pixels of the row still sampling
    for (int tile = tiles.begin(); tile < tiles.end(); ++tile) {
      if (cancel && cancel->load(std::memory_order_relaxed)) break;
      const int x0 = tile % tiles_x * kTile, y0 = tile / tiles_x * kTile;
      const int n = std::min(w - x0, kTile);
      for (int y = y0; y < std::min(h, y0 + kTile); ++y) {
        seeds.clear();
        for (int i = 0; i < n; ++i) {
          seeds.emplace_back(settings.seed, frame, std::uint32_t(y * w + x0 + i));
          sums[i] = {};
        }
        const bool may_meet = scene_reach.overlaps(float(x0), float(y), float(x0 + n), float(y + 1), kFilterReach);
        const PixelPositions positions(seeds);
        int m = n;  // active[0, m): the pixels still sampling, in order
        for (int i = 0; i < n; ++i) active[i] = i;
        for (int s = 0; s < settings.spp && m > 0; ++s) {
          float pu[kTile], pv[kTile];
          positions.draw(std::uint32_t(s), pu, pv);
          samplers.clear();
          for (int k = 0; k < m; ++k) {
            const int i = active[k];
            Sampler& sampler = samplers.emplace_back(seeds[i], std::uint32_t(s), 1);
            const Vec2f at = filter_sample(settings.filter, {pu[i], pv[i]});
            const Vec2f lens = rays_of.has_lens() ? sampler.next2() : Vec2f{};
            const float time = moving ? sampler.next() : 0.0f;
            queries[k] =
                rays_of.generate((float(x0 + i) + at.x) * to_ndc_x - 1, 1 - (float(y) + at.y) * to_ndc_y, lens, time);
          }
          if (may_meet) {
            world_->rays.intersect_coherent({queries, std::size_t(m)}, {hits, std::size_t(m)}, {found, std::size_t(m)});
            rays += std::uint64_t(m);
          } else {
            std::fill(found, found + m, false);
          }
          paths += std::uint64_t(m);
          for (int k = 0; k < m; ++k) {
            const KnownHit known{found[k] ? &hits[k] : nullptr};
            const Ray ray = rays_of.ray(queries[k]);
            FirstSurface first;
            const Vec3f l =
                trace_radiance(*world_, prepared, ray, settings, samplers[k], rays, layers ? &first : nullptr, &known);
            PixelSum& p = sums[active[k]];
            ++p.samples;
            if (isfinite(l)) p.sum += l, p.sum2 += l * l;  // a NaN or inf sample is dropped, not poisoning the pixel
            if (first.hit) {
              ++p.covered;
              p.albedo += first.albedo;
              p.normal += first.normal;
              const float z = first.distance * dot(ray.dir, rays_of.forward());
              if (z < p.nearest) p.nearest = z, p.part = float(first.part);
            }
          }
          const int taken = s + 1;
          if (adaptive && taken >= min_spp && (taken - min_spp) % kAdaptiveStep == 0) {
            // A pixel stops when it and its neighbours in the row seem
            // converged: a pixel that has not yet met the rare bright
            // samples its neighbours met (a caustic's, a firefly's) has a
            // low mean and a low variance both, and alone it would stop
            // too early and too dark.
            bool converged[kTile];
            for (int i = 0; i < n; ++i)
              converged[i] = sums[i].samples < taken || settings.adaptive.converged(sums[i].sum, sums[i].sum2, taken);
            m = int(std::remove_if(active, active + m,
                                   [&](int i) {
                                     return converged[i] && (i == 0 || converged[i - 1]) &&
                                            (i == n - 1 || converged[i + 1]);
                                   }) -
                    active);
          }
        }
        for (int i = 0; i < n; ++i) {
          const int x = x0 + i;
          const auto pixel = std::size_t(y) * std::size_t(w) + std::size_t(x);
          const PixelSum& p = sums[i];
          const float spp = float(p.samples);
          image.at(x, y) = p.sum / spp;
          if (variance) {
            variance->at(x, y) = variance_of_mean(p.sum, p.sum2, p.samples);
          }
          if (layers && !layers->samples.empty()) layers->samples[pixel] = spp;
          if (layers && p.covered > 0) {
            layers->alpha[pixel] = float(p.covered) / spp;
            layers->albedo.at(x, y) = p.albedo / float(p.covered);
            layers->normal.at(x, y) = p.normal / float(p.covered);
            layers->depth[pixel] = p.nearest;
            layers->part[pixel] = p.part;
          }
        }
      }
    }
    total_rays += rays;
    total_paths += paths;
  });

  if (cancel && cancel->load()) throw Cancelled();
  if (stats) {
    stats->camera_paths = total_paths;
    stats->rays = total_rays;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

}  // namespace finray::render
