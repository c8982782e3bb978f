#include "renderer/denoise.h"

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

namespace finray::render {
namespace {

// exp(-x), x >= 0, for a filter weight, 0 where it would underflow: Cephes'
// expf (x = n ln 2 + r, |r| <= ln 2 / 2; exp(-r) by its polynomial, 2^-n
// from the exponent's bits), within 2 ulp, without branches or calls, so
// that the filter's loops vectorise. (glibc's expf, called per weight, also
// took a slow path for each weight that underflows.)
inline float weight_of(float x) {
  // x clamped to 87 as bits (a float's, x >= 0, order as integers): a
  // float select here kept GCC from vectorising the loop.
  const int bits = std::bit_cast<int>(x), most = std::bit_cast<int>(87.0f);
  const float xc = std::bit_cast<float>(bits < most ? bits : most);
  const float n = float(int(xc * 1.44269504f + 0.5f));         // x >= 0: truncation rounds
  const float r = n * 0.693359375f - xc - n * 2.12194440e-4f;  // -(x - n ln 2), in two parts
  float p = 1.9875691500e-4f;                                  // Horner
  for (const float c : {1.3981999507e-3f, 8.3334519073e-3f, 4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f})
    p = p * r + c;
  const float e = p * r * r + r + 1;
  const float scale = std::bit_cast<float>((127 - int(n)) << 23);  // 2^-n
  const int keep = -int(x < 87.0f);                                // all bits, or none
  return std::bit_cast<float>(std::bit_cast<int>(e * scale) & keep);
}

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

// The smooth light's filter: at each pixel, a linear model of the colour
// in the first surfaces' features, fitted by least squares over the square
// window about it (the guided filter of He, Sun & Tang 2013, with several
// guides, as Bauszat, Eisemann & Magnor 2011 filter global illumination).
// The light a surface reflects varies with its normal and its albedo, and
// water's glow with the depth and across the picture: a model linear in them
// follows a curved body's shading and a gradient exactly, where a weighted
// mean of neighbours (the edge-avoiding a-trous filter first used here)
// blurred them, and where no colour weight makes the result darker than the
// input (a weight that rejects a neighbour's bright outlier loses its light).
// The guides at each pixel, all zero where no surface was met but the last
// two: coverage; coverage times the normal (3), times the albedo's
// luminance, times the log depth and times the sun's share (Layers::sun);
// the pixel's column and row over the radius. Under water the sun's share
// is the caustic pattern, and the indirect light on a floor follows it: the
// sunlight scattered forward just above the floor, and reflected between its
// ripples (the floor's error at 720p and 4 spp 0.0297 without it, 0.0247 with
// it; docs/performance.md).
// Pixel i's column and row over the radius, the last two guides of each set.
inline void position(std::size_t i, std::size_t width, float inv_radius, float* f) {
  f[0] = float(i % width) * inv_radius, f[1] = float(i / width) * inv_radius;
}

class SurfaceGuides {
 public:
  static constexpr int kCount = 9;
  static constexpr int kSurface = kCount - 2;
  explicit SurfaceGuides(const Layers& layers, int width)
      : width_(std::size_t(width)), surface_(layers.alpha.size() * kSurface) {
    for (std::size_t i = 0; i < layers.alpha.size(); ++i) {
      const float a = layers.alpha[i];
      const Vec3f n = layers.normal.pixels[i];
      float* f = &surface_[kSurface * i];
      f[0] = a, f[1] = a * n.x, f[2] = a * n.y, f[3] = a * n.z;
      f[4] = a * luminance(layers.albedo.pixels[i]);
      f[5] = layers.depth[i] > 0 ? a * std::log(layers.depth[i]) : 0.0f;
      f[6] = layers.sun.empty() ? 0.0f : a * layers.sun[i];
    }
  }
  // Pixel i's guides, its column and row over the radius last.
  void at(std::size_t i, float inv_radius, float* f) const {
    std::copy_n(&surface_[kSurface * i], kSurface, f);
    position(i, width_, inv_radius, f + kSurface);
  }
  // How much pixel i counts in the fits: every pixel alike.
  float weight(std::size_t) const { return 1; }

