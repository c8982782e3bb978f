#include "deform/control_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {
namespace {

constexpr int kSearchSamplesPerSpan = 32;

// Dense samples of the curve for the global search.
struct CurveSamples {
  std::vector<double> t;
  std::vector<Vec3d> p;
};

CurveSamples sample_curve(const ControlAxis& axis) {
  CurveSamples s;
  const auto& U = axis.basis.knots;
  for (std::size_t k = std::size_t(axis.basis.degree); k + 1 < U.size() - std::size_t(axis.basis.degree); ++k) {
    if (!(U[k + 1] > U[k])) continue;
    for (int i = 0; i < kSearchSamplesPerSpan; ++i)
      s.t.push_back(lerp(U[k], U[k + 1], double(i) / kSearchSamplesPerSpan));
  }
  s.t.push_back(1.0);
  for (double t : s.t) s.p.push_back(eval_point(axis, t));
  return s;
}

double closest_parameter(const ControlAxis& axis, const CurveSamples& s, Vec3d p) {
  std::size_t best = 0;
  double best_d2 = dot(s.p[0] - p, s.p[0] - p);
  for (std::size_t i = 1; i < s.p.size(); ++i) {
    const double d2 = dot(s.p[i] - p, s.p[i] - p);
    if (d2 < best_d2) best_d2 = d2, best = i;  // strict: the first of equal samples wins
  }
  auto g = [&](double u, double& dg) {
    const CurvePoint c = eval_curve(axis.basis, axis.points, u);
    const Vec3d r = c.position - p;
    dg = dot(c.d1, c.d1) + dot(r, c.d2);
    return dot(r, c.d1);  // half the derivative of |C(u) - p|^2
  };
  // The minimum lies on the side of the best sample where the distance falls,
  // between it and that neighbour; at a curve end it may be the end itself.
  double t = s.t[best], dg;
  const double gt = g(t, dg);
  if (gt == 0) return t;
  const bool ahead = gt < 0;
  if (ahead ? best + 1 == s.t.size() : best == 0) return t;
  double lo = ahead ? t : s.t[best - 1], hi = ahead ? s.t[best + 1] : t;
  if ((ahead ? g(hi, dg) : -g(lo, dg)) <= 0) return t;  // no sign change: keep the sample
  for (int iter = 0; iter < 60 && hi - lo > 1e-15; ++iter) {
    const double gu = g(t, dg);
    if (gu == 0) break;
    (gu < 0 ? lo : hi) = t;
    double next = dg > 0 ? t - gu / dg : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    const bool converged = std::abs(next - t) < 1e-15;
    t = next;
    if (converged) break;
  }
  return std::clamp(t, 0.0, 1.0);
}

}  // namespace

double closest_parameter(const ControlAxis& axis, Vec3d p) { return closest_parameter(axis, sample_curve(axis), p); }

}  // namespace finray::deform
