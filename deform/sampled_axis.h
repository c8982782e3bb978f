// A control axis sampled densely for fast binding and deformation.
//
// Binding and reconstruction need the curve point M and the frame Σ at each
// vertex's station. Evaluating the B-spline per vertex costs hundreds of
// flops; instead the axis is sampled once per frame at K+1 evenly spaced
// stations (K = 4096 by default) and every vertex interpolates linearly
// between its two neighbouring samples. For a spine whose radius of curvature
// is down to a fifth of its length the interpolated point is within 1e-7 of
// the length of the exact curve, most of it the samples' float rounding
// (tests/deform/sampled_axis_test.cpp measures 7e-8), far under the 1e-5 the
// deformation promises.
//
// A station is either the curve parameter t (the thesis: a vertex keeps its
// parameter) or the arc length from the start of the rest axis (a vertex
// keeps its distance along the spine, so the body cannot stretch or shrink
// along it even where the deformed curve is shorter than the rest curve; past
// the deformed curve's end the spine continues straight along the end tangent).
#pragma once

#include <memory>
#include <vector>

#include "core/vecmath.h"
#include "deform/control_axis.h"

namespace finray::deform {

enum class Stations {
  parameter,   // station = t in [0, 1] (eq. 3.1 as written)
  arc_length,  // station = arc length along the rest axis, metres
};

struct AxisSample {
  Vec3f origin;      // M at this station
  Vec3f e1, e2, e3;  // the frame Σ there
};

struct SamplingOptions {
  Stations stations = Stations::arc_length;
  int samples = 4096;  // K: intervals between samples
};

struct BasisTable;  // basis functions at the sampled parameters, shared by rest and deformed axes

struct SampledAxis {
  Stations stations = Stations::arc_length;
  double step = 0;                  // station distance between neighbouring samples
  std::vector<AxisSample> samples;  // K + 1 samples at stations 0, step, ..., K step
  double curve_length = 0;          // arc length of the whole control curve
  std::shared_ptr<const BasisTable> basis;

  double last_station() const { return step * double(samples.size() - 1); }
};

// Samples a (rest) axis at its own stations. Throws std::invalid_argument for
// fewer than 16 samples.
SampledAxis sample_axis(const ControlAxis& axis, const SamplingOptions& options = {});

// Samples a deformed axis at the stations of `rest`, so that a station bound
// on the rest axis means the same place on the deformed one. The deformed axis
// must share the rest axis' knots (remake_control_axis).
SampledAxis sample_axis_like(const SampledAxis& rest, const ControlAxis& deformed);

// Linear interpolation between the samples around `station` (clamped to the sampled range).
AxisSample eval_sampled(const SampledAxis& axis, double station);

}  // namespace finray::deform
