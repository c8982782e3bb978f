#include "core/smoothing.h"

#include <algorithm>
#include <cstddef>

namespace finray {

std::vector<float> whittaker(const std::vector<float>& y, const std::vector<float>& w, double lambda, int order) {
  const std::size_t n = y.size(), p = std::size_t(order);
  if (order < 1 || n < 2 * p) return y;
  // The difference's coefficients: (-1)^(p-k) binomial(p, k).
  std::vector<double> c(p + 1, 0);
  c[0] = 1;
  for (std::size_t k = 0; k < p; ++k)
    for (std::size_t j = k + 2; j-- > 0;) c[j] = (j > 0 ? c[j - 1] : 0) - c[j];
  // W + lambda D^T D by its lower band: a[i * (p + 1) + k] is row i, column i - k.
  std::vector<double> a(n * (p + 1), 0), b(n);
  auto at = [&](std::size_t i, std::size_t k) -> double& { return a[i * (p + 1) + k]; };
  for (std::size_t i = 0; i < n; ++i) at(i, 0) = w[i], b[i] = double(w[i]) * y[i];
  for (std::size_t r = 0; r + p < n; ++r)  // row r of D covers columns r .. r + p
    for (std::size_t s = 0; s <= p; ++s)
      for (std::size_t t = 0; t <= s; ++t) at(r + s, s - t) += lambda * c[s] * c[t];
  // LDL^T in place: the band below the diagonal holds L, the diagonal D.
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t k = 1; k <= std::min(p, j); ++k) at(j, 0) -= at(j, k) * at(j, k) * at(j - k, 0);
    for (std::size_t i = j + 1; i <= std::min(n - 1, j + p); ++i) {
      double v = at(i, i - j);
      for (std::size_t k = i - std::min(p, i); k < j; ++k) v -= at(i, i - k) * at(j, j - k) * at(k, 0);
      at(i, i - j) = v / at(j, 0);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 1; k <= std::min(p, i); ++k) b[i] -= at(i, k) * b[i - k];
  for (std::size_t i = 0; i < n; ++i) b[i] /= at(i, 0);
  for (std::size_t i = n; i-- > 0;)
    for (std::size_t k = 1; k <= p && i + k < n; ++k) b[i] -= at(i + k, k) * b[i + k];
  return std::vector<float>(b.begin(), b.end());
}

}  // namespace finray
