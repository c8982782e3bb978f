// Clamped (open) B-spline curves of any degree on the parameter range [0, 1].
//
// The knot vector repeats 0 and 1 degree+1 times, so the curve starts at the
// first control point and ends at the last. Interior knots are uniform or
// follow the chord lengths of the control polygon. Evaluation follows Piegl &
// Tiller, "The NURBS Book" (2nd ed.), algorithms A2.1 (FindSpan) and A2.3
// (DersBasisFuns).
#pragma once

#include <span>
#include <vector>

#include "core/vecmath.h"

namespace finray::deform {

inline constexpr int kMaxDegree = 5;

enum class KnotSpacing {
  uniform,       // interior knots evenly spaced
  chord_length,  // interior knots averaged from the control polygon's chord lengths (NURBS Book eq. 9.8)
};

struct BSplineBasis {
  int degree = 3;             // 1 (polyline) .. kMaxDegree
  std::vector<double> knots;  // num_points + degree + 1 values, clamped, from 0 to 1
};

inline int num_points(const BSplineBasis& b) { return int(b.knots.size()) - b.degree - 1; }

// Throws std::invalid_argument for a degree outside 1..5 or fewer than
// degree+1 points, and for chord-length knots on a polygon with a zero-length
// edge.
BSplineBasis make_bspline_basis(int num_points, int degree, KnotSpacing spacing = KnotSpacing::uniform,
                                std::span<const Vec3d> points = {});

// The degree+1 basis functions that can be non-zero at t, and their derivatives.
struct BasisValues {
  int first = 0;                         // index of the first non-zero function
  double value[3][kMaxDegree + 1] = {};  // value[k][j]: k-th derivative of N_{first+j}(t)
};
// t is clamped to [0, 1]; derivatives up to order 2.
BasisValues eval_basis(const BSplineBasis& basis, double t);

// The same functions' values alone (A2.2, without the derivatives' work).
struct BasisFunctions {
  int first = 0;
  double value[kMaxDegree + 1] = {};
};
BasisFunctions eval_basis_functions(const BSplineBasis& basis, double t);

struct CurvePoint {
  Vec3d position;  // C(t)
  Vec3d d1;        // C'(t)
  Vec3d d2;        // C''(t)
};
CurvePoint eval_curve(const BSplineBasis& basis, std::span<const Vec3d> points, double t);
// The same from the basis at t (eval_basis), bit for bit.
CurvePoint eval_curve(const BSplineBasis& basis, const BasisValues& at, std::span<const Vec3d> points);

// The parameter "under" each control point, (t_{i+1} + ... + t_{i+p}) / p.
// Collinear control points at these parameters trace a line at constant speed.
std::vector<double> greville_abscissae(const BSplineBasis& basis);

// Arc length of the curve between parameters t0 and t1 (five-point
// Gauss-Legendre on 16 pieces of every knot span).
double arc_length(const BSplineBasis& basis, std::span<const Vec3d> points, double t0 = 0, double t1 = 1);

// arc_length(basis, points, 0, t) at many t along one curve, bit for bit:
// the knot spans wholly before t are summed once, at construction. Holds
// references to the basis and the points, which must outlive it.
class ArcLengthFromStart {
 public:
  ArcLengthFromStart(const BSplineBasis& basis, std::span<const Vec3d> points);
  double operator()(double t) const;
  double total() const { return before_.back(); }  // arc_length(basis, points)

 private:
  const BSplineBasis& basis_;
  std::span<const Vec3d> points_;
  std::vector<double> before_;  // before_[k]: the spans before knot k, whole (arc_length's running sum there)
};

}  // namespace finray::deform
