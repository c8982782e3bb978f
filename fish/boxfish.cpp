// A procedural yellow boxfish (Ostracion cubicus), for ostraciiform
// swimming: a rigid box of bony plates, nearly square in section, from which
// only the short peduncle and a large rounded caudal fin stick out; small
// dorsal, anal and pectoral fins. Yellow with black-ringed white spots.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.8f;
constexpr float kAxisLead = 0.015f;

// A blunt front, the box from 0.12 to 0.62, then a quick narrowing to the peduncle.
float half_depth(float x) {
  return 0.13f * std::sqrt(smoothstep(0.0f, 0.16f, x)) * (1 - 0.8f * smoothstep(0.55f, 0.76f, x)) + 0.01f;
}
float half_width(float x) {
  return 0.11f * std::sqrt(smoothstep(0.0f, 0.14f, x)) * (1 - 0.85f * smoothstep(0.52f, 0.76f, x)) + 0.008f;
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f yellow = {0.8f, 0.6f, 0.02f}, belly = {0.75f, 0.65f, 0.3f};
  const Vec3f c = lerp(belly, yellow, smoothstep(-0.8f, -0.3f, y_over_h));
  // Spots on a grid of plates, as large as the vertex colours can draw: white centres in black rings.
  const float gx = x * 10, gy = y_over_h * 1.7f;
  const float d = std::hypot(gx - std::round(gx), gy - std::round(gy));
  const float on_box = smoothstep(0.08f, 0.14f, x) * smoothstep(0.66f, 0.56f, x);
  const Vec3f spotted = d < 0.17f ? Vec3f{0.85f, 0.85f, 0.8f} : (d < 0.29f ? Vec3f{0.02f, 0.02f, 0.02f} : c);
  return lerp(c, spotted, on_box);
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 3.5f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_boxfish(const SpeciesParams& params) {
  check(params, "boxfish");
  SpeciesBuilder b(plan(), params, fish_materials(0.45f, 0.4f, 0.45f));
  // A carapace of bony plates with dark seams.
  b.look({.scale_rows = 9,
          .scale_aspect = 1.15f,
          .scale_relief = 0.3f,
          .scale_margin = 0.45f,
          .plates = true,
          .lateral_line = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.75f, 0.55f, 0.1f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.13f, 0.06f, 0.03f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.5f, 0.4f, 0.1f}));
  const std::uint32_t caudal = b.part("caudal_fin", kFin);
  b.add(make_median_fin(plan(), b.part("dorsal_fin", kFin), 1, 0.6f, 0.7f,
                        {{0.6f, 0}, {0.62f, 0.05f}, {0.67f, 0.07f}, {0.72f, 0.04f}, {0.7f, 0}}, fin_res, fin_res / 2,
                        fin_colour));
  b.add(make_median_fin(plan(), b.part("anal_fin", kFin), -1, 0.62f, 0.71f,
                        {{0.62f, 0}, {0.64f, 0.045f}, {0.68f, 0.06f}, {0.73f, 0.035f}, {0.71f, 0}}, fin_res,
                        fin_res / 2, fin_colour));
  // The rounded fan of a tail: its middle reaches furthest.
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.02f,
                   .span = 0.1f,
                   .reach = 0.14f,
                   .lead = 0.3f,
                   .middle = 0.22f,
                   .trail_exp = 2,
                   .tip_span = 0.95f},
                  2 * fin_res, fin_res / 2, fin_colour));
  const PairedFinShape pectoral{.xa = 0.3f,
                                .ya = 0.0f,
                                .xb = 0.31f,
                                .yb = -0.035f,
                                .open_deg = 35,
                                .lift = 0.0f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},          {-0.005f, 0.03f}, {0.005f, 0.06f},
                                                                {0.02f, 0.065f}, {chord, 0.03f},   {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, fin_colour);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
