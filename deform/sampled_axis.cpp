#include "deform/sampled_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {

// Values and first derivatives of the non-zero basis functions at t_k = k / K.
struct BasisTable {
  BSplineBasis basis;
  std::vector<int> first;
  std::vector<double> value, d1;  // (K + 1) x (degree + 1)
};

namespace {

std::shared_ptr<const BasisTable> make_basis_table(const BSplineBasis& basis, int intervals) {
  auto table = std::make_shared<BasisTable>();
  table->basis = basis;
  const int width = basis.degree + 1;
  for (int k = 0; k <= intervals; ++k) {
    const BasisValues b = eval_basis(basis, double(k) / intervals);
    table->first.push_back(b.first);
    for (int j = 0; j < width; ++j) {
      table->value.push_back(b.value[0][j]);
      table->d1.push_back(b.value[1][j]);
    }
  }
  return table;
}

struct DenseSample {
  Vec3d origin, e1, e2, e3;
};

Vec3f f(Vec3d v) { return to_float(v); }

DenseSample orthonormal(Vec3d origin, Vec3d tangent, Vec3d up) {
  DenseSample s;
  s.origin = origin;
  s.e1 = normalize(tangent);
  s.e2 = normalize(up - s.e1 * dot(up, s.e1));
  s.e3 = cross(s.e1, s.e2);
  return s;
}

// The frame of eval_frame (control_axis.h) at every t_k = k / K, from the cached basis.
std::vector<DenseSample> sample_parameters(const ControlAxis& axis, const BasisTable& table) {
  if (axis.basis.knots != table.basis.knots)
    throw std::invalid_argument("the deformed axis does not share the rest axis' knots");
  const int width = table.basis.degree + 1;
  std::vector<DenseSample> out(table.first.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    Vec3d p, d, b;
    for (int j = 0; j < width; ++j) {
      const std::size_t i = std::size_t(table.first[k] + j), c = k * std::size_t(width) + std::size_t(j);
      p += axis.points[i] * table.value[c];
      d += axis.points[i] * table.d1[c];
      b += axis.sub_axes[i].e2 * table.value[c];
    }
    out[k] = orthonormal(p, d, b);
  }
  return out;
}

AxisSample to_sample(const DenseSample& s) { return {f(s.origin), f(s.e1), f(s.e2), f(s.e3)}; }

DenseSample blend(const DenseSample& a, const DenseSample& b, double t) {
  return orthonormal(lerp(a.origin, b.origin, t), lerp(a.e1, b.e1, t), lerp(a.e2, b.e2, t));
}

// Resamples dense parametric samples at arc lengths 0, step, ..., K step;
// past the curve's end the spine continues straight along the end tangent.
std::vector<AxisSample> resample_by_length(const std::vector<DenseSample>& dense, double step, double& length) {
  std::vector<double> s(dense.size(), 0.0);
  for (std::size_t k = 1; k < dense.size(); ++k) s[k] = s[k - 1] + distance(dense[k].origin, dense[k - 1].origin);
  length = s.back();
  std::vector<AxisSample> out(dense.size());
  std::size_t k = 0;
  for (std::size_t j = 0; j < out.size(); ++j) {
    const double sigma = step * double(j);
    if (sigma >= length) {
      DenseSample end = dense.back();
      end.origin += end.e1 * (sigma - length);
      out[j] = to_sample(end);
      continue;
    }
    while (k + 2 < s.size() && s[k + 1] <= sigma) ++k;
    const double seg = s[k + 1] - s[k];
    out[j] = to_sample(blend(dense[k], dense[k + 1], seg > 0 ? (sigma - s[k]) / seg : 0.0));
  }
  return out;
}

SampledAxis build(const ControlAxis& axis, Stations stations, std::shared_ptr<const BasisTable> table, double step) {
  SampledAxis out;
  out.stations = stations;
  out.basis = std::move(table);
  const std::vector<DenseSample> dense = sample_parameters(axis, *out.basis);
  const int intervals = int(dense.size()) - 1;
  if (stations == Stations::parameter) {
    out.step = 1.0 / intervals;
    out.samples.reserve(dense.size());
    for (const DenseSample& d : dense) out.samples.push_back(to_sample(d));
    for (std::size_t k = 1; k < dense.size(); ++k) out.curve_length += distance(dense[k].origin, dense[k - 1].origin);
    return out;
  }
  double length = 0;
  if (step <= 0) {  // rest axis: its own length sets the step
    for (std::size_t k = 1; k < dense.size(); ++k) length += distance(dense[k].origin, dense[k - 1].origin);
    step = length / intervals;
  }
  out.step = step;
  out.samples = resample_by_length(dense, step, out.curve_length);
  return out;
}

}  // namespace

SampledAxis sample_axis(const ControlAxis& axis, const SamplingOptions& options) {
  if (options.samples < 16)
    throw std::invalid_argument("an axis needs at least 16 samples, got " + std::to_string(options.samples));
  return build(axis, options.stations, make_basis_table(axis.basis, options.samples), 0);
}

SampledAxis sample_axis_like(const SampledAxis& rest, const ControlAxis& deformed) {
  return build(deformed, rest.stations, rest.basis, rest.step);
}

AxisSample eval_sampled(const SampledAxis& axis, double station) {
  const double x = std::clamp(station / axis.step, 0.0, double(axis.samples.size() - 1));
  const std::size_t k = std::min(std::size_t(x), axis.samples.size() - 2);
  const float t = float(x - double(k));
  const AxisSample &a = axis.samples[k], &b = axis.samples[k + 1];
  return {lerp(a.origin, b.origin, t), lerp(a.e1, b.e1, t), lerp(a.e2, b.e2, t), lerp(a.e3, b.e3, t)};
}

}  // namespace finray::deform
