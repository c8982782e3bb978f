#include "core/smoothing.h"

#include <cstddef>

namespace finray {

std::vector<float> whittaker(const std::vector<float>& y, const std::vector<float>& w, double lambda) {
  const std::size_t n = y.size();
  if (n < 4) return y;
  // The matrix W + lambda D^T D, by its three diagonals.
  std::vector<double> d0(n), d1(n, 0), d2(n, 0), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    d0[i] = w[i] + lambda * (i == 0 || i == n - 1 ? 1 : i == 1 || i == n - 2 ? 5 : 6);
    b[i] = double(w[i]) * y[i];
  }
  for (std::size_t i = 0; i + 1 < n; ++i) d1[i] = lambda * (i == 0 || i == n - 2 ? -2 : -4);
  for (std::size_t i = 0; i + 2 < n; ++i) d2[i] = lambda;
  // LDL^T: L's sub-diagonals l1, l2 and D in place of d0.
  std::vector<double> l1(n, 0), l2(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= 1) d0[i] -= l1[i - 1] * l1[i - 1] * d0[i - 1];
    if (i >= 2) d0[i] -= l2[i - 2] * l2[i - 2] * d0[i - 2];
    if (i + 1 < n) l1[i] = (d1[i] - (i >= 1 ? l2[i - 1] * l1[i - 1] * d0[i - 1] : 0)) / d0[i];
    if (i + 2 < n) l2[i] = d2[i] / d0[i];
  }
  for (std::size_t i = 0; i < n; ++i) b[i] -= (i >= 1 ? l1[i - 1] * b[i - 1] : 0) + (i >= 2 ? l2[i - 2] * b[i - 2] : 0);
  std::vector<float> z(n);
  std::vector<double> x(n);
  for (std::size_t i = n; i-- > 0;) {
    x[i] = b[i] / d0[i] - (i + 1 < n ? l1[i] * x[i + 1] : 0) - (i + 2 < n ? l2[i] * x[i + 2] : 0);
    z[i] = float(x[i]);
  }
  return z;
}

}  // namespace finray