 private:
  std::size_t width_;
  std::vector<float> surface_;
};

// Where the camera rays meet no surface, under water, the sharp light is the
// water's single scattering of the suns (the shafts; the environment's is in
// the smooth light): smooth across the picture, and noisier than the non-local means'
// window can average away (it holds 169 pixels). There it is fitted by a
// plane in the pixel's column and row, each pixel counting by the share of
// its paths that met no surface, so that no surface's light enters the fit
// (the open water's error at 720p and 4 spp 0.0111 instead of 0.0133).
class OpenGuides {
 public:
  static constexpr int kCount = 2;
  OpenGuides(const Layers& layers, int width) : width_(std::size_t(width)), alpha_(layers.alpha) {}
  void at(std::size_t i, float inv_radius, float* f) const { position(i, width_, inv_radius, f); }
  float weight(std::size_t i) const { return 1 - alpha_[i]; }

 private:
  std::size_t width_;
  const std::vector<float>& alpha_;
};

// The number of pixels of the window of `radius` about (x, y), clipped to the image.
double window_cells(int w, int h, int radius, int x, int y) {
  return double(std::min(h - 1, y + radius) - std::max(0, y - radius) + 1) *
         double(std::min(w - 1, x + radius) - std::max(0, x - radius) + 1);
}

// For each row y of [y0, y1) for which wanted(y), calls row(y, means)
// with the means over the (2 radius + 1)^2 window about each pixel of the
// row, clipped to the image, of the `count` values that values(i, v) writes
// for pixel i: means holds count values per pixel of the row (the rows
// between are slid past, not summed across). The sums run in double, a row in
// and a row out as the window slides down, so the result depends on y0 (a
// fixed band) but not on the thread that filters it.
template <class Wanted, class Values, class Row>
void box_means(int w, int h, int radius, int y0, int y1, const Wanted& wanted, int count, const Values& values,
               const Row& row) {
  const std::size_t stride = std::size_t(count);
  std::vector<double> column(stride * std::size_t(w), 0.0), run(stride);
  std::vector<float> v(stride), means(stride * std::size_t(w));
  auto add_row = [&](int y, double sign) {
    for (int x = 0; x < w; ++x) {
      values(std::size_t(y) * std::size_t(w) + std::size_t(x), v.data());
      double* c = &column[std::size_t(x) * stride];
      for (std::size_t k = 0; k < stride; ++k) c[k] += sign * double(v[k]);
    }
  };
  for (int y = std::max(0, y0 - radius); y <= std::min(h - 1, y0 + radius); ++y) add_row(y, 1);
  for (int y = y0; y < y1; ++y) {
    if (y > y0) {
      if (y + radius < h) add_row(y + radius, 1);
      if (y - radius - 1 >= 0) add_row(y - radius - 1, -1);
    }
    if (!wanted(y)) continue;
    std::fill(run.begin(), run.end(), 0.0);
    for (int x = 0; x < std::min(radius, w); ++x)
      for (std::size_t k = 0; k < stride; ++k) run[k] += column[std::size_t(x) * stride + k];
    for (int x = 0; x < w; ++x) {
      if (x + radius < w)
        for (std::size_t k = 0; k < stride; ++k) run[k] += column[std::size_t(x + radius) * stride + k];
      if (x - radius - 1 >= 0)
        for (std::size_t k = 0; k < stride; ++k) run[k] -= column[std::size_t(x - radius - 1) * stride + k];
      const double cells = window_cells(w, h, radius, x, y);
      for (std::size_t k = 0; k < stride; ++k) means[std::size_t(x) * stride + k] = float(run[k] / cells);
    }
    row(y, means.data());
  }
}

// Runs body(y0, y1) over bands of kBand rows in parallel: fixed bands, so
// that a result does not depend on the thread count.
constexpr int kBand = 32;
template <class Body>
void for_bands(int height, const Body& body) {
  const int bands = (height + kBand - 1) / kBand;
  tbb::parallel_for(tbb::blocked_range<int>(0, bands), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b < r.end(); ++b) body(b * kBand, std::min(height, (b + 1) * kBand));
  });
}

