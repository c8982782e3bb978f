// The procedural skin and fin patterns (fish/skin.h): what they paint where.
#include "fish/skin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fish/species.h"

namespace finray::fish {
namespace {

// A plain body plan: an ellipse of half-depth 0.1 in the middle, thinning to
// the ends; the pattern only reads its depth.
BodyPlan test_plan() {
  BodyPlan p;
  p.peduncle = 0.9f;
  p.half_depth = [](float x) { return 0.02f + 0.1f * profile(x / 0.9f, 0.8f, 1.2f); };
  p.half_width = [](float x) { return 0.05f * profile(x / 0.9f, 0.8f, 1.2f); };
  p.color = [](float, float) { return Vec3f{1, 1, 1}; };
  return p;
}
Vec2f side_uv(const BodyPlan& p, float x, float s) { return {x, 0.5f - s * p.half_depth(x)}; }

// Scale margins met along a row of the flank at y = 0, between x0 and x1.
int margins_crossed(const SurfacePattern& pattern, const BodyPlan& plan, float x0, float x1) {
  int crossings = 0;
  bool in_margin = false;
  for (int k = 0; k <= 4000; ++k) {
    const float x = x0 + (x1 - x0) * float(k) / 4000;
    const bool m = pattern.at(side_uv(plan, x, 0.1f), 1e-6f, {}, 0).color.x < 0.9f;
    crossings += m && !in_margin;
    in_margin = m;
  }
  return crossings;
}

// The scales follow the body's depth: a stretch as long near the peduncle,
// where the body is thin, crosses more of them than in the deep middle.
TEST(SkinPattern, ScalesShrinkWhereTheBodyIsThin) {
  const BodyPlan plan = test_plan();
  const auto pattern = make_skin_pattern(plan, {.scale_rows = 20, .scale_margin = 0.5f, .lateral_line = 0});
  const int middle = margins_crossed(*pattern, plan, 0.40f, 0.50f),
            tail = margins_crossed(*pattern, plan, 0.78f, 0.88f);
  EXPECT_GT(middle, 3);
  EXPECT_GT(tail, middle * 3 / 2) << middle << " in the middle, " << tail << " by the tail";
  // None in front of the gill cover.
  EXPECT_EQ(margins_crossed(*pattern, plan, 0.0f, 0.15f), 0);
}

// Seen from afar (a footprint wider than a scale), the pattern is the mean
// of what it paints up close: no aliasing, and no change of brightness or
// colour of the film from near to far.
TEST(SkinPattern, AWideFootprintSeesTheMeanOfTheDetail) {
  const BodyPlan plan = test_plan();
  const auto pattern = make_skin_pattern(plan, {.scale_rows = 24, .silver = 1, .lateral_line = 0});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  double colour = 0, film = 0, slope = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const PatternSample p = pattern->at(side_uv(plan, 0.45f + 0.05f * u(rng), 0.6f * u(rng) - 0.3f), 1e-6f, {}, 0);
    colour += p.color.x / n, film += p.film / n, slope += std::hypot(p.slope.x, p.slope.y) / n;
  }
  const PatternSample far = pattern->at(side_uv(plan, 0.475f, 0), 0.05f, {}, 0);
  EXPECT_NEAR(far.color.x, colour, 0.03);
  EXPECT_NEAR(far.film, film, 0.05);
  EXPECT_GT(slope, 0.05);        // up close the scales tilt the normal...
  EXPECT_EQ(far.slope.x, 0.0f);  // ...from afar they do not
  EXPECT_EQ(far.slope.y, 0.0f);
}

// Silvering covers the belly and the flank and fades out toward the back.
TEST(SkinPattern, SilveringIsOnTheFlankAndBellyNotTheBack) {
  const BodyPlan plan = test_plan();
  const auto pattern = make_skin_pattern(plan, {.scale_rows = 0, .silver = 1, .silver_top = 0.2f});
  EXPECT_EQ(pattern->at(side_uv(plan, 0.5f, -0.8f), 0, {}, 0).metallic, 1.0f);
  EXPECT_EQ(pattern->at(side_uv(plan, 0.5f, 0.1f), 0, {}, 0).metallic, 1.0f);
  EXPECT_EQ(pattern->at(side_uv(plan, 0.5f, 0.9f), 0, {}, 0).metallic, 0.0f);
  EXPECT_EQ(pattern->at(side_uv(plan, 0.5f, 0.9f), 0, {}, 0).iridescence, 0.0f);
}

// Plates abut and are flat: dark seams between them cover a small share of
// the flank, and away from the seams nothing tilts the normal (scales, which
// overlap, slope everywhere).
TEST(SkinPattern, PlatesAreFlatWithDarkSeams) {
  const BodyPlan plan = test_plan();
  for (bool plates : {true, false}) {
    const auto pattern = make_skin_pattern(
        plan, {.scale_rows = 10, .scale_aspect = 1.15f, .scale_margin = 0.5f, .plates = plates, .lateral_line = 0});
    int seam = 0, flat = 0;
    const int n = 200;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const PatternSample p =
            pattern->at(side_uv(plan, 0.4f + 0.2f * float(a) / n, -0.5f + float(b) / n), 1e-7f, {}, 0);
        seam += p.color.x < 0.9f;
        flat += p.slope.x == 0 && p.slope.y == 0;
      }
    if (plates) {
      EXPECT_GT(seam, n * n / 20);
      EXPECT_LT(seam, n * n / 3);
      EXPECT_GT(flat, n * n / 2);
    } else {
      EXPECT_LT(flat, n * n / 100);
    }
  }
}

