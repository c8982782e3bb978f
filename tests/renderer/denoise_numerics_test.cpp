// The denoiser's small numerics against their definitions: the fast
// exp(-x) within its 2 ulp, the box means against windows summed pixel by
// pixel, the bands, and the Cholesky solver against systems with known
// answers.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <random>

#include "renderer/denoise_numerics.h"

namespace finray::render::denoising {
namespace {

// Units in the last place between a and b (floats of one sign).
std::int64_t ulps(float a, float b) {
  return std::abs(std::int64_t(std::bit_cast<std::int32_t>(a)) - std::int64_t(std::bit_cast<std::int32_t>(b)));
}

TEST(DenoiseNumerics, TheWeightIsExpOfMinusXWithinTwoUlp) {
  std::int64_t worst = 0;
  float at = 0;
  // Every 1/4096 from 0 to 87, and the float steps about a few values.
  for (int i = 0; i < 87 * 4096; ++i) {
    const float x = float(i) / 4096;
    const float exact = float(std::exp(-double(x)));
    if (exact < std::numeric_limits<float>::min())
      continue;  // below the normal floats, where the weight is 0 or denormal
    const std::int64_t d = ulps(weight_of(x), exact);
    if (d > worst) worst = d, at = x;
  }
  EXPECT_LE(worst, 2) << "at x = " << at;
  EXPECT_EQ(weight_of(0), 1.0f);
  for (float x = 1.0f; x < 1.01f; x = std::nextafter(x, 2.0f))
    ASSERT_LE(ulps(weight_of(x), float(std::exp(-double(x)))), 2) << x;
}

TEST(DenoiseNumerics, TheWeightIsZeroWhereItWouldUnderflowAndNeverMore) {
  for (const float x : {87.0f, 87.5f, 100.0f, 1e6f, std::numeric_limits<float>::max()})
    EXPECT_EQ(weight_of(x), 0.0f) << x;
  float last = 1;
  for (int i = 0; i < 87 * 64; ++i) {  // falls as x grows
    const float w = weight_of(float(i) / 64);
    EXPECT_LE(w, last) << float(i) / 64;
    last = w;
  }
}

TEST(DenoiseNumerics, AWindowsCellsAreItsPixelsInTheImage) {
  for (const auto [w, h, r] : {std::array{7, 5, 2}, std::array{3, 9, 4}, std::array{1, 1, 3}, std::array{12, 12, 0}})
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int n = 0;
        for (int v = y - r; v <= y + r; ++v)
          for (int u = x - r; u <= x + r; ++u) n += u >= 0 && v >= 0 && u < w && v < h;
        EXPECT_EQ(window_cells(w, h, r, x, y), double(n)) << w << "x" << h << " r " << r << " at " << x << "," << y;
      }
}

// Two values a pixel, random; the box means of the rows asked for (every
// third) against each window summed pixel by pixel, from bands of rows.
TEST(DenoiseNumerics, BoxMeansAreTheMeansOfTheClippedWindows) {
  constexpr int w = 23, h = 17, count = 2;
  std::mt19937 random(5);
  std::uniform_real_distribution<float> value(-1, 1);
  std::vector<float> data(std::size_t(w * h * count));
  for (float& v : data) v = value(random);
  for (const int radius : {0, 1, 3, 30}) {
    std::vector<std::vector<float>> got(h);
    for (const auto [y0, y1] : {std::array{0, 7}, std::array{7, 17}})
      box_means(
          w, h, radius, y0, y1, [](int y) { return y % 3 == 0; }, count,
          [&](std::size_t i, float* v) { v[0] = data[i * count], v[1] = data[i * count + 1]; },
          [&](int y, const float* means) { got[std::size_t(y)].assign(means, means + w * count); });
    for (int y = 0; y < h; ++y) {
      if (y % 3 != 0) {
        EXPECT_TRUE(got[std::size_t(y)].empty()) << "row " << y << " was not asked for";
        continue;
      }
      ASSERT_EQ(got[std::size_t(y)].size(), std::size_t(w * count));
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < count; ++k) {
          double sum = 0, n = 0;
          for (int v = std::max(0, y - radius); v <= std::min(h - 1, y + radius); ++v)
            for (int u = std::max(0, x - radius); u <= std::min(w - 1, x + radius); ++u)
              sum += data[std::size_t((v * w + u) * count + k)], n += 1;
          EXPECT_NEAR(got[std::size_t(y)][std::size_t(x * count + k)], sum / n, 1e-6)
              << "radius " << radius << " at " << x << "," << y;
        }
    }
  }
}

TEST(DenoiseNumerics, BandsCoverEveryRowOnceWhateverTheThreadCount) {
  for (const int threads : {1, 2})
    for (const int height : {1, kBand - 1, kBand, 3 * kBand + 5}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      std::vector<std::atomic<int>> seen(static_cast<std::size_t>(height));
      std::mutex m;
      std::vector<std::array<int, 2>> bands;
      for_bands(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) ++seen[std::size_t(y)];
        const std::lock_guard<std::mutex> lock(m);
        bands.push_back({y0, y1});
      });
      for (int y = 0; y < height; ++y) EXPECT_EQ(seen[std::size_t(y)].load(), 1) << height << " rows, row " << y;
      for (const auto [y0, y1] : bands) {
        EXPECT_EQ(y0 % kBand, 0);
        EXPECT_TRUE(y1 - y0 == kBand || y1 == height);
      }
    }
}

// S = A A^T + I for a random A: its solve returns the x that made b = (S + eps I) x,
// and its quadratic form d^T (S + eps I)^-1 d that of the same solve.
TEST(DenoiseNumerics, CholeskySolvesWhatItFactored) {
  constexpr int n = 6;
  std::mt19937 random(9);
  std::uniform_real_distribution<double> value(-1, 1);
  double A[n][n], S[n][n], x[n][3], b[n][3], got[n][3];
  for (auto& row : A)
    for (double& a : row) a = value(random);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      S[i][j] = i == j ? 1.0 : 0.0;
      for (int k = 0; k < n; ++k) S[i][j] += A[i][k] * A[j][k];
    }
  for (auto& row : x)
    for (double& v : row) v = value(random);
  const double eps = 0.25;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      b[i][c] = eps * x[i][c];
      for (int j = 0; j < n; ++j) b[i][c] += S[i][j] * x[j][c];
    }
  const Cholesky<n> chol(S, eps);
  ASSERT_TRUE(chol.ok());
  chol.solve(b, got);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[i][c], x[i][c], 1e-10);
  // d = (S + eps I) x's first column: d^T (S + eps I)^-1 d = d . x.
  double d[n], dx = 0;
  for (int i = 0; i < n; ++i) d[i] = b[i][0], dx += b[i][0] * x[i][0];
  EXPECT_NEAR(chol.quadratic(d), dx, 1e-9 * std::abs(dx));
}

TEST(DenoiseNumerics, CholeskySaysWhenItCannotFactor) {
  const double singular[2][2] = {{1, 1}, {1, 1}}, indefinite[2][2] = {{1, 2}, {2, 1}};
  EXPECT_FALSE(Cholesky<2>(singular, 0).ok());
  EXPECT_TRUE(Cholesky<2>(singular, 1e-6).ok());  // regularised, it factors
  EXPECT_FALSE(Cholesky<2>(indefinite, 0.5).ok());
}

}  // namespace
}  // namespace finray::render::denoising
