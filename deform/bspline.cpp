#include "deform/bspline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {

BSplineBasis make_bspline_basis(int n, int degree, KnotSpacing spacing, std::span<const Vec3d> points) {
  if (degree < 1 || degree > kMaxDegree)
    throw std::invalid_argument("B-spline degree " + std::to_string(degree) + " is outside 1.." +
                                std::to_string(kMaxDegree));
  if (n < degree + 1)
    throw std::invalid_argument("a degree-" + std::to_string(degree) + " B-spline needs at least " +
                                std::to_string(degree + 1) + " control points, got " + std::to_string(n));
  BSplineBasis b;
  b.degree = degree;
  b.knots.assign(std::size_t(n + degree + 1), 0.0);
  std::fill(b.knots.end() - degree - 1, b.knots.end(), 1.0);
  const int interior = n - degree - 1;
  if (spacing == KnotSpacing::uniform) {
    for (int j = 1; j <= interior; ++j) b.knots[std::size_t(degree + j)] = double(j) / (interior + 1);
    return b;
  }
  if (int(points.size()) != n)
    throw std::invalid_argument("chord-length knots need the " + std::to_string(n) + " control points");
  // Chord-length parameters u_k of the control points, then knots by averaging
  // (NURBS Book eq. 9.8), which keeps every basis function's support non-empty.
  std::vector<double> u(std::size_t(n), 0.0);
  for (int k = 1; k < n; ++k) {
    const double d = distance(points[std::size_t(k)], points[std::size_t(k - 1)]);
    if (!(d > 0))
      throw std::invalid_argument("chord-length knots: control points " + std::to_string(k - 1) + " and " +
                                  std::to_string(k) + " coincide");
    u[std::size_t(k)] = u[std::size_t(k - 1)] + d;
  }
  for (double& v : u) v /= u.back();
  for (int j = 1; j <= interior; ++j) {
    double sum = 0;
    for (int i = j; i < j + degree; ++i) sum += u[std::size_t(i)];
    b.knots[std::size_t(degree + j)] = sum / degree;
  }
  return b;
}

namespace {

// Knot span index s with knots[s] <= t < knots[s+1] (A2.1); t = 1 uses the last non-empty span.
int find_span(const BSplineBasis& b, double t) {
  const int n = num_points(b) - 1;
  if (t >= b.knots[std::size_t(n + 1)]) return n;
  const auto it = std::upper_bound(b.knots.begin() + b.degree, b.knots.begin() + n + 1, t);
  return int(it - b.knots.begin()) - 1;
}

// A2.3's first half: ndu holds the basis functions of degree 0..p at t (upper
// triangle, ndu[r][j] of degree j) and the knot differences (lower); returns
// the knot span.
int basis_triangle(const BSplineBasis& b, double t, double ndu[kMaxDegree + 1][kMaxDegree + 1]) {
  const int p = b.degree;
  const int s = find_span(b, t);
  const auto& U = b.knots;
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[std::size_t(s + 1 - j)];
    right[j] = U[std::size_t(s + j)] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  return s;
}

// |C'(t)|, eval_curve's d1 bit for bit (the same operations as eval_basis'
// first derivatives, in the same order), without the position's and the
// second derivative's work.
double speed(const BSplineBasis& b, std::span<const Vec3d> points, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int p = b.degree;
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  const int first = basis_triangle(b, t, ndu) - p;
  Vec3d d1;
  for (int r = 0; r <= p; ++r) {
    double d = 0.0;
    if (r >= 1) d = (1.0 / ndu[p][r - 1]) * ndu[r - 1][p - 1];
    if (r <= p - 1) d += (-1.0 / ndu[p][r]) * ndu[r][p - 1];
    d *= p;
    d1 += points[std::size_t(first + r)] * d;
  }
  return length(d1);
}

}  // namespace

