// fin_base (fish/photo_fin_base.h): a fin's base read from the photograph,
// on synthetic pictures whose base is known.
#include "fish/photo_fin_base.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace finray::fish {
namespace {

constexpr int kWidth = 400, kHeight = 200;

// A picture whose outline runs along row `outline(x)`, with a fringe of
// lightness 0.3 over a body of 0.6 below it (or above, `inward` -1), their
// meeting `base(x)` rows inside the outline; noise of `noise` on every pixel.
template <class Outline, class Base>
cv::Mat1f picture(Outline outline, Base base, int inward, float noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, noise);
  cv::Mat1f lum(kHeight, kWidth, 1.0f);
  for (int x = 0; x < kWidth; ++x)
    for (int y = 0; y < kHeight; ++y) {
      const float in = float(inward) * (float(y) - outline(x));  // rows inside the outline
      if (in >= 0) lum(y, x) = (in < base(x) ? 0.3f : 0.6f) + n(rng);
    }
  return lum;
}

template <class Outline>
OutlineRun run_of(Outline outline, int first, int last, int inward) {
  OutlineRun run{.first = first, .last = last, .inward = inward};
  for (int x = first; x < last; ++x) run.outline.push_back(outline(x));
  return run;
}

TEST(FinBase, FollowsAFringesBaseAlongAnOutlineOfAnySlopeOnEitherEdgeUnderNoise) {
  for (const int inward : {1, -1})
    for (const float tilt : {0.0f, 0.3f, -0.5f})
      for (const unsigned seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(::testing::Message() << "inward " << inward << " tilt " << tilt << " seed " << seed);
        // The outline a straight line of the given slope; the fringe rises from
        // nothing at x = 50 to 25 rows at x = 150 and holds (a flatfish's).
        auto outline = [&](int x) { return (inward > 0 ? 40.0f : 160.0f) + tilt * float(x - 200) * 0.2f; };
        auto base = [](int x) { return 25.0f * std::clamp(float(x - 50) / 100.0f, 0.0f, 1.0f); };
        const Gradients g = gradients_of(picture(outline, base, inward, 0.03f, seed));
        const auto found = fin_base(g, run_of(outline, 50, 390, inward), 60, 2.5f);
        ASSERT_TRUE(found);
        double worst = 0;
        for (int x = 80; x < 390; ++x)
          worst = std::max(worst, double(std::abs((*found)[std::size_t(x - 50)] - base(x))));
        EXPECT_LE(worst, 2.0);  // the base within 2 rows, from where the fringe stands off the outline
      }
}

TEST(FinBase, IsNoneWhereThePhotographShowsNoBase) {
  auto outline = [](int) { return 40.0f; };
  // No fringe at all: one lightness under the outline, and noise.
  const Gradients flat = gradients_of(picture(
      outline, [](int) { return 0.0f; }, 1, 0.03f, 7));
  EXPECT_FALSE(fin_base(flat, run_of(outline, 50, 390, 1), 60, 2.5f));
  // A base deeper than the search reaches.
  const Gradients deep = gradients_of(picture(
      outline, [](int) { return 90.0f; }, 1, 0.03f, 7));
  EXPECT_FALSE(fin_base(deep, run_of(outline, 50, 390, 1), 60, 2.5f));
  // Too short a run to tell.
  EXPECT_FALSE(fin_base(deep, run_of(outline, 50, 54, 1), 60, 2.5f));
}

}  // namespace
}  // namespace finray::fish
