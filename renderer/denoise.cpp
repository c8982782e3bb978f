#include "renderer/denoise.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace finray::render {
namespace {

// exp(-x), x >= 0, for a filter weight: 0 where it would underflow.
// glibc's expf takes a slow path for each such weight (it sets errno); at 1
// spp, where most of a window's weights underflow, that was 60 % of the
// denoiser's time at 720p.
inline float weight_of(float x) { return x < 87.0f ? std::exp(-x) : 0.0f; }

// The first surfaces' features as planes of floats: albedo (3), normal (3),
// depth, alpha; each scaled by 1 / its sigma.
using Features = std::array<std::vector<float>, 8>;

// The image's pixels as planes of floats, for loops that vectorise.
struct Planes {
  int width = 0, height = 0;
  std::vector<float> r, g, b;     // colour
  std::vector<float> vr, vg, vb;  // its variance, smoothed
  Features feature;
  float at(const std::vector<float>& plane, int x, int y) const {
    return plane[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
};

// The variance of the mean of one pixel is itself a noisy estimate (from a
// few samples): a 3x3 box of it is a steadier one (as Cycles' NLM smooths its
// variance before use).
std::vector<float> smoothed(const Image& variance, int channel) {
  const int w = variance.width, h = variance.height;
  std::vector<float> out(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = 0;
      int count = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          sum += variance.at(xx, yy)[channel], ++count;
        }
      out[std::size_t(y) * std::size_t(w) + std::size_t(x)] = sum / float(count);
    }
  return out;
}

Features make_features(const Layers& layers, const DenoiseSettings& s) {
  Features f;
  const std::size_t n = layers.alpha.size();
  for (auto& plane : f) plane.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      f[c][i] = layers.albedo.pixels[i][c] / s.albedo_sigma;
      f[3 + c][i] = layers.normal.pixels[i][c] / s.normal_sigma;
    }
    // Depth on a log scale, so that its tolerance is relative.
    f[6][i] = layers.depth[i] > 0 ? std::log(layers.depth[i]) / s.depth_sigma : 0.0f;
    f[7][i] = layers.alpha[i] / s.alpha_sigma;
  }
  return f;
}

Planes make_planes(const Image& beauty, const Image& variance, const Layers& layers, const DenoiseSettings& s) {
  Planes p;
  p.width = beauty.width, p.height = beauty.height;
  const std::size_t n = beauty.pixels.size();
  p.r.resize(n), p.g.resize(n), p.b.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    p.r[i] = beauty.pixels[i].x, p.g[i] = beauty.pixels[i].y, p.b[i] = beauty.pixels[i].z;
  p.vr = smoothed(variance, 0), p.vg = smoothed(variance, 1), p.vb = smoothed(variance, 2);
  p.feature = make_features(layers, s);
  return p;
}

