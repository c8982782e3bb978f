#include "deform/bspline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace finray::deform {
namespace {

std::vector<Vec3d> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3d> p;
  for (int i = 0; i < n; ++i) p.push_back({double(i) + 0.3 * u(rng), u(rng), u(rng)});
  return p;
}

struct Case {
  int degree, points;
  KnotSpacing spacing;
};
std::vector<Case> cases() {
  std::vector<Case> c;
  for (int p = 1; p <= kMaxDegree; ++p)
    for (int n : {p + 1, p + 2, p + 5})
      for (KnotSpacing s : {KnotSpacing::uniform, KnotSpacing::chord_length}) c.push_back({p, n, s});
  return c;
}

TEST(BSpline, BasisIsNonNegativePartitionOfUnity) {
  for (const Case& c : cases()) {
    const auto pts = random_points(c.points, 1);
    const BSplineBasis b = make_bspline_basis(c.points, c.degree, c.spacing, pts);
    for (int k = 0; k <= 200; ++k) {
      const BasisValues v = eval_basis(b, k / 200.0);
      double sum = 0, dsum = 0;
      for (int j = 0; j <= c.degree; ++j) {
        EXPECT_GE(v.value[0][j], -1e-15);
        sum += v.value[0][j];
        dsum += v.value[1][j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << "degree " << c.degree << " n " << c.points;
      EXPECT_NEAR(dsum, 0.0, 1e-9);
      EXPECT_GE(v.first, 0);
      EXPECT_LE(v.first + c.degree, c.points - 1);
    }
  }
}

// A2.2's values alone are A2.3's values, to rounding, wherever the two are asked.
TEST(BSpline, BasisFunctionsAloneAreTheValuesWithDerivatives) {
  for (const Case& c : cases()) {
    const BSplineBasis b = make_bspline_basis(c.points, c.degree, c.spacing, random_points(c.points, 2));
    for (int k = 0; k <= 200; ++k) {
      const BasisValues full = eval_basis(b, k / 200.0);
      const BasisFunctions alone = eval_basis_functions(b, k / 200.0);
      EXPECT_EQ(alone.first, full.first);
      for (int j = 0; j <= c.degree; ++j) EXPECT_NEAR(alone.value[j], full.value[0][j], 1e-15);
    }
  }
}

TEST(BSpline, ClampedEndsInterpolateEndPoints) {
  for (const Case& c : cases()) {
    const auto pts = random_points(c.points, 2);
    const BSplineBasis b = make_bspline_basis(c.points, c.degree, c.spacing, pts);
    EXPECT_NEAR(distance(eval_curve(b, pts, 0).position, pts.front()), 0, 1e-12);
    EXPECT_NEAR(distance(eval_curve(b, pts, 1).position, pts.back()), 0, 1e-12);
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  for (const Case& c : cases()) {
    const auto pts = random_points(c.points, 3);
    const BSplineBasis b = make_bspline_basis(c.points, c.degree, c.spacing, pts);
    const double h = 1e-6;
    for (double t : {0.013, 0.21, 0.37, 0.5 + 1e-3, 0.77, 0.96}) {
      // Skip parameters within h of a knot, where a low-degree derivative jumps.
      bool near_knot = false;
      for (double k : b.knots) near_knot |= std::abs(k - t) < 2 * h;
      if (near_knot) continue;
      const CurvePoint c0 = eval_curve(b, pts, t);
      const CurvePoint cm = eval_curve(b, pts, t - h), cp = eval_curve(b, pts, t + h);
      const Vec3d fd1 = (cp.position - cm.position) / (2 * h);
      EXPECT_NEAR(distance(fd1, c0.d1), 0, 1e-5 * (1 + length(c0.d1))) << "degree " << c.degree;
      if (c.degree >= 2) {
        const Vec3d fd2 = (cp.d1 - cm.d1) / (2 * h);
        EXPECT_NEAR(distance(fd2, c0.d2), 0, 1e-4 * (1 + length(c0.d2))) << "degree " << c.degree;
      }
    }
  }
}

TEST(BSpline, CollinearPointsAtGrevilleAbscissaeTraceLineAtConstantSpeed) {
  for (int p = 1; p <= kMaxDegree; ++p) {
    const int n = p + 3;
    const BSplineBasis b = make_bspline_basis(n, p);
    const Vec3d a{-1, 2, 0.5}, e{3, 0, 1};
    std::vector<Vec3d> pts;
    for (double g : greville_abscissae(b)) pts.push_back(lerp(a, e, g));
    for (int k = 0; k <= 50; ++k) {
      const double t = k / 50.0;
      EXPECT_NEAR(distance(eval_curve(b, pts, t).position, lerp(a, e, t)), 0, 1e-12);
    }
    EXPECT_NEAR(arc_length(b, pts), distance(a, e), 1e-10);
  }
}

TEST(BSpline, DegreeOneIsThePolyline) {
  const std::vector<Vec3d> pts = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}};
  const BSplineBasis b = make_bspline_basis(3, 1);
  EXPECT_NEAR(distance(eval_curve(b, pts, 0.5).position, pts[1]), 0, 1e-12);
  EXPECT_NEAR(distance(eval_curve(b, pts, 0.75).position, Vec3d{1, 1, 0}), 0, 1e-12);
  EXPECT_NEAR(arc_length(b, pts), 3.0, 1e-12);
}

TEST(BSpline, ArcLengthOfQuadraticBezierMatchesClosedForm) {
  // Degree 2 with 3 points is the Bezier (0,0)-(1,2)-(2,0); its length in closed form:
  // C'(t) = (2, 4 - 8t), |C'| = 2 sqrt(1 + (2 - 4t)^2); with x = 2 - 4t,
  // L = 1/2 ∫_{-2}^{2} sqrt(1 + x^2) dx = [x sqrt(1+x^2) + asinh x]/2 at 2 = sqrt(5) + asinh(2)/2.
  const std::vector<Vec3d> pts = {{0, 0, 0}, {1, 2, 0}, {2, 0, 0}};
  const BSplineBasis b = make_bspline_basis(3, 2);
  EXPECT_NEAR(arc_length(b, pts), std::sqrt(5.0) + std::asinh(2.0) / 2, 1e-9);
}

// The arc length from the start, its whole spans summed once, is arc_length
// bit for bit (the swimming axis' tail search rests on it), at knots, inside
// spans, at and past the ends; and arc_length's quadrature, on the speed
// alone, is the same sum of eval_curve's first derivatives' lengths.
TEST(BSpline, ArcLengthFromTheStartIsArcLengthBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Case& c : cases()) {
    const auto pts = random_points(c.points, unsigned(c.degree * 100 + c.points));
    const BSplineBasis b = make_bspline_basis(c.points, c.degree, c.spacing, pts);
    const ArcLengthFromStart along(b, pts);
    std::vector<double> ts = b.knots;
    for (int k = 0; k < 40; ++k) ts.push_back(u(rng));
    ts.insert(ts.end(), {-0.25, 0.0, 1.0, 1.5});
    for (double t : ts) EXPECT_EQ(along(t), arc_length(b, pts, 0, t)) << "degree " << c.degree << ", t " << t;
    EXPECT_EQ(along.total(), arc_length(b, pts));
    // The reference: the same quadrature over eval_curve's d1.
    static constexpr double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                    0.9061798459386640};
    static constexpr double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                    0.2369268850561891};
    double total = 0;
    for (std::size_t k = 0; k + 1 < b.knots.size(); ++k) {
      const double a = b.knots[k], e = b.knots[k + 1];
      if (!(e > a)) continue;
      const double h = (e - a) / 16;
      for (int piece = 0; piece < 16; ++piece)
        for (int q = 0; q < 5; ++q)
          total += 0.5 * h * w[q] * length(eval_curve(b, pts, a + (piece + 0.5) * h + 0.5 * h * x[q]).d1);
    }
    EXPECT_EQ(arc_length(b, pts), total) << "degree " << c.degree;
  }
}

TEST(BSpline, RejectsBadInput) {
  EXPECT_THROW(make_bspline_basis(5, 0), std::invalid_argument);
  EXPECT_THROW(make_bspline_basis(5, 6), std::invalid_argument);
  EXPECT_THROW(make_bspline_basis(3, 3), std::invalid_argument);
  const std::vector<Vec3d> same = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_THROW(make_bspline_basis(5, 3, KnotSpacing::chord_length, same), std::invalid_argument);
}

}  // namespace
}  // namespace finray::deform
