// Non-local means (denoise_nlm.h).
#include "renderer/denoise_nlm.h"

#include <algorithm>
#include <array>
#include <cmath>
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
    // The features' squared distance is in their sigmas: a Gaussian, exp(-d^2 / 2).
    const float weight = weight_of((distance > 0 ? distance : 0.0f) + 0.5f * features[x]);
    sr[x] += weight * r[x + shift], sg[x] += weight * g[x + shift], sb[x] += weight * b[x + shift];
    sw[x] += weight;
  }
}

// One band of rows [y0, y1) of the image filtered. For each offset of the
// search window in turn: every pixel's noise distance to its pixel at the
// offset (pixel_distances), their means over the patch (patch_means: a box
// along the rows, then down the columns as the rows are weighed), and each
// pixel's weight and colour added to its sums (weigh_rows). Every loop over
// a row's pixels away from its ends reads and writes contiguous floats, so
// that it vectorises; each pixel's sums still run over the offsets in one order.
class BandFilter {
 public:
  BandFilter(const Planes& p, const DenoiseSettings& s, int y0, int y1)
      : p_(p),
        s_(s),
        w_(p.width),
        h_(p.height),
        f_(s.patch),
        y0_(y0),
        y1_(y1),
        ya_(std::max(0, y0 - s.patch)),  // the rows whose patch distances the band needs
        yb_(std::min(p.height, y1 + s.patch)),
        W_(std::size_t(p.width)),
        rows_(std::size_t(yb_ - ya_)),
        d_(rows_ * W_),
        across_(rows_ * W_),
        column_(W_),
        features_(W_),
        sum_r_(std::size_t(y1 - y0) * W_, 0),
        sum_g_(sum_r_),
        sum_b_(sum_r_),
        sum_w_(sum_r_),
        k2_(s.strength * s.strength),
        inv_patch_(1.0f / float(2 * s.patch + 1)) {}

  void add_offset(int ox, int oy) {
    // The pixels x of a row whose x + ox lies in it: [x_lo, x_hi).
    const int x_lo = std::clamp(-ox, 0, w_), x_hi = std::clamp(w_ - ox, x_lo, w_);
    pixel_distances(ox, oy, x_lo, x_hi);
    patch_means_across();
    weigh_rows(ox, oy, x_lo, x_hi);
  }

  void store(Image& out) const {
    for (int y = y0_; y < y1_; ++y)
      for (int x = 0; x < w_; ++x) {
        const std::size_t o = std::size_t(y - y0_) * W_ + std::size_t(x);
        out.at(x, y) = Vec3f{sum_r_[o], sum_g_[o], sum_b_[o]} / sum_w_[o];  // sum_w >= 1: the pixel itself
      }
  }

 private:
  // Per pixel p of the rows, the noise-normalised squared difference of p
  // and p + offset (Rousselle et al. 2012, eq. 9), averaged over colour.
  void pixel_distances(int ox, int oy, int x_lo, int x_hi) {
    for (int y = ya_; y < yb_; ++y) {
      const int qy = std::clamp(y + oy, 0, h_ - 1);
      const std::size_t row = std::size_t(y) * W_, qrow = std::size_t(qy) * W_;
      float* dr = &d_[std::size_t(y - ya_) * W_];
      auto row_at = [&](std::size_t first) {
        return Row{&p_.r[first], &p_.g[first], &p_.b[first], &p_.vr[first], &p_.vg[first], &p_.vb[first]};
      };
      const Row a = row_at(row), q = row_at(qrow);
      auto distances = [&](int x0, int x1, int shift) {
        noise_distances(dr, a.r, a.g, a.b, a.vr, a.vg, a.vb, q, shift, x0, x1, k2_);
      };
      // Beyond the row's ends the other pixel is its end pixel, one at a time.
      for (int x = 0; x < x_lo; ++x) distances(x, x + 1, -x);
      distances(x_lo, x_hi, ox);
      for (int x = x_hi; x < w_; ++x) distances(x, x + 1, w_ - 1 - x);
    }
  }

