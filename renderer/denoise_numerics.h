// The denoiser's small numerics, one family a header's worth: a fast
// exp(-x) for filter weights, a window's clipped pixel count, sliding box
// means, fixed row bands for threads, and a small Cholesky solver. Each is
// tested against its definition (tests/renderer/denoise_numerics_test.cpp).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <vector>

#include "renderer/image.h"

namespace finray::render::denoising {

// Cephes' expf constants (Moshier's Cephes library, expf.c): the largest x
// whose exp(-x) is a normal float, with a margin (87 < 88.72); log2(e); ln 2
// in two parts, a high one whose product with any n here is exact and the
// rest; the polynomial for (exp(r) - 1 - r) / r^2 on |r| <= ln 2 / 2, highest
// power first; and a float's exponent bias and mantissa bits.
inline constexpr float kExpLimit = 87.0f;
inline constexpr float kLog2E = 1.44269504f;
inline constexpr float kLn2High = 0.693359375f, kLn2Low = 2.12194440e-4f;
inline constexpr float kExpPolynomial[] = {1.9875691500e-4f, 1.3981999507e-3f, 8.3334519073e-3f,
                                           4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f};
inline constexpr int kFloatBias = 127, kMantissaBits = 23;

// exp(-x), x >= 0, for a filter weight, 0 where it would underflow: Cephes'
// expf (x = n ln 2 + r, |r| <= ln 2 / 2; exp(-r) by its polynomial, 2^-n
// from the exponent's bits), within 2 ulp, without branches or calls, so
// that the filter's loops vectorise. (glibc's expf, called per weight, also
// took a slow path for each weight that underflows.)
inline float weight_of(float x) {
  // x clamped to kExpLimit as bits (a float's, x >= 0, order as integers):
  // a float select here kept GCC from vectorising the loop.
  const int bits = std::bit_cast<int>(x), most = std::bit_cast<int>(kExpLimit);
  const float xc = std::bit_cast<float>(bits < most ? bits : most);
  const float n = float(int(xc * kLog2E + 0.5f));   // x >= 0: truncation rounds
  const float r = n * kLn2High - xc - n * kLn2Low;  // -(x - n ln 2), in two parts
  float p = kExpPolynomial[0];                      // Horner
  for (std::size_t k = 1; k < std::size(kExpPolynomial); ++k) p = p * r + kExpPolynomial[k];
  const float e = p * r * r + r + 1;
  const float scale = std::bit_cast<float>((kFloatBias - int(n)) << kMantissaBits);  // 2^-n
  const int keep = -int(x < kExpLimit);                                              // all bits, or none
  return std::bit_cast<float>(std::bit_cast<int>(e * scale) & keep);
}

// The number of pixels of the window of `radius` about (x, y), clipped to the image.
inline double window_cells(int w, int h, int radius, int x, int y) {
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

}  // namespace finray::render::denoising
