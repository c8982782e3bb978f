// A procedural long-spine porcupinefish (Diodon holocanthus), for labriform
// swimming on its broad pectoral fins: a round, blunt body tapering to a
// short peduncle, large eyes, spines laid flat along the body (drawn as
// darker dashes), small dorsal and anal fins set far back and a rounded tail.
// Tan with dark spots above, white below.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.84f;
constexpr float kAxisLead = 0.015f;

float half_depth(float x) {
  const float u = x / kPeduncle;
  return 0.15f * profile(u, 0.45f, 0.9f) + 0.02f * std::pow(u, 4.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return 0.14f * profile(u, 0.45f, 0.95f) + 0.015f * std::pow(u, 4.0f);
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f tan = {0.45f, 0.36f, 0.2f}, white = {0.75f, 0.74f, 0.68f}, spot = {0.08f, 0.06f, 0.04f};
  Vec3f c = lerp(white, tan, smoothstep(-0.5f, -0.1f, y_over_h));
  const float spots = smoothstep(0.75f, 0.95f, std::sin(x * 45) * std::sin(y_over_h * 11 + x * 9));
  c = lerp(c, spot, spots * smoothstep(-0.2f, 0.1f, y_over_h));
  const float spines =
      smoothstep(0.9f, 1.0f, std::sin(x * 90 + 0.5f)) * smoothstep(0.95f, 0.99f, std::cos(y_over_h * 14));
  return lerp(c, c * 0.45f, spines * smoothstep(0.12f, 0.2f, x) * smoothstep(0.7f, 0.6f, x));
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_porcupinefish(const SpeciesParams& params) {
  check(params, "porcupinefish");
  SpeciesBuilder b(plan(), params, fish_materials(0.5f, 0.4f, 0.5f));
  // No scales: spines in a bare skin.
  b.look({.scale_rows = 0, .lateral_line = 0});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.55f, 0.48f, 0.32f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.14f, 0.045f, 0.04f, std::max(8, params.ring_vertices / 3),
                   Vec3f{0.4f, 0.45f, 0.3f}));
  b.add(make_median_fin(plan(), b.part("dorsal_fin", kFin), 1, 0.66f, 0.76f,
                        {{0.66f, 0}, {0.69f, 0.06f}, {0.74f, 0.08f}, {0.79f, 0.04f}, {0.76f, 0}}, fin_res, fin_res / 2,
                        fin_colour));
  b.add(make_median_fin(plan(), b.part("anal_fin", kFin), -1, 0.67f, 0.77f,
                        {{0.67f, 0}, {0.7f, 0.055f}, {0.75f, 0.075f}, {0.8f, 0.035f}, {0.77f, 0}}, fin_res, fin_res / 2,
                        fin_colour));
  const std::uint32_t caudal = b.part("caudal_fin", kFin);
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.02f,
                   .span = 0.085f,
                   .reach = 0.12f,
                   .lead = 0.3f,
                   .middle = 0.18f,
                   .trail_exp = 2,
                   .tip_span = 0.95f},
                  fin_res, fin_res / 2, fin_colour));
  // Broad, rounded pectorals: the fins it swims with.
  const PairedFinShape pectoral{.xa = 0.3f,
                                .ya = 0.04f,
                                .xb = 0.31f,
                                .yb = -0.04f,
                                .open_deg = 50,
                                .lift = 0.0f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},         {-0.01f, 0.05f}, {0.0f, 0.1f},
                                                                {0.03f, 0.12f}, {0.06f, 0.1f},   {chord, 0.04f},
                                                                {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, fin_colour);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