  // The distances' mean over the patch along each row (near the row's ends,
  // over the part of the patch inside it).
  void patch_means_across() {
    const int f = f_, w = w_;
    for (std::size_t y = 0; y < rows_; ++y) {
      const float* dr = &d_[y * W_];
      float* ar = &across_[y * W_];
      const int inner_lo = std::min(f, w), inner_hi = std::max(inner_lo, w - f);
      for (int x = inner_lo; x < inner_hi; ++x) ar[x] = dr[x - f];
      for (int t = 1 - f; t <= f; ++t)
        for (int x = inner_lo; x < inner_hi; ++x) ar[x] += dr[x + t];
      for (int x = inner_lo; x < inner_hi; ++x) ar[x] *= inv_patch_;
      auto clipped = [&](int x) {
        const int first = std::max(0, x - f), last = std::min(w - 1, x + f);
        float sum = 0;
        for (int t = first; t <= last; ++t) sum += dr[t];
        ar[x] = sum / float(last - first + 1);
      };
      for (int x = 0; x < inner_lo; ++x) clipped(x);
      for (int x = inner_hi; x < w; ++x) clipped(x);
    }
  }

  // Down the band: the patch's rows summed in `column` as it slides, the
  // features' distance, and the weighted colour of the pixel at the offset
  // added to each pixel's sums.
  void weigh_rows(int ox, int oy, int x_lo, int x_hi) {
    std::fill(column_.begin(), column_.end(), 0.0f);
    int lo = y0_ - f_, hi = y0_ - f_;  // rows [lo, hi) of the image are in `column`
    for (int y = y0_; y < y1_; ++y) {
      const int want_lo = std::max(ya_, y - f_), want_hi = std::min(yb_, y + f_ + 1);
      for (; hi < want_hi; ++hi)
        if (hi >= ya_) {
          const float* ar = &across_[std::size_t(hi - ya_) * W_];
          for (std::size_t x = 0; x < W_; ++x) column_[x] += ar[x];
        }
      for (lo = std::max(lo, ya_); lo < want_lo; ++lo) {
        const float* ar = &across_[std::size_t(lo - ya_) * W_];
        for (std::size_t x = 0; x < W_; ++x) column_[x] -= ar[x];
      }
      const int qy = y + oy;
      if (qy < 0 || qy >= h_) continue;
      const std::size_t row = std::size_t(y) * W_, qrow = std::size_t(qy) * W_;
      const std::size_t out_row = std::size_t(y - y0_) * W_;
      std::fill(features_.begin() + x_lo, features_.begin() + x_hi, 0.0f);
      for (const std::vector<float>& plane : p_.feature) {
        const float *a = &plane[row], *b = &plane[qrow];
        for (int x = x_lo; x < x_hi; ++x) {
          const float diff = a[x] - b[x + ox];
          features_[std::size_t(x)] += diff * diff;
        }
      }
      accumulate(&sum_r_[out_row], &sum_g_[out_row], &sum_b_[out_row], &sum_w_[out_row], column_.data(),
                 float(want_hi - want_lo), features_.data(), &p_.r[qrow], &p_.g[qrow], &p_.b[qrow], ox, x_lo, x_hi);
    }
  }

  const Planes& p_;
  const DenoiseSettings& s_;
  const int w_, h_, f_, y0_, y1_, ya_, yb_;
  const std::size_t W_, rows_;
  std::vector<float> d_, across_, column_, features_;
  std::vector<float> sum_r_, sum_g_, sum_b_, sum_w_;
  const float k2_, inv_patch_;
};

// Filters rows [y0, y1) of the image into `out`, offset by offset.
void filter_rows(const Planes& p, const DenoiseSettings& s, int y0, int y1, Image& out) {
  BandFilter band(p, s, y0, y1);
  for (int oy = -s.radius; oy <= s.radius; ++oy)
    for (int ox = -s.radius; ox <= s.radius; ++ox) band.add_offset(ox, oy);
  band.store(out);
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
