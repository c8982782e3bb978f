#include "fish/photo_fin_base.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace finray::fish {
namespace {

constexpr double kBaseBlurPx = 1.0;  // the gradient's smoothing: a JPEG's blocks and the scales' texture
constexpr int kBaseStep = 2;         // rows the base may move a column: its slope against the outline's, at most
// Each row the base moves costs this share of the band's median edge: a
// base follows the outline unless an edge leads it away.
constexpr float kBaseBend = 0.25f;
// The base's mean edge against the band's median: a rim or a change of
// colour stands out several times over a fin's rays or a body's scales
// (under the procedural flounder's upper fringe: 21 and 22 times).
constexpr float kBaseContrast = 3;

// The run's outline slope at column index i (rows a column, over +-2 columns).
float slope_at(const OutlineRun& run, int i) {
  const int n = int(run.outline.size()), a = std::max(0, i - 2), b = std::min(n - 1, i + 2);
  return b > a ? (run.outline[std::size_t(b)] - run.outline[std::size_t(a)]) / float(b - a) : 0.0f;
}

}  // namespace

Gradients gradients_of(const cv::Mat1f& lightness) {
  cv::Mat1f smooth;
  cv::GaussianBlur(lightness, smooth, cv::Size(0, 0), kBaseBlurPx, kBaseBlurPx, cv::BORDER_REPLICATE);
  Gradients g;
  cv::Sobel(smooth, g.gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(smooth, g.gy, CV_32F, 0, 1, 3, 0.125);
  return g;
}

std::optional<std::vector<float>> fin_base(const Gradients& g, const OutlineRun& run, int deepest, float sliver) {
  const int n = run.last - run.first, rows = deepest + 1, rim = std::max(1, int(std::ceil(sliver)));
  if (n < 8 || deepest <= rim) return std::nullopt;
  // The edge across the outline's normal at each column and offset inward.
  cv::Mat1f across(n, rows, 0.0f);
  std::vector<float> band;
  for (int i = 0; i < n; ++i) {
    const int x = run.first + i;
    const float s = slope_at(run, i), norm = std::sqrt(1 + s * s);
    for (int o = 0; o < rows; ++o) {
      const int y = int(std::lround(run.outline[std::size_t(i)] + float(run.inward * o)));
      if (y < 0 || y >= g.gy.rows || x < 0 || x >= g.gy.cols) continue;
      across(i, o) = std::abs(g.gy(y, x) - s * g.gx(y, x)) / norm;
      if (o >= rim) band.push_back(across(i, o));
    }
  }
  if (band.empty()) return std::nullopt;
  std::nth_element(band.begin(), band.begin() + std::ptrdiff_t(band.size() / 2), band.end());
  const float median = std::max(band[band.size() / 2], 1e-6f), bend = kBaseBend * median;
  // Least cost to each (column, offset): the edges taken as negative cost
  // (none asked within the rim, where the base is the outline itself).
  constexpr float kNever = std::numeric_limits<float>::infinity();
  cv::Mat1f cost(n, rows, kNever);
  cv::Mat1i from(n, rows, 0);
  for (int o = 0; o <= rim; ++o) cost(0, o) = 0;
  for (int i = 1; i < n; ++i)
    for (int o = 0; o < rows; ++o) {
      float best = kNever;
      for (int d = -kBaseStep; d <= kBaseStep; ++d)
        if (const int p = o - d; p >= 0 && p < rows && cost(i - 1, p) + bend * float(std::abs(d)) < best)
          best = cost(i - 1, p) + bend * float(std::abs(d)), from(i, o) = p;
      cost(i, o) = best - (o >= rim ? across(i, o) : 0.0f);
    }
  int o = 0;
  for (int k = 1; k < rows; ++k)
    if (cost(n - 1, k) < cost(n - 1, o)) o = k;
  std::vector<float> offsets(static_cast<std::size_t>(n));
  for (int i = n - 1; i >= 0; --i) offsets[std::size_t(i)] = float(o), o = i > 0 ? from(i, o) : o;
  double sum = 0;
  int off_outline = 0;
  for (int i = 0; i < n; ++i)
    if (offsets[std::size_t(i)] >= float(rim)) sum += across(i, int(offsets[std::size_t(i)])), ++off_outline;
  if (2 * off_outline < n || sum / off_outline < kBaseContrast * median) return std::nullopt;
  return offsets;
}

std::optional<int> body_end(const Gradients& g, int first, int last, const std::vector<int>& top,
                            const std::vector<int>& bottom) {
  std::vector<float> across;  // the mean edge across the body's rows, column by column
  for (int x = first; x < last; ++x) {
    const int a = std::max(0, top[std::size_t(x - first)]), b = std::min(g.gx.rows - 1, bottom[std::size_t(x - first)]);
    double sum = 0;
    for (int y = a; y <= b; ++y) sum += std::abs(g.gx(y, x));
    across.push_back(b >= a ? float(sum / (b - a + 1)) : 0.0f);
  }
  if (across.size() < 3) return std::nullopt;
  const auto strongest = std::max_element(across.begin(), across.end());
  std::vector<float> sorted = across;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  if (*strongest < kBaseContrast * std::max(sorted[sorted.size() / 2], 1e-6f)) return std::nullopt;
  return first + int(strongest - across.begin());
}

}  // namespace finray::fish
