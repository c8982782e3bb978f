// Non-local means (denoise_nlm.h).
#include "renderer/denoise_nlm.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "renderer/denoise_numerics.h"

namespace finray::render::denoising {
namespace {

// The first surfaces' features as planes of floats: albedo (3), normal (3),
// depth, alpha; each scaled by 1 / its sigma.
using Features = std::array<std::vector<float>, 8>;

// The image's pixels as planes of floats, for loops that vectorise.
struct Planes {
  int width = 0, height = 0;
  std::vector<float> r, g, b;     // colour
  std::vector<float> vr, vg, vb;  // its variance, smoothed
  Features feature;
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

// A row of the planes: its colour and variance, per channel.
struct Row {
  const float *r, *g, *b, *vr, *vg, *vb;
};
inline float noise_distance(float ci, float cj, float vi, float vj, float k2) {
  const float diff = ci - cj, least = vi < vj ? vi : vj;
  return (diff * diff - (vi + least)) / (1e-10f + k2 * (vi + vj));
}
// out[x], x in [x0, x1): the noise-normalised squared difference of pixel x
// of a row (r, g, b and their variances) and pixel x + shift of row q,
// averaged over colour (Rousselle et al. 2012, eq. 9). The row's planes
// come as restrict pointers, not as a Row, so that the loop vectorises.
void noise_distances(float* __restrict out, const float* __restrict r, const float* __restrict g,
                     const float* __restrict b, const float* __restrict vr, const float* __restrict vg,
                     const float* __restrict vb, const Row& q, int shift, int x0, int x1, float k2) {
  const float *qr = q.r, *qg = q.g, *qb = q.b, *qvr = q.vr, *qvg = q.vg, *qvb = q.vb;
  for (int x = x0; x < x1; ++x) {
    const int j = x + shift;
    out[x] = (noise_distance(r[x], qr[j], vr[x], qvr[j], k2) + noise_distance(g[x], qg[j], vg[x], qvg[j], k2) +
              noise_distance(b[x], qb[j], vb[x], qvb[j], k2)) *
             (1.0f / 3);
  }
}

// Adds to the sums of pixels x in [x0, x1) the colour of pixel x + shift of
// the row they are compared with (r, g, b) times its weight, from the patch
// distance (its sum over `patch_rows` rows) and the features' distance.
void accumulate(float* __restrict sr, float* __restrict sg, float* __restrict sb, float* __restrict sw,
                const float* __restrict patch, float patch_rows, const float* __restrict features,
                const float* __restrict r, const float* __restrict g, const float* __restrict b, int shift, int x0,
                int x1) {
  const float inv_rows = 1 / patch_rows;
  for (int x = x0; x < x1; ++x) {
    const float distance = patch[x] * inv_rows;
    const float weight = weight_of((distance > 0 ? distance : 0.0f) + 0.5f * features[x]);
    sr[x] += weight * r[x + shift], sg[x] += weight * g[x + shift], sb[x] += weight * b[x + shift];
    sw[x] += weight;
  }
}

// Filters rows [y0, y1) of the image into `out`. Every loop over a row's
// pixels away from its ends reads and writes contiguous floats, so that it
// vectorises; each pixel's sums still run over the offsets in one order.
void filter_rows(const Planes& p, const DenoiseSettings& s, int y0, int y1, Image& out) {
  const int w = p.width, h = p.height, f = s.patch, radius = s.radius;
  // The rows whose patch distances the band needs.
  const int ya = std::max(0, y0 - f), yb = std::min(h, y1 + f);
  const std::size_t W = std::size_t(w), rows = std::size_t(yb - ya), band = std::size_t(y1 - y0) * W;
  std::vector<float> d(rows * W), across(rows * W), column(W), features(W);
  std::vector<float> sum_r(band, 0), sum_g(band, 0), sum_b(band, 0), sum_w(band, 0);
  const float k2 = s.strength * s.strength, inv_patch = 1.0f / float(2 * f + 1);
  for (int oy = -radius; oy <= radius; ++oy)
    for (int ox = -radius; ox <= radius; ++ox) {
      // The pixels x of a row whose x + ox lies in it: [x_lo, x_hi).
      const int x_lo = std::clamp(-ox, 0, w), x_hi = std::clamp(w - ox, x_lo, w);
      // Per pixel p of the rows, the noise-normalised squared difference of
      // p and p + offset (Rousselle et al. 2012, eq. 9), averaged over colour.
      for (int y = ya; y < yb; ++y) {
        const int qy = std::clamp(y + oy, 0, h - 1);
        const std::size_t row = std::size_t(y) * W, qrow = std::size_t(qy) * W;
        float* dr = &d[std::size_t(y - ya) * W];
        auto row_at = [&](std::size_t first) {
          return Row{&p.r[first], &p.g[first], &p.b[first], &p.vr[first], &p.vg[first], &p.vb[first]};
        };
        const Row a = row_at(row), q = row_at(qrow);
        auto distances = [&](int x0, int x1, int shift) {
          noise_distances(dr, a.r, a.g, a.b, a.vr, a.vg, a.vb, q, shift, x0, x1, k2);
        };
        // Beyond the row's ends the other pixel is its end pixel, one at a time.
        for (int x = 0; x < x_lo; ++x) distances(x, x + 1, -x);
        distances(x_lo, x_hi, ox);
        for (int x = x_hi; x < w; ++x) distances(x, x + 1, w - 1 - x);
      }
      // Its mean over the patch: a box along the rows, then down the columns.
      for (std::size_t y = 0; y < rows; ++y) {
        const float* dr = &d[y * W];
        float* ar = &across[y * W];
        const int inner_lo = std::min(f, w), inner_hi = std::max(inner_lo, w - f);
        for (int x = inner_lo; x < inner_hi; ++x) ar[x] = dr[x - f];
        for (int t = 1 - f; t <= f; ++t)
          for (int x = inner_lo; x < inner_hi; ++x) ar[x] += dr[x + t];
        for (int x = inner_lo; x < inner_hi; ++x) ar[x] *= inv_patch;
        auto clipped = [&](int x) {  // near the row's ends, over the part of the box inside it
          const int first = std::max(0, x - f), last = std::min(w - 1, x + f);
          float sum = 0;
          for (int t = first; t <= last; ++t) sum += dr[t];
          ar[x] = sum / float(last - first + 1);
        };
        for (int x = 0; x < inner_lo; ++x) clipped(x);
        for (int x = inner_hi; x < w; ++x) clipped(x);
      }
      std::fill(column.begin(), column.end(), 0.0f);
      int lo = y0 - f, hi = y0 - f;  // rows [lo, hi) of the image are in `column`
      for (int y = y0; y < y1; ++y) {
        const int want_lo = std::max(ya, y - f), want_hi = std::min(yb, y + f + 1);
        for (; hi < want_hi; ++hi)
          if (hi >= ya) {
            const float* ar = &across[std::size_t(hi - ya) * W];
            for (std::size_t x = 0; x < W; ++x) column[x] += ar[x];
          }
        for (lo = std::max(lo, ya); lo < want_lo; ++lo) {
          const float* ar = &across[std::size_t(lo - ya) * W];
          for (std::size_t x = 0; x < W; ++x) column[x] -= ar[x];
        }
        const int qy = y + oy;
        if (qy < 0 || qy >= h) continue;
        const std::size_t row = std::size_t(y) * W, qrow = std::size_t(qy) * W;
        const std::size_t out_row = std::size_t(y - y0) * W;
        std::fill(features.begin() + x_lo, features.begin() + x_hi, 0.0f);
        for (const std::vector<float>& plane : p.feature) {
          const float *a = &plane[row], *b = &plane[qrow];
          for (int x = x_lo; x < x_hi; ++x) {
            const float diff = a[x] - b[x + ox];
            features[std::size_t(x)] += diff * diff;
          }
        }
        accumulate(&sum_r[out_row], &sum_g[out_row], &sum_b[out_row], &sum_w[out_row], column.data(),
                   float(want_hi - want_lo), features.data(), &p.r[qrow], &p.g[qrow], &p.b[qrow], ox, x_lo, x_hi);
      }
    }
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t o = std::size_t(y - y0) * W + std::size_t(x);
      out.at(x, y) = Vec3f{sum_r[o], sum_g[o], sum_b[o]} / sum_w[o];  // sum_w >= 1: the pixel itself
    }
}

}  // namespace

Image non_local_means(const Image& beauty, const Image& variance, const Layers& layers,
                      const DenoiseSettings& settings) {
  const Planes planes = make_planes(beauty, variance, layers, settings);
  Image out = make_image(beauty.width, beauty.height);
  // Each pixel's sum runs over the same offsets in the same order whatever the band.
  for_bands(beauty.height, [&](int y0, int y1) { filter_rows(planes, settings, y0, y1, out); });
  return out;
}

}  // namespace finray::render::denoising
