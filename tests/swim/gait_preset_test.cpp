#include "swim/gait.h"

#include <gtest/gtest.h>

namespace finray::swim {
namespace {

// Every mode's preset: its envelope reaches the tail amplitude, cruising
// fish at Strouhal 0.2-0.4, the motion where the sources put it, and the fin
// swimmers' body recruited only above their transition speed.
TEST(GaitPreset, EveryModeHasItsPublishedShape) {
  for (int m = 0; m <= int(SwimMode::dorsoventral); ++m) {
    const GaitPreset g = gait_preset(SwimMode(m));
    EXPECT_NEAR(deform::wave_envelope(g.wave, 1), g.wave.tail_amplitude, 1e-12) << m;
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
    return deform::wave_envelope(g.wave, s) / g.wave.tail_amplitude;
  };
  EXPECT_GT(ratio(SwimMode::anguilliform, 0.0), 0.3);     // the whole body undulates
  EXPECT_LT(ratio(SwimMode::thunniform, 2.0 / 3), 0.15);  // motion in the rear third
  EXPECT_LT(ratio(SwimMode::ostraciiform, 0.9), 0.1);     // only the tail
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
  EXPECT_EQ(gait_preset(SwimMode::dorsoventral).wave.plane, deform::WavePlane::dorsoventral);
}

}  // namespace
}  // namespace finray::swim
