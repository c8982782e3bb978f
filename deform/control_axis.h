// A control axis (docs/method.md §2, after Yamanoue 1998): a B-spline control curve
// plus a sub-axis (local frame) stored at every control point.
//
// Sub-axes are laid without twist: a rotation-minimizing frame is carried along
// the curve by the double-reflection method (Wang, Jüttler, Zheng & Liu, ACM
// TOG 27(1), 2008) from a start frame whose e2 is the reference "up" direction
// made perpendicular to the tangent at t = 0, and read off at each control
// point's Greville abscissa. An optional per-point twist then rolls each
// sub-axis about its tangent.
//
// The frame at any t (eval_frame) blends the sub-axes' e2 with the curve's own
// basis functions, removes the part along the tangent and normalises:
//   e1 = C'(t) / |C'(t)|,  b = sum_i N_i(t) e2_i,  e2 = (b - (b·e1) e1) / |...|,  e3 = e1 × e2.
// N_i and C' are continuous in t, so the frame is too, wherever b is not
// parallel to the tangent; make_control_axis checks that along the whole curve.
#pragma once

#include <span>
#include <vector>

#include "core/vecmath.h"
#include "deform/bspline.h"

namespace finray::deform {

struct ControlAxis {
  BSplineBasis basis;           // knots and degree of the control curve
  std::vector<Vec3d> points;    // control points P_0 .. P_{n-1}
  std::vector<Frame> sub_axes;  // one frame per control point
};

struct AxisOptions {
  int degree = 3;  // B-spline degree
  KnotSpacing spacing = KnotSpacing::uniform;
  Vec3d up = {0, 1, 0};       // reference direction for e2 at the start
  std::vector<double> twist;  // radians about e1, per control point; empty = none
};

// Throws std::invalid_argument for a degenerate axis: fewer points than the
// degree needs, a non-finite point, a curve of zero length or with a
// vanishing tangent, an `up` along the start tangent.
ControlAxis make_control_axis(std::vector<Vec3d> points, const AxisOptions& options = {});

// The same curve basis and twist with new control points (the deformed axis):
// sub-axes are transported along the new curve from the same `up`.
ControlAxis remake_control_axis(const ControlAxis& rest, std::vector<Vec3d> points, const AxisOptions& options = {});

// Point on the control curve, M(t).
Vec3d eval_point(const ControlAxis& axis, double t);
// Frame Σ(M(t); e1, e2, e3) at t, as described above.
Frame eval_frame(const ControlAxis& axis, double t);

// Globally closest point of the curve to p, exactly: a dense search over
// samples, then safeguarded Newton on (C(t) - p)·C'(t) = 0 inside the bracket
// around the best sample. Ties go to the smaller t. (Binding many vertices
// uses the faster sampled search of bind.h; this is its reference.)
double closest_parameter(const ControlAxis& axis, Vec3d p);

// Arc length of the control curve between t0 and t1.
double axis_length(const ControlAxis& axis, double t0 = 0, double t1 = 1);

}  // namespace finray::deform