// The Cholesky factor of S + eps I, for a symmetric positive semi-definite
// S (the guides' covariance over a window, regularised).
template <int kGuides>
class Cholesky {
 public:
  Cholesky(const double S[kGuides][kGuides], double eps) {
    for (int i = 0; i < kGuides && ok_; ++i)
      for (int j = 0; j <= i; ++j) {
        double sum = S[i][j] + (i == j ? eps : 0.0);
        for (int k = 0; k < j; ++k) sum -= L_[i][k] * L_[j][k];
        if (i == j) {
          ok_ = sum > 0;
          if (!ok_) break;
          L_[i][i] = std::sqrt(sum);
        } else {
          L_[i][j] = sum / L_[j][j];
        }
      }
  }
  // False where S + eps I is too ill-conditioned to factor.
  bool ok() const { return ok_; }
  // x = (S + eps I)^-1 b, for three right-hand sides (the colour's channels).
  void solve(const double b[kGuides][3], double x[kGuides][3]) const {
    for (int c = 0; c < 3; ++c) {
      double y[kGuides];
      forward(b, c, y);
      for (int i = kGuides - 1; i >= 0; --i) {
        double sum = y[i];
        for (int k = i + 1; k < kGuides; ++k) sum -= L_[k][i] * x[k][c];
        x[i][c] = sum / L_[i][i];
      }
    }
  }
  // d^T (S + eps I)^-1 d.
  double quadratic(const double d[kGuides]) const {
    double b[kGuides][3], y[kGuides], sum = 0;
    for (int i = 0; i < kGuides; ++i) b[i][0] = d[i];
    forward(b, 0, y);
    for (int i = 0; i < kGuides; ++i) sum += y[i] * y[i];
    return sum;
  }

 private:
  void forward(const double b[kGuides][3], int c, double y[kGuides]) const {
    for (int i = 0; i < kGuides; ++i) {
      double sum = b[i][c];
      for (int k = 0; k < i; ++k) sum -= L_[i][k] * y[k];
      y[i] = sum / L_[i][i];
    }
  }
  double L_[kGuides][kGuides];  // the lower triangle
  bool ok_ = true;
};

// For a set of G guides: the model of each window, a slope per guide and an
// offset per channel, and then whether it was fitted at all (no pixel of
// the window may count); a pixel's statistics: its guides, its colour, and
// the guides' products with each other (the upper triangle) and with the colour.
template <class Guides>
struct Sizes {
  static constexpr int kGuides = Guides::kCount;
  static constexpr int kCoefficients = 3 * (kGuides + 1), kModel = kCoefficients + 1;
  static constexpr int kPairs = kGuides * (kGuides + 1) / 2;
  static constexpr int kStats = kGuides + 3 + kPairs + 3 * kGuides;
};

// The windows are fitted on a grid of square cells of pixels, as the fast
// guided filter does (He & Sun 2015): a window is the square of cells
// within `cell_radius` of its own, so that a fit costs a cell, not a pixel,
// and its statistics are the sums of its pixels' (not of the cells' means),
// so that its model is still the least-squares fit to every pixel in it.
// About kCellsPerRadius cells span a window's radius: the windows' models,
// averaged over the cells about a pixel and interpolated between cells,
// vary smoothly enough that more cells change nothing one would see (at 720p
// and 4 spp, 0.0204 from the reference at one pixel a cell, and at 4 cells a radius).
constexpr int kCellsPerRadius = 4;
// Below this radius a cell is one pixel, and a fit costs a pixel: regress
// tries such a radius per tile only where the whole image chose it.
constexpr int kMinTiledRadius = 2 * kCellsPerRadius;
struct Grid {
  Grid(int w, int h, int radius)
      : step(std::max(1, radius / kCellsPerRadius)),
        cell_radius(radius / step),
        width((w + step - 1) / step),
        height((h + step - 1) / step) {}
  int step, cell_radius;  // pixels a cell, cells a window's radius
  int width, height;      // cells
};

