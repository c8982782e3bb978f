#include "deform/body_wave.h"

#include <gtest/gtest.h>

#include <numbers>

#include "deform/axis_fixtures.h"
#include "deform/bind.h"
#include "deform/distance.h"

namespace finray::deform {
namespace {

TEST(BodyWave, EnvelopeGrowsTowardTheTail) {
  const BodyWave w;
  EXPECT_NEAR(wave_envelope(w, 1), w.tail_amplitude, 1e-15);
  EXPECT_LT(wave_envelope(w, 0), 0.25 * w.tail_amplitude);
  for (double s = 0.3; s < 1; s += 0.05) EXPECT_LT(wave_envelope(w, s), wave_envelope(w, s + 0.05));
  BodyWave half = w;
  half.tail_amplitude = 0.05;
  EXPECT_NEAR(wave_envelope(half, 0.7), 0.5 * wave_envelope(w, 0.7), 1e-15);
}

TEST(BodyWave, WaveTravelsFromHeadToTail) {
  const BodyWave w{.tail_amplitude = 0.1, .envelope = {1, 0, 0}, .wavelength = 1.0};  // flat envelope
  // The crest sin(2π s/λ − φ) = 1 sits at s = λ (φ + π/2) / 2π: it moves tailward as φ grows.
  auto crest = [&](double phase) {
    double best_s = 0, best = -1;
    for (int k = 0; k <= 1000; ++k) {
      const double s = k / 1000.0, h = wave_offset(w, s, phase);
      if (h > best) best = h, best_s = s;
    }
    return best_s;
  };
  EXPECT_LT(crest(0.0), crest(0.5));
  EXPECT_LT(crest(0.5), crest(1.0));
}

TEST(BodyWave, TargetsMoveLaterallyOnly) {
  const ControlAxis axis = make_control_axis(testing::test_axes()[0].points);  // along x, up y: e3 = z
  const auto targets = body_wave_targets(axis, BodyWave{}, 0.9, 2.0);
  const auto s = control_point_stations(axis);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    EXPECT_NEAR(targets[i].x, axis.points[i].x, 1e-15);
    EXPECT_NEAR(targets[i].y, axis.points[i].y, 1e-15);
    EXPECT_NEAR(targets[i].z, 2.0 * wave_offset(BodyWave{}, s[i], 0.9), 1e-15);
  }
  EXPECT_NEAR(s.front(), 0, 1e-15);
  EXPECT_NEAR(s.back(), 1, 1e-12);
}

// A blend is linear in its waves, and a single wave is a mix of one.
TEST(BodyWave, WaveMixBlendsTwoGaits) {
  // The carangiform and anguilliform presets' waves (swim/gait.cpp).
  const BodyWave a = {.tail_amplitude = 0.1, .envelope = {0.02, -0.0825, 0.1625}, .wavelength = 1.0};
  const BodyWave b = {.tail_amplitude = 0.1, .shape = EnvelopeShape::exponential, .rate = 1.0, .wavelength = 0.65};
  WaveMix m;
  m.from = a, m.to = b, m.weight = 0.3, m.gain_from = 0.5, m.gain_to = 1;
  for (double s : {0.0, 0.4, 1.0}) {
    EXPECT_NEAR(wave_offset(m, s, 1.1), 0.7 * 0.5 * wave_offset(a, s, 1.1) + 0.3 * wave_offset(b, s, 1.1), 1e-15);
    EXPECT_EQ(wave_offset(WaveMix(a), s, 1.1), wave_offset(a, s, 1.1));
  }
}

// Recoil removes the offsets' mass-weighted mean and first moment: the body
// keeps its sideways momentum and its angular momentum about its middle.
TEST(BodyWave, RecoilConservesMomentum) {
  const ControlAxis axis = make_control_axis(testing::test_axes()[0].points);
  const std::vector<double> mass = {0.5, 2.0, 3.0, 1.5, 0.3};
  ASSERT_EQ(axis.points.size(), mass.size());
  const BodyWave w = {.tail_amplitude = 0.1, .envelope = {0.02, -0.0825, 0.1625}, .wavelength = 1.0};
  const std::vector<double> s = control_point_stations(axis);
  for (double phase : {0.0, 0.8, 2.5}) {
    const auto targets = body_wave_targets(axis, w, phase, 1.0, mass);
    double m = 0, ms = 0, mh = 0, msh = 0;
    for (std::size_t i = 0; i < mass.size(); ++i) {
      const double h = dot(targets[i] - axis.points[i], axis.sub_axes[i].e3);
      m += mass[i], ms += mass[i] * s[i], mh += mass[i] * h, msh += mass[i] * s[i] * h;
    }
    EXPECT_NEAR(mh, 0, 1e-12);
    EXPECT_NEAR(msh - ms / m * mh, 0, 1e-12);
  }
}

TEST(BodyWave, DorsoventralPlaneMovesAlongE2) {
  const ControlAxis axis = make_control_axis(testing::test_axes()[0].points);  // e2 = +y
  BodyWave w = {.tail_amplitude = 0.1,
                .shape = EnvelopeShape::exponential,
                .rate = 4.0,
                .wavelength = 1.5,
                .plane = WavePlane::dorsoventral};
  const auto targets = body_wave_targets(axis, w, 0.7, 1.0);
  for (std::size_t i = 0; i < targets.size(); ++i) EXPECT_NEAR(targets[i].z, axis.points[i].z, 1e-15);
  EXPECT_GT(std::abs(targets.back().y), 0.01);
}

// The thesis' claim (Figs. 3.6/3.7): with distance preservation the swimming
// body does not grow; without it, it does. (Kept edges do not keep the curve's
// arc length exactly: a bent control polygon's curve cuts its corners, so the
// preserved body comes out slightly shorter.)
TEST(BodyWave, DistancePreservationKeepsTheBodyLength) {
  const ControlAxis rest = make_control_axis(testing::test_axes()[0].points);
  const double rest_length = axis_length(rest);
  const BodyWave w{.tail_amplitude = 0.12};
  double longest_preserved = 0, shortest_preserved = 1e9, longest_free = 0;
  for (int k = 0; k < 24; ++k) {
    const double phase = 2 * std::numbers::pi * k / 24;
    const auto targets = body_wave_targets(rest, w, phase, 1.0);
    const auto kept = preserve_distances(rest.points, targets, 0);
    for (std::size_t j = 0; j + 1 < kept.size(); ++j)
      EXPECT_NEAR(distance(kept[j], kept[j + 1]) / distance(rest.points[j], rest.points[j + 1]), 1, 1e-9);
    const double preserved = axis_length(remake_control_axis(rest, kept)) / rest_length;
    longest_preserved = std::max(longest_preserved, preserved);
    shortest_preserved = std::min(shortest_preserved, preserved);
    longest_free = std::max(longest_free, axis_length(remake_control_axis(rest, targets)) / rest_length);
  }
  EXPECT_LT(longest_preserved, 1.0 + 1e-3);  // never longer than at rest
  EXPECT_GT(shortest_preserved, 0.97);       // nor much shorter
  EXPECT_GT(longest_free, 1.01);             // while the unpreserved body stretches
}

}  // namespace
}  // namespace finray::deform