BasisFunctions eval_basis_functions(const BSplineBasis& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int p = b.degree;
  const int s = find_span(b, t);
  const auto& U = b.knots;
  BasisFunctions out;
  out.first = s - p;
  double left[kMaxDegree + 1], right[kMaxDegree + 1];
  out.value[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[std::size_t(s + 1 - j)];
    right[j] = U[std::size_t(s + j)] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = out.value[r] / (right[r + 1] + left[j - r]);
      out.value[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    out.value[j] = saved;
  }
  return out;
}

BasisValues eval_basis(const BSplineBasis& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int p = b.degree;
  double ndu[kMaxDegree + 1][kMaxDegree + 1];
  const int s = basis_triangle(b, t, ndu);
  BasisValues out;
  out.first = s - p;
  for (int j = 0; j <= p; ++j) out.value[0][j] = ndu[j][p];
  const int max_order = std::min(2, p);
  double a[2][kMaxDegree + 1];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= max_order; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      out.value[k][r] = d;
      std::swap(s1, s2);
    }
  }
  for (int k = 1, f = p; k <= max_order; ++k, f *= (p - k + 1))
    for (int j = 0; j <= p; ++j) out.value[k][j] *= f;
  return out;
}

CurvePoint eval_curve(const BSplineBasis& b, std::span<const Vec3d> points, double t) {
  return eval_curve(b, eval_basis(b, t), points);
}

CurvePoint eval_curve(const BSplineBasis& b, const BasisValues& n, std::span<const Vec3d> points) {
  CurvePoint c;
  for (int j = 0; j <= b.degree; ++j) {
    const Vec3d& P = points[std::size_t(n.first + j)];
    c.position += P * n.value[0][j];
    c.d1 += P * n.value[1][j];
    c.d2 += P * n.value[2][j];
  }
  return c;
}

std::vector<double> greville_abscissae(const BSplineBasis& b) {
  std::vector<double> g(std::size_t(num_points(b)));
  for (std::size_t i = 0; i < g.size(); ++i) {
    double sum = 0;
    for (int k = 1; k <= b.degree; ++k) sum += b.knots[i + std::size_t(k)];
    g[i] = sum / b.degree;
  }
  return g;
}

namespace {

// The quadrature of |C'| over [a, c], added to `total` term by term:
// five-point Gauss-Legendre on 16 pieces. The nodes are interior, so a
// degree-1 curve's speed jump at a knot is never sampled.
void add_arc_length(const BSplineBasis& b, std::span<const Vec3d> points, double a, double c, double& total) {
  static constexpr double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                  0.9061798459386640};
  static constexpr double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                  0.2369268850561891};
  constexpr int kPieces = 16;
  const double h = (c - a) / kPieces;
  for (int piece = 0; piece < kPieces; ++piece) {
    const double mid = a + (piece + 0.5) * h;
    for (int q = 0; q < 5; ++q) total += 0.5 * h * w[q] * speed(b, points, mid + 0.5 * h * x[q]);
  }
}

}  // namespace

double arc_length(const BSplineBasis& b, std::span<const Vec3d> points, double t0, double t1) {
  double total = 0;
  for (std::size_t k = 0; k + 1 < b.knots.size(); ++k) {
    const double a = std::max(t0, b.knots[k]), c = std::min(t1, b.knots[k + 1]);
    if (c > a) add_arc_length(b, points, a, c, total);
  }
  return total;
}

ArcLengthFromStart::ArcLengthFromStart(const BSplineBasis& basis, std::span<const Vec3d> points)
    : basis_(basis), points_(points), before_(basis.knots.size(), 0.0) {
  double total = 0;
  for (std::size_t k = 0; k + 1 < basis.knots.size(); ++k) {
    const double a = std::max(0.0, basis.knots[k]), c = basis.knots[k + 1];
    if (c > a) add_arc_length(basis, points, a, c, total);
    before_[k + 1] = total;
  }
}

double ArcLengthFromStart::operator()(double t) const {
  // The first span that ends after t: those before it are whole, those after it empty.
  const auto& U = basis_.knots;
  const std::size_t k = std::size_t(std::upper_bound(U.begin() + 1, U.end(), t) - U.begin()) - 1;
  if (k + 1 >= U.size()) return before_.back();
  double total = before_[k];
  const double a = std::max(0.0, U[k]), c = t;
  if (c > a) add_arc_length(basis_, points_, a, c, total);
  return total;
}

}  // namespace finray::deform