// Writes to v the sums of the statistics (kStats) of the pixels of cell
// `cell` of the grid, each times its weight, and, last, the sum of their
// weights. `inv_radius` scales the guides' column and row.
template <class Guides>
void cell_sums(const Image& colour, const Guides& guides, const Grid& grid, float inv_radius, std::size_t cell,
               float* v) {
  constexpr int kGuides = Guides::kCount, kStats = Sizes<Guides>::kStats;
  const int w = colour.width, h = colour.height, s = grid.step;
  const int cx = int(cell % std::size_t(grid.width)), cy = int(cell / std::size_t(grid.width));
  double sum[kStats + 1] = {};
  float stats[kStats];
  for (int y = cy * s; y < std::min(h, (cy + 1) * s); ++y)
    for (int x = cx * s; x < std::min(w, (cx + 1) * s); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const float weight = guides.weight(i);
      if (!(weight > 0)) continue;
      float* f = stats;
      guides.at(i, inv_radius, f);
      const Vec3f c = colour.pixels[i];
      float* mc = stats + kGuides;
      mc[0] = c.x, mc[1] = c.y, mc[2] = c.z;
      float* p = mc + 3;
      for (int k = 0; k < kGuides; ++k)
        for (int l = k; l < kGuides; ++l) *p++ = f[k] * f[l];
      for (int k = 0; k < kGuides; ++k)
        for (int ch = 0; ch < 3; ++ch) *p++ = f[k] * mc[ch];
      for (int k = 0; k < kStats; ++k) sum[k] += double(weight) * double(stats[k]);
      sum[kStats] += double(weight);
    }
  for (int k = 0; k <= kStats; ++k) v[k] = float(sum[k]);
}

// The rows of pixels on which the risk of a radius is estimated: the same
// for every radius.
constexpr int kRiskRowStep = 8;
// The risk is summed over square tiles of kRiskTile pixels a side, and the
// radius chosen per tile (see regress).
constexpr int kRiskTile = 64;
struct RiskTiles {
  RiskTiles(int w, int h) : x((w + kRiskTile - 1) / kRiskTile), y((h + kRiskTile - 1) / kRiskTile) {}
  int x, y;  // tiles across and down
  std::size_t count() const { return std::size_t(x) * std::size_t(y); }
  std::size_t at(int tx, int ty) const { return std::size_t(ty) * std::size_t(x) + std::size_t(tx); }
  std::size_t of_pixel(int px, int py) const { return at(px / kRiskTile, py / kRiskTile); }
};