// Filters rows [y0, y1) of the image into `out`.
void filter_rows(const Planes& p, const DenoiseSettings& s, int y0, int y1, Image& out) {
  const int w = p.width, h = p.height, f = s.patch, radius = s.radius;
  // The rows whose patch distances the band needs.
  const int ya = std::max(0, y0 - f), yb = std::min(h, y1 + f);
  const std::size_t rows = std::size_t(yb - ya), band = std::size_t(y1 - y0) * std::size_t(w);
  std::vector<float> d(rows * std::size_t(w)), across(rows * std::size_t(w)), column(std::size_t{0} + std::size_t(w));
  std::vector<float> sum_r(band, 0), sum_g(band, 0), sum_b(band, 0), sum_w(band, 0);
  const float k2 = s.strength * s.strength;
  for (int oy = -radius; oy <= radius; ++oy)
    for (int ox = -radius; ox <= radius; ++ox) {
      // Per pixel p of the rows, the noise-normalised squared difference of
      // p and p + offset (Rousselle et al. 2012, eq. 9), averaged over colour.
      for (int y = ya; y < yb; ++y) {
        const int qy = std::clamp(y + oy, 0, h - 1);
        const std::size_t row = std::size_t(y) * std::size_t(w), qrow = std::size_t(qy) * std::size_t(w);
        float* dr = &d[std::size_t(y - ya) * std::size_t(w)];
        for (int x = 0; x < w; ++x) {
          const std::size_t i = row + std::size_t(x), j = qrow + std::size_t(std::clamp(x + ox, 0, w - 1));
          auto term = [&](const std::vector<float>& c, const std::vector<float>& v) {
            const float diff = c[i] - c[j], vi = v[i], vj = v[j];
            return (diff * diff - (vi + std::min(vi, vj))) / (1e-10f + k2 * (vi + vj));
          };
          dr[x] = (term(p.r, p.vr) + term(p.g, p.vg) + term(p.b, p.vb)) * (1.0f / 3);
        }
      }
      // Its mean over the patch: a box along the rows, then down the columns.
      for (std::size_t y = 0; y < rows; ++y) {
        const float* dr = &d[y * std::size_t(w)];
        float* ar = &across[y * std::size_t(w)];
        float run = 0;
        for (int x = 0; x < std::min(f, w); ++x) run += dr[x];
        for (int x = 0; x < w; ++x) {
          if (x + f < w) run += dr[x + f];
          if (x - f - 1 >= 0) run -= dr[x - f - 1];
          ar[x] = run / float(std::min(w - 1, x + f) - std::max(0, x - f) + 1);
        }
      }
      std::fill(column.begin(), column.end(), 0.0f);
      int lo = y0 - f, hi = y0 - f;  // rows [lo, hi) of the image are in `column`
      for (int y = y0; y < y1; ++y) {
        const int want_lo = std::max(ya, y - f), want_hi = std::min(yb, y + f + 1);
        for (; hi < want_hi; ++hi)
          if (hi >= ya)
            for (int x = 0; x < w; ++x)
              column[std::size_t(x)] += across[std::size_t(hi - ya) * std::size_t(w) + std::size_t(x)];
        for (lo = std::max(lo, ya); lo < want_lo; ++lo)
          for (int x = 0; x < w; ++x)
            column[std::size_t(x)] -= across[std::size_t(lo - ya) * std::size_t(w) + std::size_t(x)];
        const float inv_rows = 1.0f / float(want_hi - want_lo);
        const int qy = y + oy;
        if (qy < 0 || qy >= h) continue;
        const std::size_t row = std::size_t(y) * std::size_t(w), qrow = std::size_t(qy) * std::size_t(w);
        const std::size_t out_row = std::size_t(y - y0) * std::size_t(w);
        const int x_lo = std::max(0, -ox), x_hi = std::min(w, w - ox);
        for (int x = x_lo; x < x_hi; ++x) {
          const std::size_t i = row + std::size_t(x), j = qrow + std::size_t(x + ox);
          float features = 0;
          for (const std::vector<float>& plane : p.feature) {
            const float diff = plane[i] - plane[j];
            features += diff * diff;
          }
          const float weight = weight_of(std::max(0.0f, column[std::size_t(x)] * inv_rows) + 0.5f * features);
          const std::size_t o = out_row + std::size_t(x);
          sum_r[o] += weight * p.r[j], sum_g[o] += weight * p.g[j], sum_b[o] += weight * p.b[j];
          sum_w[o] += weight;
        }
      }
    }
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t o = std::size_t(y - y0) * std::size_t(w) + std::size_t(x);
      out.at(x, y) = Vec3f{sum_r[o], sum_g[o], sum_b[o]} / sum_w[o];  // sum_w >= 1: the pixel itself
    }
}

