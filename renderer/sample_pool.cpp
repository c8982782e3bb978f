// A frame's samples pooled with its neighbours' (sample_pool.h).
#include "renderer/sample_pool.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace finray::render {

namespace {

// The sum of the squares of n samples whose mean is `mean` and whose mean's
// variance is `variance` (variance_of_mean undone; exact for one sample).
Vec3f sum_of_squares(Vec3f mean, Vec3f variance, float n) { return (variance * (n - 1) + mean * mean) * n; }

// The 3 x 3 mean of a light's luminance about each pixel (fewer at the
// border), and its standard error squared: the nine's spread over nine, so
// that texture and noise alike widen what counts as agreeing.
struct BoxLight {
  std::vector<float> mean, error2;
};

BoxLight box_light(const Image& light) {
  const int w = light.width, h = light.height;
  BoxLight box{std::vector<float>(light.pixels.size()), std::vector<float>(light.pixels.size())};
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      float sum = 0, sum2 = 0, n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const float l = luminance(light.at(u, v));
          sum += l, sum2 += l * l, n += 1;
        }
      const float mean = sum / n, spread = std::max(sum2 - mean * mean * n, 0.0f) / (n - 1);
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      box.mean[i] = mean, box.error2[i] = spread / n;
    }
  });
  return box;
}

// One frame as the pool reads it: its smooth light's 3 x 3 means, and,
// when `with_sharp` (a pixel of the pooled frame may hold one sample), its
// sharp light and the 3 x 3 means of that.
struct PoolFrame {
  const FrameSamples* samples;
  BoxLight box;
  Image sharp;
  BoxLight sharp_box;

  PoolFrame(const FrameSamples& s, bool with_sharp) : samples(&s) {
    const RenderedFrame& f = *s.frame;
    if (f.layers.alpha.empty() || f.split.smooth.pixels.size() != f.image.pixels.size() ||
        s.seen.size() != f.image.pixels.size())
      throw std::invalid_argument("pool_samples: a frame lacks its layers, its light split or what it sees");
    box = box_light(f.split.smooth);
    if (!with_sharp) return;
    sharp = f.image;
    for (std::size_t i = 0; i < sharp.pixels.size(); ++i) sharp.pixels[i] -= f.split.smooth.pixels[i];
    sharp_box = box_light(sharp);
  }
  const Image& smooth() const { return samples->frame->split.smooth; }
  const Image& smooth_variance() const { return samples->frame->split.smooth_variance; }
  float samples_at(std::size_t i, int spp) const {
    const Layers& l = samples->frame->layers;
    return l.samples.empty() ? float(spp) : l.samples[i];
  }
};

// Whether pixel j of `then` saw the surface point pixel i of `now` sees,
// each pixel's features from `n_now` and `n_then` samples.
bool same_surface(const PoolFrame& now, std::size_t i, float n_now, const PoolFrame& then, std::size_t j, float n_then,
                  float distance_then, const PoolSettings& s) {
  const SurfaceSeen &a = now.samples->seen[i], &b = then.samples->seen[j];
  if (a.mesh != b.mesh || a.instance != b.instance) return false;
  if (a.mesh != kNoMesh && !(std::abs(b.distance - distance_then) <= s.depth_tolerance * distance_then)) return false;
  const Layers &la = now.samples->frame->layers, &lb = then.samples->frame->layers;
  // Coverage is a share of few samples: it may differ by its noise too.
  const float coverage = (la.alpha[i] * n_now + lb.alpha[j] * n_then) / (n_now + n_then);
  const float noise = std::sqrt(coverage * (1 - coverage) * (1 / n_now + 1 / n_then));
  if (!(std::abs(la.alpha[i] - lb.alpha[j]) <= s.coverage_tolerance + s.coverage_sigmas * noise)) return false;
  if (la.alpha[i] > 0 && lb.alpha[j] > 0) {
    const Vec3f na = la.normal.pixels[i], nb = lb.normal.pixels[j];
    if (!(dot(na, nb) >= s.min_normal_cos * length(na) * length(nb))) return false;
  }
  return true;
}

bool light_agrees(const BoxLight& a, std::size_t i, const BoxLight& b, std::size_t j, const PoolSettings& s) {
  const float error = std::sqrt(a.error2[i] + b.error2[j]);
  return std::abs(a.mean[i] - b.mean[j]) <= s.light_sigmas * error + s.light_share * std::max(a.mean[i], b.mean[j]);
}

// A pixel's first-surface features, summed over the frames that saw its
// surface: coverage over the samples, albedo and normal over those that met it.
struct FeatureSums {
  float samples = 0, covered = 0;
  Vec3f albedo, normal;
  void add(const Layers& l, std::size_t i, float n) {
    const float c = l.alpha[i] * n;
    samples += n, covered += c, albedo += l.albedo.pixels[i] * c, normal += l.normal.pixels[i] * c;
  }
  void store(Layers& l, std::size_t i) const {
    l.alpha[i] = covered / samples;
    if (covered > 0) l.albedo.pixels[i] = albedo / covered, l.normal.pixels[i] = normal / covered;
  }
};

// One light's samples at a pixel, summed over the frames that gave them.
struct Sums {
  Vec3f sum, sum2;
  float n = 0;
  void add(Vec3f mean, Vec3f variance, float count) {
    sum += mean * count, sum2 += sum_of_squares(mean, variance, count), n += count;
  }
};