// Fits the model of the window about each cell of the grid: the weighted
// least-squares fit to its pixels, each counting by guides.weight. With
// `variance` (the colour's, per pixel), writes to `risk` instead Stein's
// unbiased risk estimate (SURE; Stein 1981, as Li, Wu & Chuang 2012 choose
// a filter's scale by it) of the squared error of the model of each pixel's
// cell's window at the pixel, summed over the pixels of every
// kRiskRowStep-th row and the channels, each by its weight, per tile of
// kRiskTile pixels (row-major): the residual, less the noise, plus twice
// the noise times the pixel's leverage on the fit.
template <class Guides>
std::unique_ptr<float[]> fit_windows(const Image& colour, const Guides& guides, const Grid& grid, int radius, float eps,
                                     const Image* variance = nullptr, std::vector<double>* risk = nullptr) {
  using N = Sizes<Guides>;
  constexpr int kGuides = N::kGuides, kStats = N::kStats, kPairs = N::kPairs, kCoefficients = N::kCoefficients;
  const int w = colour.width, h = colour.height;
  const float inv_radius = 1 / float(radius);
  constexpr std::size_t kStride = kStats + 1;
  // Kept when no risk is asked for; every entry is written, so none is zeroed first.
  const std::size_t cells = std::size_t(grid.width) * std::size_t(grid.height);
  std::unique_ptr<float[]> model = risk ? nullptr : std::make_unique_for_overwrite<float[]>(cells * N::kModel);
  const RiskTiles tiles(w, h);
  std::vector<std::vector<double>> band_risk(std::size_t((grid.height + kBand - 1) / kBand));
  // The cell rows holding rows of pixels the risk is estimated on: [first, last).
  auto risk_rows = [&](int cy, int& first, int& last) {
    first = (cy * grid.step + kRiskRowStep - 1) / kRiskRowStep * kRiskRowStep;
    last = std::min(h, (cy + 1) * grid.step);
    return first < last;
  };
  for_bands(grid.height, [&](int y0, int y1) {
    std::vector<double>& band_sum = band_risk[std::size_t(y0 / kBand)];
    if (risk) band_sum.assign(tiles.count(), 0.0);
    box_means(
        grid.width, grid.height, grid.cell_radius, y0, y1,
        [&](int cy) {
          int first, last;
          return !risk || risk_rows(cy, first, last);
        },
        int(kStride), [&](std::size_t cell, float* v) { cell_sums(colour, guides, grid, inv_radius, cell, v); },
        [&](int cy, const float* means) {
          for (int cx = 0; cx < grid.width; ++cx) {
            const std::size_t cell = std::size_t(cy) * std::size_t(grid.width) + std::size_t(cx);
            const float* m = means + std::size_t(cx) * kStride;
            float kept[N::kModel];
            float* out = risk ? kept : &model[cell * N::kModel];
            // The weight per cell, as the stats: their ratio is the mean over the window's pixels.
            const double pixels = m[kStats];
            out[kCoefficients] = pixels > 0 ? 1.0f : 0.0f;
            if (!(pixels > 0)) {  // no pixel of the window counts: no model
              std::fill_n(out, kCoefficients, 0.0f);
              continue;
            }
            double mean[kStats];
            for (int k = 0; k < kStats; ++k) mean[k] = double(m[k]) / pixels;
            const double *mf = mean, *mc = mean + kGuides, *ff = mc + 3, *fc = ff + kPairs;
            double S[kGuides][kGuides], b[kGuides][3], slope[kGuides][3] = {};
            for (int k = 0, pair = 0; k < kGuides; ++k)
              for (int l = k; l < kGuides; ++l, ++pair) S[k][l] = S[l][k] = ff[pair] - mf[k] * mf[l];
            for (int k = 0; k < kGuides; ++k)
              for (int ch = 0; ch < 3; ++ch) b[k][ch] = fc[3 * k + ch] - mf[k] * mc[ch];
            const Cholesky<kGuides> fit(S, eps);
            if (fit.ok()) fit.solve(b, slope);
            for (int ch = 0; ch < 3; ++ch) {
              double offset = mc[ch];
              for (int k = 0; k < kGuides; ++k) offset -= slope[k][ch] * mf[k], out[3 * k + ch] = float(slope[k][ch]);
              out[3 * kGuides + ch] = float(offset);
            }
            if (!risk) continue;
            const double in_window = pixels * window_cells(grid.width, grid.height, grid.cell_radius, cx, cy);
            int first, last;
            risk_rows(cy, first, last);
            for (int y = first; y < last; y += kRiskRowStep)
              for (int x = cx * grid.step; x < std::min(w, (cx + 1) * grid.step); ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
                const double weight = guides.weight(i);
                if (!(weight > 0)) continue;
                float f[kGuides];
                double d[kGuides];
                guides.at(i, inv_radius, f);
                for (int k = 0; k < kGuides; ++k) d[k] = double(f[k]) - mf[k];
                const double leverage = weight * (1 + (fit.ok() ? fit.quadratic(d) : 0.0)) / in_window;
                for (int ch = 0; ch < 3; ++ch) {
                  double predicted = out[3 * kGuides + ch];
                  for (int k = 0; k < kGuides; ++k) predicted += double(out[3 * k + ch]) * f[k];
                  const double residual = predicted - double(colour.pixels[i][ch]), noise = variance->pixels[i][ch];
                  band_sum[tiles.of_pixel(x, y)] += weight * (residual * residual - noise + 2 * noise * leverage);
                }
              }
          }
        });
  });
  if (risk) {
    risk->assign(tiles.count(), 0.0);
    for (const std::vector<double>& band : band_risk)
      for (std::size_t t = 0; t < band.size(); ++t) (*risk)[t] += band[t];
  }
  return model;
}

// The two of `count` cells (of 1 / inv_size pixels each, along a row or a
// column) between whose centres pixel p lies, and the weight of the second
// (at either end, the end cell twice).
struct Between {
  int lo, hi;
  float t;
};
inline Between between_centres(int p, float inv_size, int count) {
  const float g = std::clamp((float(p) + 0.5f) * inv_size - 0.5f, 0.0f, float(count - 1));
  const int lo = std::min(int(g), count - 1);
  return {lo, std::min(lo + 1, count - 1), g - float(lo)};
}

