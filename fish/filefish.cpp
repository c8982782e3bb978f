// A procedural thread-sail filefish (Stephanolepis cirrhifer, "kawahagi"),
// for balistiform swimming, where waves along the long soft dorsal and anal
// fins drive the fish: a deep, strongly compressed, rhombic body, a single
// stout spine above the eye, a small fan of a tail and small pectorals.
// Grey-brown with darker mottled bands.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.84f;
constexpr float kAxisLead = 0.015f;

// Rhombic: depth rising nearly straight to its peak at 0.42, falling straight to the peduncle.
float half_depth(float x) {
  const float rise = smoothstep(0.0f, 0.42f, x), fall = 1 - smoothstep(0.42f, 0.86f, x);
  return 0.2f * std::pow(rise, 0.8f) * (0.25f + 0.75f * fall) * (0.2f + 0.8f * fall) + 0.012f;
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return 0.05f * profile(u, 0.6f, 1.0f) + 0.006f;
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f light = {0.42f, 0.38f, 0.3f}, dark = {0.16f, 0.13f, 0.09f};
  Vec3f c = lerp(light * 1.2f, light, smoothstep(-0.6f, 0.2f, y_over_h));
  const float bands = smoothstep(0.3f, 0.9f, std::sin(x * 38 + 2.5f * y_over_h) * std::sin(y_over_h * 7 + x * 5));
  return lerp(c, dark, 0.7f * bands);
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_filefish(const SpeciesParams& params) {
  check(params, "filefish");
  SpeciesBuilder b(plan(), params, fish_materials(0.6f, 0.2f, 0.5f));
  // Minute scales that feel like sandpaper: a velvet, barely a pattern.
  b.look({.scale_rows = 70, .scale_relief = 0.05f, .scale_margin = 0.08f, .ctenoid = true, .lateral_line = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.5f, 0.42f, 0.28f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.2f, 0.07f, 0.025f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.45f, 0.4f, 0.2f}));
  // The spine above the eye: a tall, narrow spike, which rides on the body.
  b.add(make_median_fin(plan(), b.part("dorsal_spine", kFin), 1, 0.27f, 0.3f,
                        {{0.27f, 0}, {0.285f, 0.12f}, {0.29f, 0.13f}, {0.3f, 0}}, 6, 4, Vec3f{0.2f, 0.16f, 0.1f}));
  const std::uint32_t dorsal = b.part("dorsal_fin", kFin), anal = b.part("anal_fin", kFin),
                      caudal = b.part("caudal_fin", kFin);
  b.add(make_median_fin(plan(), dorsal, 1, 0.5f, 0.8f,
                        {{0.5f, 0}, {0.53f, 0.05f}, {0.6f, 0.07f}, {0.72f, 0.05f}, {0.81f, 0.02f}, {0.8f, 0}},
                        3 * fin_res, fin_res / 2, fin_colour));
  b.add(make_median_fin(plan(), anal, -1, 0.5f, 0.8f,
                        {{0.5f, 0}, {0.53f, 0.045f}, {0.6f, 0.065f}, {0.72f, 0.045f}, {0.81f, 0.018f}, {0.8f, 0}},
                        3 * fin_res, fin_res / 2, fin_colour));
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.015f,
                   .span = 0.07f,
                   .reach = 0.13f,
                   .lead = 0.3f,
                   .middle = 0.17f,
                   .trail_exp = 2,
                   .tip_span = 0.95f},
                  fin_res, fin_res / 2, fin_colour));
  const PairedFinShape pectoral{.xa = 0.3f,
                                .ya = 0.0f,
                                .xb = 0.31f,
                                .yb = -0.03f,
                                .open_deg = 30,
                                .lift = 0.05f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},           {-0.004f, 0.025f}, {0.004f, 0.05f},
                                                                {0.016f, 0.055f}, {chord, 0.025f},   {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, fin_colour);
  b.moving_fin(dorsal, FinKind::dorsal);
  b.moving_fin(anal, FinKind::anal);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
