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

TEST(BodyWave, PresetsForEveryMode) {
  for (int m = 0; m <= int(SwimMode::dorsoventral); ++m) {
    const GaitPreset g = gait_preset(SwimMode(m));
    EXPECT_NEAR(wave_envelope(g.wave, 1), g.wave.tail_amplitude, 1e-12) << m;
    EXPECT_GT(g.wave.wavelength, 0.5) << m;
    EXPECT_GE(g.strouhal, 0.2) << m;  // cruising fish: St 0.2-0.4 (Saadat et al. 2017)
    EXPECT_LE(g.strouhal, 0.4) << m;
    // The frequency for 1 body length/s gives back the preset's Strouhal number.
    const double f = frequency_for_speed(g, 1.0);
    const double stroke = g.fin_stroke > 0 ? g.fin_stroke : 2 * g.wave.tail_amplitude;
    EXPECT_NEAR(f * stroke / 1.0, g.strouhal, 1e-12) << m;
    EXPECT_NEAR(frequency_for_speed(g, 2.0), 2 * f, 1e-12) << m;  // faster: beats faster
  }
  auto ratio = [](SwimMode m, double s) {
    const GaitPreset g = gait_preset(m);
    return wave_envelope(g.wave, s) / g.wave.tail_amplitude;
  };
  EXPECT_GT(ratio(SwimMode::anguilliform, 0.0), 0.3);   // the whole body undulates
  EXPECT_LT(ratio(SwimMode::thunniform, 2.0 / 3), 0.15);  // motion in the rear third
  EXPECT_LT(ratio(SwimMode::ostraciiform, 0.9), 0.1);   // only the tail
  // Fin swimmers: the fins alone at cruising speed, the body recruited above a transition speed.
  for (SwimMode m : {SwimMode::labriform, SwimMode::balistiform}) {
    const GaitPreset g = gait_preset(m);
    EXPECT_EQ(body_recruitment(g, 1.0), 0.0) << int(m);
    EXPECT_EQ(body_recruitment(g, g.recruit_to), 1.0) << int(m);
    const double mid = body_recruitment(g, 0.5 * (g.recruit_from + g.recruit_to));
    EXPECT_NEAR(mid, 0.5, 1e-12) << int(m);
  }
  EXPECT_GT(gait_preset(SwimMode::labriform).fins.row_deg, 0.0);
  EXPECT_GT(gait_preset(SwimMode::balistiform).fins.median_wave_deg, 0.0);
  EXPECT_EQ(body_recruitment(gait_preset(SwimMode::carangiform), 0.1), 1.0);  // body-caudal swimmers always
  EXPECT_EQ(gait_preset(SwimMode::dorsoventral).wave.plane, WavePlane::dorsoventral);
}

// A blend is linear in its waves, and a single wave is a mix of one.
TEST(BodyWave, WaveMixBlendsTwoGaits) {
  const BodyWave a = gait_preset(SwimMode::carangiform).wave, b = gait_preset(SwimMode::anguilliform).wave;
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
  const BodyWave w = gait_preset(SwimMode::carangiform).wave;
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
  BodyWave w = gait_preset(SwimMode::dorsoventral).wave;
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