// Filters by the windows' models of `radius`: each pixel's value is the
// mean of the models of the windows about the cells near it, interpolated
// between the cells' centres and evaluated at its guides (0 where no window
// near it has a model).
template <class Guides>
Image regress_at(const Image& colour, const Guides& guides, int radius, float eps) {
  using N = Sizes<Guides>;
  constexpr int kGuides = N::kGuides, kCoefficients = N::kCoefficients, kModel = N::kModel;
  const int w = colour.width, h = colour.height;
  const Grid grid(w, h, radius);
  const std::unique_ptr<float[]> model = fit_windows(colour, guides, grid, radius, eps);
  // The mean of the models of the windows about each cell.
  std::vector<float> mean(std::size_t(grid.width) * std::size_t(grid.height) * kModel);
  for_bands(grid.height, [&](int y0, int y1) {
    box_means(
        grid.width, grid.height, grid.cell_radius, y0, y1, [](int) { return true; }, kModel,
        [&](std::size_t cell, float* v) { std::copy_n(&model[cell * kModel], kModel, v); },
        [&](int cy, const float* means) {
          std::copy_n(means, std::size_t(grid.width) * kModel,
                      &mean[std::size_t(cy) * std::size_t(grid.width) * kModel]);
        });
  });
  const float inv_radius = 1 / float(radius), inv_step = 1 / float(grid.step);
  Image out = make_image(w, h);
  for_bands(h, [&](int y0, int y1) {
    float c[kModel], f[kGuides];
    for (int y = y0; y < y1; ++y) {
      // Between the centres of the cells about the pixel (bilinear; at one pixel a cell, the cell's own).
      const auto [cy0, cy1, ty] = between_centres(y, inv_step, grid.height);
      for (int x = 0; x < w; ++x) {
        const auto [cx0, cx1, tx] = between_centres(x, inv_step, grid.width);
        auto at = [&](int cx, int cy) {
          return &mean[(std::size_t(cy) * std::size_t(grid.width) + std::size_t(cx)) * kModel];
        };
        const float *a = at(cx0, cy0), *b = at(cx1, cy0), *d = at(cx0, cy1), *e = at(cx1, cy1);
        const float wa = (1 - tx) * (1 - ty), wb = tx * (1 - ty), wd = (1 - tx) * ty, we = tx * ty;
        for (int k = 0; k < kModel; ++k) c[k] = wa * a[k] + wb * b[k] + wd * d[k] + we * e[k];
        const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
        const float fitted = c[kCoefficients];  // the share of the windows with a model
        if (!(fitted > 0)) {
          out.pixels[i] = {};
          continue;
        }
        guides.at(i, inv_radius, f);
        Vec3f v{c[3 * kGuides], c[3 * kGuides + 1], c[3 * kGuides + 2]};
        for (int k = 0; k < kGuides; ++k) v += Vec3f{c[3 * k], c[3 * k + 1], c[3 * k + 2]} * f[k];
        v = v / fitted;
        out.pixels[i] = {std::max(0.0f, v.x), std::max(0.0f, v.y), std::max(0.0f, v.z)};  // light is never negative
      }
    }
  });
  return out;
}

