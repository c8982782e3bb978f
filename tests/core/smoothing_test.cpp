// The Whittaker smoother solves its normal equations exactly (against a
// dense elimination), keeps what has no difference of its order, and fills a
// gap in a cubic with the cubic.
#include "core/smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace finray {
namespace {

// (W + lambda D^T D) z = W y, D the differences of `order` (2 or 3), by
// Gaussian elimination on the whole matrix.
std::vector<double> dense_whittaker(const std::vector<float>& y, const std::vector<float>& w, double lambda,
                                    int order) {
  const std::size_t n = std::min<std::size_t>(y.size(), 1024);  // the tests' sizes (and GCC's allocation bound)
  const std::vector<double> d = order == 2 ? std::vector<double>{1, -2, 1} : std::vector<double>{-1, 3, -3, 1};
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0));
  for (std::size_t i = 0; i < n; ++i) a[i][i] = w[i], a[i][n] = double(w[i]) * y[i];
  for (std::size_t r = 0; r + d.size() <= n; ++r)
    for (std::size_t p = 0; p < d.size(); ++p)
      for (std::size_t q = 0; q < d.size(); ++q) a[r + p][r + q] += lambda * d[p] * d[q];
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    std::swap(a[c], a[pivot]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k <= n; ++k) a[r][k] -= f * a[c][k];
    }
  }
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = a[i][n] / a[i][i];
  return z;
}

TEST(Whittaker, SolvesItsNormalEquations) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(-50, 50), chance(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const int order = 2 + trial % 2;
    const std::size_t n = 6 + std::size_t(trial) * 4;
    std::vector<float> y(n), w(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = value(rng), w[i] = chance(rng) < 0.3f ? 0.0f : chance(rng);
    w[0] = w[1] = w[n - 1] = 1;  // three weighted points: the system is definite
    const double lambda = std::pow(10.0, trial % 6 - 1);
    const std::vector<float> z = whittaker(y, w, lambda, order);
    const std::vector<double> want = dense_whittaker(y, w, lambda, order);
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(z[i], want[i], 1e-3) << "order " << order << ", n " << n << " at " << i;
  }
}

TEST(Whittaker, KeepsAStraightLineWhateverTheWeightsAndLambda) {
  std::vector<float> y(40), w(40, 0);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 3.0f - 0.5f * float(i);
  w[3] = 1, w[30] = 0.2f;  // two points fix a line
  for (double lambda : {1e-3, 1.0, 1e4}) {
    const std::vector<float> z = whittaker(y, w, lambda);
    for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(z[i], y[i], 1e-3) << lambda;
  }
}

TEST(Whittaker, OfOrderThreeKeepsAParabola) {
  std::vector<float> y(50), w(50, 0);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 0.02f * float(i * i) - float(i) + 4;
  w[2] = 1, w[20] = 0.5f, w[45] = 2;  // three points fix a parabola
  for (double lambda : {1e-2, 10.0, 1e4}) {
    const std::vector<float> z = whittaker(y, w, lambda, 3);
    for (std::size_t i = 0; i < y.size(); ++i) EXPECT_NEAR(z[i], y[i], 2e-3 * (1 + std::abs(y[i]))) << lambda;
  }
}

TEST(Whittaker, FillsAGapInACubicWithTheCubic) {
  // Where the weights are 0 the least bending curve is a cubic; with the
  // data on both sides on one cubic and a small lambda, it is that cubic.
  std::vector<float> y(120), w(120, 1);
  auto cubic = [](double x) { return 0.002 * x * x * x / 100 - 0.3 * x * x / 10 + 2 * x; };
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = float(cubic(double(i)));
  for (std::size_t i = 40; i < 80; ++i) w[i] = 0;
  const std::vector<float> z = whittaker(y, w, 1e-4);
  for (std::size_t i = 40; i < 80; ++i) EXPECT_NEAR(z[i], y[i], 0.02 * (1 + std::abs(y[i]))) << i;
}

TEST(Whittaker, FewerThanFourValuesComeBackAsTheyAre) {
  const std::vector<float> y = {1, 5, 2};
  EXPECT_EQ(whittaker(y, {1, 0, 1}, 10), y);
}

}  // namespace
}  // namespace finray