// Fin rays: darker and opaque lines every ray_spacing along the root; the
// membrane passes more light toward the edge.
TEST(FinPattern, RaysAlongTheRootAndAMembraneThinningToTheEdge) {
  const auto pattern = make_fin_pattern({.ray_spacing = 0.01f, .ray_darkness = 0.4f, .edge_clearing = 0.6f});
  int rays = 0;
  bool on = false;
  for (int k = 0; k <= 1000; ++k) {
    const PatternSample p = pattern->at({}, 0, {0.1f * float(k) / 1000 + 0.005f, 0.1f}, 1e-6f);
    const bool r = p.color.x < 0.8f;
    rays += r && !on;
    on = r;
  }
  EXPECT_EQ(rays, 10);  // 0.1 body lengths of root
  // A quarter of the way between rays: between the branches too, near the edge.
  const PatternSample root = pattern->at({}, 0, {0.0025f, 0.0f}, 1e-6f),
                      edge = pattern->at({}, 0, {0.0025f, 1.0f}, 1e-6f);
  EXPECT_GT(edge.transmission, 1.4f * root.transmission);
  EXPECT_LT(pattern->at({}, 0, {0.01f, 0.0f}, 1e-6f).transmission, 0.5f * root.transmission);  // on a ray
}

// Every procedural species paints its skin and its fins, and each material's
// pattern answers everywhere with finite values.
TEST(SkinPattern, EverySpeciesPaintsItsSkinAndFins) {
  for (const Species& sp : species()) {
    const FishModel f = sp.make({1.0f, 48, 16});
    ASSERT_GE(f.materials.size(), 4u) << sp.name();
    EXPECT_TRUE(f.materials[kSkin].pattern) << sp.name();
    EXPECT_TRUE(f.materials[kFin].pattern) << sp.name();
    EXPECT_GT(f.materials[kCornea].refraction_ior, 1.0f) << sp.name();
    EXPECT_EQ(f.mesh.uvs2.size(), f.mesh.positions.size()) << sp.name();
    for (float x = -0.1f; x < 1.1f; x += 0.01f)
      for (float v = 0.2f; v < 0.8f; v += 0.01f)
        for (const auto* m : {&f.materials[kSkin], &f.materials[kFin]}) {
          const PatternSample p = m->pattern->at({x, v}, 0.001f, {x, v}, 0.001f);
          ASSERT_TRUE(isfinite(p.color) && std::isfinite(p.slope.x) && std::isfinite(p.slope.y) &&
                      std::isfinite(p.film) && std::isfinite(p.transmission))
              << sp.name() << " at " << x << ", " << v;
        }
  }
}

}  // namespace
}  // namespace finray::fish
