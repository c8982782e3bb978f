// Local linear regression of the smooth light (denoise_regression.h).
#include "renderer/denoise_regression.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <vector>

#include "renderer/denoise_numerics.h"

namespace finray::render::denoising {
namespace {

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

// The model of one window from its pixels' statistics `m` (their sums, and
// last their weight): its least-squares fit, a slope per guide and an
// offset per channel, into `out`, then 1 (0, and no model, where no pixel
// counts). The statistics' means go to `mean`; the guides' covariance's
// factor is returned for the pixels' leverage on the fit.
template <class Guides>
std::optional<Cholesky<Sizes<Guides>::kGuides>> fit_window(const float* m, float eps, double* mean, float* out) {
  using N = Sizes<Guides>;
  constexpr int kGuides = N::kGuides, kStats = N::kStats, kPairs = N::kPairs, kCoefficients = N::kCoefficients;
  // The weight per cell, as the stats: their ratio is the mean over the window's pixels.
  const double pixels = m[kStats];
  out[kCoefficients] = pixels > 0 ? 1.0f : 0.0f;
  if (!(pixels > 0)) {
    std::fill_n(out, kCoefficients, 0.0f);
    return std::nullopt;
  }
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
  return fit;
}

// What estimating the risk of a radius reads.
template <class Guides>
struct RiskInputs {
  const Image& colour;
  const Image& variance;
  const Guides& guides;
  const Grid& grid;
  const RiskTiles& tiles;
  float inv_radius;
};

// Adds to `band_sum`, per tile, Stein's unbiased risk estimate of the model
// `out` of the window about cell (cx, cy) (its statistics' means `mean`,
// its weight `pixels`, its covariance's factor `fit`) at the cell's pixels
// on the rows [first, last) the risk is estimated on: the residual, less
// the noise, plus twice the noise times the pixel's leverage on the fit.
template <class Guides>
void add_window_risk(const RiskInputs<Guides>& in, int cx, int cy, int first, int last, double pixels,
                     const double* mean, const Cholesky<Sizes<Guides>::kGuides>& fit, const float* out,
                     std::vector<double>& band_sum) {
  constexpr int kGuides = Sizes<Guides>::kGuides;
  const Grid& grid = in.grid;
  const int w = in.colour.width;
  const double in_window = pixels * window_cells(grid.width, grid.height, grid.cell_radius, cx, cy);
  for (int y = first; y < last; y += kRiskRowStep)
    for (int x = cx * grid.step; x < std::min(w, (cx + 1) * grid.step); ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const double weight = in.guides.weight(i);
      if (!(weight > 0)) continue;
      float f[kGuides];
      double d[kGuides];
      in.guides.at(i, in.inv_radius, f);
      for (int k = 0; k < kGuides; ++k) d[k] = double(f[k]) - mean[k];
      const double leverage = weight * (1 + (fit.ok() ? fit.quadratic(d) : 0.0)) / in_window;
      for (int ch = 0; ch < 3; ++ch) {
        double predicted = out[3 * kGuides + ch];
        for (int k = 0; k < kGuides; ++k) predicted += double(out[3 * k + ch]) * f[k];
        const double residual = predicted - double(in.colour.pixels[i][ch]), noise = in.variance.pixels[i][ch];
        band_sum[in.tiles.of_pixel(x, y)] += weight * (residual * residual - noise + 2 * noise * leverage);
      }
    }
}

// Fits the model of the window about each cell of the grid: the weighted
// least-squares fit to its pixels, each counting by guides.weight. With
// `variance` (the colour's, per pixel), writes to `risk` instead Stein's
// unbiased risk estimate (SURE; Stein 1981, as Li, Wu & Chuang 2012 choose
// a filter's scale by it) of the squared error of the model of each pixel's
// cell's window at the pixel, summed over the pixels of every
// kRiskRowStep-th row and the channels, each by its weight, per tile of
// kRiskTile pixels (row-major; add_window_risk).
template <class Guides>
std::unique_ptr<float[]> fit_windows(const Image& colour, const Guides& guides, const Grid& grid, int radius, float eps,
                                     const Image* variance = nullptr, std::vector<double>* risk = nullptr) {
  using N = Sizes<Guides>;
  constexpr std::size_t kStride = N::kStats + 1;
  const int h = colour.height;
  const float inv_radius = 1 / float(radius);
  // Kept when no risk is asked for; every entry is written, so none is zeroed first.
  const std::size_t cells = std::size_t(grid.width) * std::size_t(grid.height);
  std::unique_ptr<float[]> model = risk ? nullptr : std::make_unique_for_overwrite<float[]>(cells * N::kModel);
  const RiskTiles tiles(colour.width, h);
  const std::optional<RiskInputs<Guides>> inputs =
      risk ? std::optional<RiskInputs<Guides>>({colour, *variance, guides, grid, tiles, inv_radius}) : std::nullopt;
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
            double mean[N::kStats];
            const auto fit = fit_window<Guides>(m, eps, mean, out);
            if (!fit || !risk) continue;
            int first, last;
            risk_rows(cy, first, last);
            add_window_risk(*inputs, cx, cy, first, last, m[N::kStats], mean, *fit, out, band_sum);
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

Image regress_on_surfaces(const Image& smooth, const Image& variance, const Layers& layers, int radius, float eps) {
  return regress(smooth, variance, SurfaceGuides(layers, smooth.width), radius, eps);
}

Image regress_open_water(const Image& sharp, const Image& variance, const Layers& layers, float eps) {
  return regress(sharp, variance, OpenGuides(layers, sharp.width), 0, eps);
}

}  // namespace finray::render::denoising
