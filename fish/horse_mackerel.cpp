// A procedural Japanese jack mackerel (Trachurus japonicus, "aji"), for
// carangiform swimming: fusiform and moderately compressed, a slender
// peduncle, a deeply forked tail, a spiny first dorsal and a long low second
// dorsal and anal fin, long sickle pectorals, a large eye, and the bony
// scutes of its lateral line as a dark line. Blue-green back, silver below.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.84f;
constexpr float kAxisLead = 0.02f;

float half_depth(float x) {
  const float u = x / kPeduncle;
  return 0.11f * profile(u, 0.85f, 1.25f) + 0.014f * std::pow(u, 4.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return 0.052f * profile(u, 0.8f, 1.2f) + 0.012f * std::pow(u, 4.0f);
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f belly = {0.7f, 0.72f, 0.7f}, flank = {0.42f, 0.45f, 0.4f}, back = {0.05f, 0.12f, 0.12f};
  Vec3f c = lerp(belly, flank, smoothstep(-0.4f, 0.1f, y_over_h));
  c = lerp(c, back, smoothstep(0.2f, 0.7f, y_over_h));
  c = lerp(c, c * Vec3f{1.15f, 1.05f, 0.7f}, smoothstep(0.2f, -0.2f, std::abs(y_over_h)) * 0.5f);  // a yellow sheen
  // The lateral line's scutes: high on the front half, dropping to the midline behind it.
  const float line = x < 0.45f ? 0.35f - 0.6f * (x - 0.2f) * (x - 0.2f) : 0.35f - 0.6f * 0.0625f - 0.9f * (x - 0.45f);
  const float scutes = smoothstep(0.06f, 0.0f, std::abs(y_over_h - std::max(line, 0.0f))) * smoothstep(0.2f, 0.26f, x);
  return lerp(c, Vec3f{0.15f, 0.15f, 0.13f}, 0.6f * scutes);
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.1f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_horse_mackerel(const SpeciesParams& params) {
  check(params, "horse mackerel");
  std::vector<Material> materials = fish_materials(0.35f, 0.6f, 0.4f);
  materials[kFin].transmission_color = {0.9f, 0.82f, 0.55f};  // yellowish membranes
  SpeciesBuilder b(plan(), params, std::move(materials));
  // Cycloid scales, a bright silver flank (the scutes are in its colours).
  b.look({.scale_rows = 32, .scale_relief = 0.1f, .silver = 0.6f, .silver_top = 0.3f, .lateral_line = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.35f, 0.35f, 0.3f}, yellow_fin = {0.55f, 0.48f, 0.25f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.085f, 0.02f, 0.026f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.55f, 0.52f, 0.45f}));
  const std::uint32_t dorsal1 = b.part("dorsal_fin_1", kFin), dorsal2 = b.part("dorsal_fin_2", kFin),
                      anal = b.part("anal_fin", kFin), caudal = b.part("caudal_fin", kFin);
  b.add(make_median_fin(plan(), dorsal1, 1, 0.3f, 0.43f,
                        {{0.3f, 0}, {0.32f, 0.07f}, {0.34f, 0.085f}, {0.38f, 0.05f}, {0.43f, 0}}, fin_res, fin_res / 2,
                        fin_colour));
  b.add(make_median_fin(plan(), dorsal2, 1, 0.45f, 0.79f,
                        {{0.45f, 0}, {0.47f, 0.05f}, {0.55f, 0.035f}, {0.75f, 0.025f}, {0.8f, 0.012f}, {0.79f, 0}},
                        2 * fin_res, fin_res / 2, yellow_fin));
  b.add(make_median_fin(plan(), anal, -1, 0.52f, 0.79f,
                        {{0.52f, 0}, {0.54f, 0.04f}, {0.6f, 0.03f}, {0.76f, 0.022f}, {0.8f, 0.01f}, {0.79f, 0}},
                        2 * fin_res, fin_res / 2, yellow_fin));
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.015f,
                   .span = 0.15f,
                   .reach = 1 - (kPeduncle - 0.015f),
                   .lead = 0.7f,
                   .lead_exp = 1.3f,
                   .middle = 0.05f,
                   .trail_exp = 0.7f,
                   .tip_span = 0.99f},
                  2 * fin_res, fin_res / 2, yellow_fin));
  const PairedFinShape pectoral{.xa = 0.22f,
                                .ya = 0.0f,
                                .xb = 0.235f,
                                .yb = -0.025f,
                                .open_deg = 22,
                                .lift = 0.15f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},          {-0.004f, 0.06f}, {0.005f, 0.14f},
                                                                {0.015f, 0.19f}, {0.022f, 0.12f},  {chord, 0.03f},
                                                                {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, fin_colour);
  b.moving_fin(dorsal1, FinKind::dorsal);
  b.moving_fin(dorsal2, FinKind::dorsal);
  b.moving_fin(anal, FinKind::anal);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
