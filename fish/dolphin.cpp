// A procedural common bottlenose dolphin (Tursiops truncatus), the thesis'
// example of a swimmer that bends up and down (§2.1.1, §5.2): a short beak
// and a rounded melon, a falcate dorsal fin, flippers, a keeled peduncle and
// horizontal flukes. Dark grey back, grey flanks, pale belly; smooth wet
// skin. Swim it with the dorsoventral gait.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = kDolphinPeduncle;
constexpr float kAxisLead = 0.01f;

// The beak (to 0.06), the melon rising behind it, the body, the narrowing peduncle.
float half_depth(float x) {
  const float beak = 0.012f + 0.1f * x;
  const float u = x / kPeduncle;
  const float body = 0.105f * profile(u, 0.7f, 0.9f) + 0.02f * std::pow(u, 3.0f);
  return lerp(beak, body, smoothstep(0.04f, 0.13f, x));
}
float half_width(float x) {
  const float beak = 0.012f + 0.08f * x;
  const float u = x / kPeduncle;
  const float body = 0.09f * profile(u, 0.7f, 1.0f) + 0.008f * std::pow(u, 3.0f);  // the peduncle is a thin keel
  return lerp(beak, body, smoothstep(0.04f, 0.13f, x));
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f belly = {0.62f, 0.62f, 0.64f}, flank = {0.26f, 0.28f, 0.31f}, back = {0.1f, 0.11f, 0.13f};
  Vec3f c = lerp(belly, flank, smoothstep(-0.5f, -0.1f, y_over_h + 0.15f * std::sin(x * 9)));
  return lerp(c, back, smoothstep(0.2f, 0.7f, y_over_h));
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

TailShape dolphin_flukes() {
  return {.root = kPeduncle - 0.01f,
          .span = 0.13f,
          .reach = 1 - (kPeduncle - 0.01f),
          .lead = 0.8f,
          .lead_exp = 1.3f,
          .middle = 0.035f,
          .trail_exp = 0.8f,
          .tip_span = 0.97f,
          .horizontal = true};
}

// Flippers: low on the flank, swept back and down.
PairedFinShape dolphin_flippers() {
  return {.xa = 0.2f,
          .ya = -0.035f,
          .xb = 0.235f,
          .yb = -0.05f,
          .open_deg = 35,
          .lift = -0.35f,
          .outline =
              [](float chord) {
                return std::vector<Vec2f>{{0, 0},          {0.0f, 0.05f},  {0.02f, 0.1f}, {0.04f, 0.125f},
                                          {0.045f, 0.09f}, {chord, 0.03f}, {chord, 0}};
              },
          .tip = 3};
}

float dolphin_half_depth(float x) { return half_depth(x); }

FishModel make_dolphin(const SpeciesParams& params) {
  check(params, "dolphin");
  SpeciesBuilder b(plan(), params, fish_materials(0.3f, 0.5f, 0.0f));
  // A mammal's smooth skin: no scales, no fin rays.
  b.look({.scale_rows = 0, .lateral_line = 0}, {.ray_darkness = 0, .edge_clearing = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.13f, 0.14f, 0.16f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.125f, 0.0f, 0.008f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.15f, 0.1f, 0.08f}));
  const std::uint32_t dorsal = b.part("dorsal_fin", kFin);
  b.add(make_median_fin(plan(), dorsal, 1, 0.42f, 0.56f,
                        {{0.42f, 0}, {0.47f, 0.05f}, {0.53f, 0.1f}, {0.575f, 0.115f}, {0.55f, 0.06f}, {0.56f, 0}},
                        fin_res, fin_res / 2, fin_colour));
  b.add(make_tail(b.part("flukes", kFin), dolphin_flukes(), 2 * fin_res, fin_res / 2, fin_colour));
  b.paired_fins("flipper", kFin, FinKind::pectoral, dolphin_flippers(), fin_res, fin_res / 2, fin_colour);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