// The samples' variance s^2 (two or more).
Vec3f sample_spread(const Sums& s) {
  const Vec3f mean = s.sum / s.n;
  return max(s.sum2 / s.n - mean * mean, Vec3f{}) * (s.n / (s.n - 1));
}

// A pixel whose pooled light holds one sample has no spread of its own: it
// takes the mean one-sample variance of its 5 x 5 neighbours that have one
// (none: zero, as a one-sample render gives).
void fill_single_samples(std::vector<Vec3f>& sample_variance, const std::vector<float>& n, int w, int h,
                         Image& variance) {
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      if (n[i] >= 2) continue;
      Vec3f sum;
      int count = 0;
      for (int v = std::max(y - 2, 0); v <= std::min(y + 2, h - 1); ++v)
        for (int u = std::max(x - 2, 0); u <= std::min(x + 2, w - 1); ++u) {
          const std::size_t j = std::size_t(v) * std::size_t(w) + std::size_t(u);
          if (n[j] >= 2) sum += sample_variance[j], ++count;
        }
      variance.pixels[i] = count ? sum / float(count) / std::max(n[i], 1.0f) : Vec3f{};
    }
  });
}

}  // namespace

RenderedFrame pool_samples(const FrameSamples& now, std::span<const NeighbourSamples> neighbours, int spp,
                           const PoolSettings& settings, PoolStats* stats) {
  // Only a pixel of one sample takes its sharp light's spread from the pool.
  const std::vector<float>& counts = now.frame->layers.samples;
  const bool with_sharp =
      counts.empty() ? spp < 2 : std::any_of(counts.begin(), counts.end(), [](float n) { return n < 2; });
  const PoolFrame here(now, with_sharp);
  std::vector<PoolFrame> around;
  around.reserve(neighbours.size());
  for (const NeighbourSamples& n : neighbours) {
    if (n.points.size() != now.seen.size() || n.samples.frame->image.width != now.frame->image.width ||
        n.samples.frame->image.height != now.frame->image.height)
      throw std::invalid_argument("pool_samples: a neighbouring frame is not of the frame's size");
    around.emplace_back(n.samples, with_sharp);
  }
  const int w = now.frame->image.width, h = now.frame->image.height;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);

  RenderedFrame out = *now.frame;
  std::vector<Vec3f> sample_variance(pixels);
  std::vector<float> count(pixels);
  std::vector<double> taken(static_cast<std::size_t>(h));
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const float n_here = here.samples_at(i, spp);
      Sums light;
      FeatureSums features;
      light.add(here.smooth().pixels[i], here.smooth_variance().pixels[i], n_here);
      const bool single = with_sharp && n_here < 2;
      Sums sharp;
      if (single) sharp.add(here.sharp.pixels[i], now.frame->split.sharp_variance.pixels[i], n_here);
      features.add(now.frame->layers, i, n_here);
      for (std::size_t k = 0; k < around.size(); ++k) {
        const PixelThen& point = neighbours[k].points[i];
        if (!std::isfinite(point.then.x) || !std::isfinite(point.then.y)) continue;
        const float qx = std::floor(point.then.x), qy = std::floor(point.then.y);
        if (qx < 0 || qy < 0 || qx >= float(w) || qy >= float(h)) continue;
        const std::size_t j = std::size_t(qy) * std::size_t(w) + std::size_t(qx);
        const PoolFrame& then = around[k];
        const float n_then = then.samples_at(j, spp);
        if (!same_surface(here, i, n_here, then, j, n_then, point.distance, settings)) continue;
        features.add(then.samples->frame->layers, j, n_then);
        if (single && light_agrees(here.sharp_box, i, then.sharp_box, j, settings))
          sharp.add(then.sharp.pixels[j], then.samples->frame->split.sharp_variance.pixels[j], n_then);
        if (!light_agrees(here.box, i, then.box, j, settings)) continue;
        light.add(then.smooth().pixels[j], then.smooth_variance().pixels[j], n_then);
        taken[std::size_t(y)] += 1;
      }
      features.store(out.layers, i);
      if (single && sharp.n >= 2)  // its own mean, its spread from the pool's agreeing samples
        out.split.sharp_variance.pixels[i] = sample_spread(sharp) / n_here;
      const Vec3f mean = light.sum / light.n;
      sample_variance[i] = light.n >= 2 ? sample_spread(light) : Vec3f{};  // none yet: fill_single_samples
      out.image.pixels[i] += mean - out.split.smooth.pixels[i];
      out.split.smooth.pixels[i] = mean;
      out.split.smooth_variance.pixels[i] = sample_variance[i] / light.n;
      count[i] = light.n;
    }
  });
  fill_single_samples(sample_variance, count, w, h, out.split.smooth_variance);
  if (!out.variance.pixels.empty())
    for (std::size_t i = 0; i < pixels; ++i)
      out.variance.pixels[i] = out.split.sharp_variance.pixels[i] + out.split.smooth_variance.pixels[i];
  if (stats) {
    double sum = 0;
    for (double t : taken) sum += t;
    stats->taken = neighbours.empty() ? 0 : sum / (double(pixels) * double(neighbours.size()));
  }
  return out;
}

}  // namespace finray::render