// regress_at `radius`, or, when it is 0, at the radii of least risk
// estimate. Their search starts from the square root of the image's height
// (the best at 96x54 and at 1280x720 with few samples), twice as wide if
// that is better, else halved while that is better. The radius found and
// its neighbours in that ladder (about half and twice it) of kMinTiledRadius
// or more are then each taken where their risk is least, tile by tile
// (kRiskTile), blended between the tiles' centres: the open water behind a
// fish wants windows twice as wide as the fish does (at 720p and 4 spp, 54
// pixels against 27), and one radius for the image chose between them by a
// hair's difference in the sum.
template <class Guides>
Image regress(const Image& colour, const Image& variance, const Guides& guides, int radius, float eps) {
  if (radius > 0) return regress_at(colour, guides, radius, eps);
  const int w = colour.width, h = colour.height;
  std::map<int, std::vector<double>> risks;  // per tile, by radius
  auto risk_at = [&](int r) {
    std::vector<double>& tiles = risks[r];
    if (tiles.empty()) fit_windows(colour, guides, Grid(w, h, r), r, eps, &variance, &tiles);
    return std::accumulate(tiles.begin(), tiles.end(), 0.0);
  };
  const int start = std::max(2, int(std::lround(std::sqrt(double(h)))));
  std::vector<int> ladder{2 * start};  // the radii searched, widest first
  for (int r = start; r >= 2; r /= 2) ladder.push_back(r);
  std::size_t at = 1;  // the one found, in the ladder
  double least = risk_at(start);
  if (risk_at(2 * start) < least) {
    at = 0;
  } else {
    for (; at + 1 < ladder.size(); ++at) {
      const double risk = risk_at(ladder[at + 1]);
      if (!(risk < least)) break;
      least = risk;
    }
  }
  // It and its neighbours in the ladder (whose risks are known but for at
  // most one), narrowest first.
  std::vector<int> radii;
  for (std::size_t k = std::min(at + 1, ladder.size() - 1) + 1; k-- > (at > 0 ? at - 1 : 0);)
    if (k == at || ladder[k] >= kMinTiledRadius) radii.push_back(ladder[k]);
  for (int r : radii) risk_at(r);
  // Per tile, which radius has the least risk; the one found for the whole
  // image where none has less (a tile of no pixel that counts, none at all).
  const RiskTiles tiles(w, h);
  const auto found = std::size_t(std::find(radii.begin(), radii.end(), ladder[at]) - radii.begin());
  std::vector<std::size_t> best(tiles.count(), found);
  for (std::size_t t = 0; t < best.size(); ++t)
    for (std::size_t k = 0; k < radii.size(); ++k)
      if (risks[radii[k]][t] < risks[radii[best[t]]][t]) best[t] = k;
  Image out = make_image(w, h);
  for (std::size_t k = 0; k < radii.size(); ++k) {
    if (std::find(best.begin(), best.end(), k) == best.end()) continue;  // taken nowhere
    const Image part = regress_at(colour, guides, radii[k], eps);
    for_bands(h, [&](int y0, int y1) {
      for (int y = y0; y < y1; ++y) {
        // Its share: the tiles' choices, bilinear between their centres.
        const auto [ty0, ty1, fy] = between_centres(y, 1.0f / kRiskTile, tiles.y);
        for (int x = 0; x < w; ++x) {
          const auto [tx0, tx1, fx] = between_centres(x, 1.0f / kRiskTile, tiles.x);
          auto is = [&](int tx, int ty) { return best[tiles.at(tx, ty)] == k ? 1.0f : 0.0f; };
          const float share = (1 - fy) * ((1 - fx) * is(tx0, ty0) + fx * is(tx1, ty0)) +
                              fy * ((1 - fx) * is(tx0, ty1) + fx * is(tx1, ty1));
          const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
          out.pixels[i] += part.pixels[i] * share;
        }
      }
    });
  }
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
  // Each pixel's sum runs over the same offsets in the same order whatever the band.
  for_bands(beauty.height, [&](int y0, int y1) { filter_rows(planes, settings, y0, y1, out); });
  return out;
}

Image denoise(const Image& beauty, const Layers& layers, const LightSplit& split, const DenoiseSettings& settings) {
  const std::size_t n = beauty.pixels.size();
  if (split.smooth.pixels.size() != n || split.sharp_variance.pixels.size() != n ||
      split.smooth_variance.pixels.size() != n)
    throw std::invalid_argument("denoise: the light split must match the image's size");
  if (settings.smooth_radius < 0 || !(settings.smooth_eps >= 0))
    throw std::invalid_argument("denoise: the smooth light's radius and regularisation must not be negative");
  Image sharp = make_image(beauty.width, beauty.height);
  for (std::size_t i = 0; i < n; ++i) sharp.pixels[i] = beauty.pixels[i] - split.smooth.pixels[i];
  Image out = denoise(sharp, split.sharp_variance, layers, settings);
  if (settings.open_water) {
    const Image open = regress(sharp, split.sharp_variance, OpenGuides(layers, beauty.width), 0, settings.smooth_eps);
    for (std::size_t i = 0; i < n; ++i) {
      const float a = layers.alpha[i];
      out.pixels[i] = out.pixels[i] * a + open.pixels[i] * (1 - a);
    }
  }
  const Image smooth = regress(split.smooth, split.smooth_variance, SurfaceGuides(layers, beauty.width),
                               settings.smooth_radius, settings.smooth_eps);
  for (std::size_t i = 0; i < n; ++i) out.pixels[i] += smooth.pixels[i];
  return out;
}

}  // namespace finray::render
