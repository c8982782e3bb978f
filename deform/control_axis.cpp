#include "deform/control_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {
namespace {

// Number of curve samples per knot span for transporting the frame and for the
// degeneracy check. Double reflection is fourth-order accurate, so 64 is ample.
constexpr int kSamplesPerSpan = 64;

Frame orthonormal_frame(Vec3d tangent, Vec3d up_hint) {
  Frame f;
  f.e1 = normalize(tangent);
  f.e2 = normalize(up_hint - f.e1 * dot(up_hint, f.e1));
  f.e3 = cross(f.e1, f.e2);
  return f;
}

// Rolls the frame by `angle` radians about e1.
Frame roll(const Frame& f, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Frame r = f;
  r.e2 = f.e2 * c + f.e3 * s;
  r.e3 = f.e3 * c - f.e2 * s;
  return r;
}

// Sample parameters: kSamplesPerSpan per span, plus every Greville abscissa exactly.
std::vector<double> sample_parameters(const BSplineBasis& b, const std::vector<double>& greville) {
  std::vector<double> ts;
  for (std::size_t k = std::size_t(b.degree); k + 1 < b.knots.size() - std::size_t(b.degree); ++k)
    for (int i = 0; i < kSamplesPerSpan; ++i)
      ts.push_back(lerp(b.knots[k], b.knots[k + 1], double(i) / kSamplesPerSpan));
  ts.push_back(1.0);
  ts.insert(ts.end(), greville.begin(), greville.end());
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  return ts;
}

ControlAxis build(BSplineBasis basis, std::vector<Vec3d> points, const AxisOptions& options) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
      throw std::invalid_argument("control point " + std::to_string(i) + " is not finite");
  if (!options.twist.empty() && options.twist.size() != points.size())
    throw std::invalid_argument("twist has " + std::to_string(options.twist.size()) + " angles for " +
                                std::to_string(points.size()) + " control points");
  ControlAxis axis{std::move(basis), std::move(points), {}};
  const std::vector<double> greville = greville_abscissae(axis.basis);
  const std::vector<double> ts = sample_parameters(axis.basis, greville);

  // Scale for "too short": the control polygon's extent.
  double extent = 0;
  for (const Vec3d& p : axis.points) extent = std::max(extent, distance(p, axis.points.front()));
  if (!(extent > 0)) throw std::invalid_argument("degenerate control axis: all control points coincide");

  std::vector<BasisValues> n(ts.size());
  std::vector<CurvePoint> c(ts.size());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    n[i] = eval_basis(axis.basis, ts[i]);
    c[i] = eval_curve(axis.basis, n[i], axis.points);
    if (!(length(c[i].d1) > 1e-9 * extent))
      throw std::invalid_argument("degenerate control axis: the tangent vanishes at t = " + std::to_string(ts[i]) +
                                  " (coincident control points?)");
  }
  Frame f = orthonormal_frame(c[0].d1, options.up);
  if (!(length(cross(normalize(c[0].d1), normalize(options.up))) > 1e-6))
    throw std::invalid_argument("the axis' up direction is parallel to its start tangent");

  std::vector<Frame> transported(ts.size());
  transported[0] = f;
  for (std::size_t i = 1; i < ts.size(); ++i) {
    // Double reflection (Wang et al. 2008, Algorithm 1).
    const Vec3d x0 = c[i - 1].position, x1 = c[i].position;
    const Vec3d t0 = transported[i - 1].e1, t1 = normalize(c[i].d1);
    const Vec3d r0 = transported[i - 1].e2;
    const Vec3d v1 = x1 - x0;
    const double c1 = dot(v1, v1);
    Vec3d rl = r0, tl = t0;
    if (c1 > 0) {
      rl = r0 - v1 * (2 / c1 * dot(v1, r0));
      tl = t0 - v1 * (2 / c1 * dot(v1, t0));
    }
    const Vec3d v2 = t1 - tl;
    const double c2 = dot(v2, v2);
    Vec3d r1 = c2 > 0 ? rl - v2 * (2 / c2 * dot(v2, rl)) : rl;
    transported[i] = orthonormal_frame(t1, r1);
  }
  axis.sub_axes.resize(axis.points.size());
  for (std::size_t i = 0; i < greville.size(); ++i) {
    const auto at = std::lower_bound(ts.begin(), ts.end(), greville[i]) - ts.begin();
    axis.sub_axes[i] =
        options.twist.empty() ? transported[std::size_t(at)] : roll(transported[std::size_t(at)], options.twist[i]);
  }
  // The blended e2 must stay away from the tangent everywhere for eval_frame to be defined.
  for (std::size_t i = 0; i < ts.size(); ++i) {
    Vec3d b;
    for (int j = 0; j <= axis.basis.degree; ++j) b += axis.sub_axes[std::size_t(n[i].first + j)].e2 * n[i].value[0][j];
    const Vec3d e1 = normalize(c[i].d1);
    if (!(length(b - e1 * dot(b, e1)) > 1e-6))
      throw std::invalid_argument("degenerate control axis: blended sub-axes are parallel to the curve at t = " +
                                  std::to_string(ts[i]) + " (too much twist between neighbouring points?)");
  }
  return axis;
}

}  // namespace

ControlAxis make_control_axis(std::vector<Vec3d> points, const AxisOptions& options) {
  BSplineBasis basis = make_bspline_basis(int(points.size()), options.degree, options.spacing, points);
  return build(std::move(basis), std::move(points), options);
}

ControlAxis remake_control_axis(const ControlAxis& rest, std::vector<Vec3d> points, const AxisOptions& options) {
  if (points.size() != rest.points.size())
    throw std::invalid_argument("deformed axis has " + std::to_string(points.size()) + " control points, rest has " +
                                std::to_string(rest.points.size()));
  return build(rest.basis, std::move(points), options);
}

Vec3d eval_point(const ControlAxis& axis, double t) { return eval_curve(axis.basis, axis.points, t).position; }

Frame eval_frame(const ControlAxis& axis, double t) {
  const BasisValues n = eval_basis(axis.basis, t);
  Vec3d d1, b;
  for (int j = 0; j <= axis.basis.degree; ++j) {
    const std::size_t i = std::size_t(n.first + j);
    d1 += axis.points[i] * n.value[1][j];
    b += axis.sub_axes[i].e2 * n.value[0][j];
  }
  return orthonormal_frame(d1, b);
}

double axis_length(const ControlAxis& axis, double t0, double t1) {
  return arc_length(axis.basis, axis.points, t0, t1);
}

}  // namespace finray::deform
