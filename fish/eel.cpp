// A procedural Japanese eel (Anguilla japonica), for anguilliform swimming:
// a long, nearly cylindrical body, compressed toward the tail, with low
// dorsal and anal fin fringes that run back into a small rounded tail; small
// pectoral fins behind the head. Dark olive back, yellowish-white belly.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.965f;
constexpr float kAxisLead = 0.01f;

// A rounded snout, then nearly constant depth; the tail thins and flattens.
float half_depth(float x) {
  return 0.031f * std::sqrt(smoothstep(0.0f, 0.07f, x)) * (1 - 0.55f * smoothstep(0.55f, 1.0f, x)) + 0.002f;
}
float half_width(float x) {
  return 0.027f * std::sqrt(smoothstep(0.0f, 0.06f, x)) * (1 - 0.75f * smoothstep(0.35f, 1.0f, x)) + 0.0015f;
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f belly = {0.55f, 0.5f, 0.3f}, back = {0.03f, 0.04f, 0.02f};
  const Vec3f c = lerp(belly, back, smoothstep(-0.45f, 0.25f, y_over_h));
  return lerp(c, c * 0.8f, smoothstep(0.6f, 1.0f, x));  // darker toward the tail
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_eel(const SpeciesParams& params) {
  check(params, "eel");
  SpeciesBuilder b(plan(), params, fish_materials(0.3f, 0.8f, 0.4f));
  // Its scales are tiny and buried in the skin: none to see.
  b.look({.scale_rows = 0, .lateral_line = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.08f, 0.08f, 0.04f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.03f, 0.01f, 0.0065f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.35f, 0.3f, 0.12f}));
  // The fringes: long and low, rising a little toward the tail.
  b.add(make_median_fin(plan(), b.part("dorsal_fin", kFin), 1, 0.33f, 0.97f,
                        {{0.33f, 0}, {0.4f, 0.012f}, {0.7f, 0.02f}, {0.95f, 0.02f}, {0.985f, 0.008f}, {0.97f, 0}},
                        4 * fin_res, 2, fin_colour));
  b.add(make_median_fin(plan(), b.part("anal_fin", kFin), -1, 0.43f, 0.97f,
                        {{0.43f, 0}, {0.5f, 0.01f}, {0.75f, 0.018f}, {0.95f, 0.018f}, {0.985f, 0.007f}, {0.97f, 0}},
                        4 * fin_res, 2, fin_colour));
  b.add(make_tail(b.part("caudal_fin", kFin),
                  {.root = kPeduncle - 0.01f,
                   .span = 0.022f,
                   .reach = 1 - (kPeduncle - 0.01f),
                   .lead = 0.4f,
                   .middle = 0.055f,
                   .trail_exp = 2,
                   .tip_span = 0.9f},
                  fin_res, 2, fin_colour));
  const PairedFinShape pectoral{.xa = 0.105f,
                                .ya = 0.004f,
                                .xb = 0.115f,
                                .yb = -0.01f,
                                .open_deg = 40,
                                .lift = 0.1f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},           {-0.003f, 0.012f}, {0.004f, 0.024f},
                                                                {0.012f, 0.026f}, {chord, 0.01f},    {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, 6, 3, Vec3f{0.25f, 0.22f, 0.1f});
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
