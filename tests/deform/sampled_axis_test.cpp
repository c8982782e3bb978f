#include "deform/sampled_axis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "deform/axis_fixtures.h"
#include "deform/bspline.h"
#include "deform/control_axis.h"

namespace finray::deform {
namespace {

// The sampled spine against the exact curve between the samples: for the
// fixtures' axes (the s-curve's tightest radius of curvature is 0.23 of its
// length), the interpolated point is within 1e-7 of the axis' length of the
// curve's point, as sampled_axis.h promises (measured: 7e-8, mostly the
// samples' float rounding, the same on the straight axis).
TEST(SampledAxis, InterpolationBetweenSamplesStaysOnTheCurve) {
  for (const auto& a : testing::test_axes()) {
    const ControlAxis exact = make_control_axis(a.points);
    const SampledAxis sampled = sample_axis(exact, {.stations = Stations::parameter});
    const double spine = axis_length(exact);
    double worst = 0, tightest = 1e300;
    for (int k = 0; k < 20000; ++k) {
      const double t = (k + 0.37) / 20000;  // between samples, never on one
      const CurvePoint c = eval_curve(exact.basis, exact.points, t);
      const double speed = length(c.d1);
      tightest = std::min(tightest, speed * speed * speed / std::max(length(cross(c.d1, c.d2)), 1e-300));
      worst = std::max(worst, distance(to_double(eval_sampled(sampled, t).origin), c.position));
    }
    std::printf("%s: radius of curvature >= %.3g L, sampled spine within %.2g L of the curve\n", a.name.c_str(),
                tightest / spine, worst / spine);
    EXPECT_LT(worst, 1e-7 * spine) << a.name;
  }
}

}  // namespace
}  // namespace finray::deform