// The edge-avoiding a-trous wavelet filter (Dammertz, Sewtz, Hanika & Lensch
// 2010, "Edge-Avoiding A-Trous Wavelet Transform for fast Global Illumination
// Filtering"), with the variance-guided colour weight of SVGF (Schied et al.
// 2017): passes of a 5x5 B3-spline kernel whose taps are 1, 2, 4, ... pixels
// apart, each tap weighted by how alike the two pixels' features are and how
// far their colours differ in units of the expected noise, the variance
// carried through each pass. It reaches far (about 2^(passes + 1) pixels) at the
// cost of 25 taps a pass: what light that is smooth but noisy needs.
Image atrous(const Image& colour, const Image& variance, const Features& features, const DenoiseSettings& s) {
  const int w = colour.width, h = colour.height;
  const std::size_t n = colour.pixels.size();
  std::vector<Vec3f> c(colour.pixels.begin(), colour.pixels.end()), next(n);
  std::vector<float> v(n), v_next(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = (variance.pixels[i].x + variance.pixels[i].y + variance.pixels[i].z) / 3;
  constexpr float kernel[5] = {1.0f / 16, 1.0f / 4, 3.0f / 8, 1.0f / 4, 1.0f / 16};
  std::vector<float> v_blur(n);
  for (int pass = 0; pass < s.passes; ++pass) {
    const int step = 1 << pass;
    // The variance, 3x3 blurred, for the colour weight's scale.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float sum = 0, weight = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
            const float k = kernel[dx + 2] * kernel[dy + 2];
            sum += k * v[std::size_t(yy) * std::size_t(w) + std::size_t(xx)], weight += k;
          }
        v_blur[std::size_t(y) * std::size_t(w) + std::size_t(x)] = sum / weight;
      }
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y < rows.end(); ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
          const float li = luminance(c[i]);
          const float scale = 1 / (s.colour_sigma * std::sqrt(v_blur[i]) + 1e-6f);
          Vec3f sum;
          float weights = 0, variances = 0;
          for (int dy = -2; dy <= 2; ++dy) {
            const int yy = y + dy * step;
            if (yy < 0 || yy >= h) continue;
            for (int dx = -2; dx <= 2; ++dx) {
              const int xx = x + dx * step;
              if (xx < 0 || xx >= w) continue;
              const std::size_t j = std::size_t(yy) * std::size_t(w) + std::size_t(xx);
              float distance = 0;
              for (const std::vector<float>& plane : features) {
                const float d = plane[i] - plane[j];
                distance += d * d;
              }
              const float weight =
                  kernel[dx + 2] * kernel[dy + 2] * weight_of(std::abs(li - luminance(c[j])) * scale + 0.5f * distance);
              sum += c[j] * weight;
              weights += weight;
              variances += weight * weight * v[j];
            }
          }
          next[i] = sum / weights;  // weights > 0: the pixel itself
          v_next[i] = variances / (weights * weights);
        }
    });
    std::swap(c, next);
    std::swap(v, v_next);
  }
  Image out = make_image(w, h);
  std::copy(c.begin(), c.end(), out.pixels.begin());
  return out;
}

}  // namespace

Image denoise(const Image& beauty, const Image& variance, const Layers& layers, const DenoiseSettings& settings) {
  const std::size_t n = beauty.pixels.size();
  if (variance.pixels.size() != n || layers.albedo.pixels.size() != n || layers.normal.pixels.size() != n ||
      layers.depth.size() != n || layers.alpha.size() != n)
    throw std::invalid_argument("denoise: the variance and the layers must match the image's size");
  if (settings.radius < 0 || settings.patch < 0 || !(settings.strength > 0))
    throw std::invalid_argument("denoise: the radius and patch must not be negative, the strength must be positive");
  const Planes planes = make_planes(beauty, variance, layers, settings);
  Image out = make_image(beauty.width, beauty.height);
  // Bands of rows, fixed whatever the thread count: each pixel's sum runs over
  // the same offsets in the same order, so the result is too.
  constexpr int kBand = 32;
  const int bands = (beauty.height + kBand - 1) / kBand;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b < r.end(); ++b)
      filter_rows(planes, settings, b * kBand, std::min(beauty.height, (b + 1) * kBand), out);
  });
  return out;
}

Image denoise(const Image& beauty, const Layers& layers, const LightSplit& split, const DenoiseSettings& settings) {
  const std::size_t n = beauty.pixels.size();
  if (split.indirect.pixels.size() != n || split.direct_variance.pixels.size() != n ||
      split.indirect_variance.pixels.size() != n)
    throw std::invalid_argument("denoise: the light split must match the image's size");
  Image direct = make_image(beauty.width, beauty.height);
  for (std::size_t i = 0; i < n; ++i) direct.pixels[i] = beauty.pixels[i] - split.indirect.pixels[i];
  Image out = denoise(direct, split.direct_variance, layers, settings);
  DenoiseSettings wide = settings;
  const float k = settings.indirect_feature_tolerance;
  wide.albedo_sigma *= k, wide.normal_sigma *= k, wide.depth_sigma *= k, wide.alpha_sigma *= k;
  const Image indirect = atrous(split.indirect, split.indirect_variance, make_features(layers, wide), wide);
  for (std::size_t i = 0; i < n; ++i) out.pixels[i] += indirect.pixels[i];
  return out;
}

}  // namespace finray::render
