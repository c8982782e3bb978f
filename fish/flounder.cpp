// A procedural olive flounder (Paralichthys olivaceus, "hirame"), the
// thesis' example of a fish that bends up and down: it lies on its side, so
// here its thin dimension is fish space's y and its broad oval body spreads
// in x-z, with both eyes on the upper (left, eyed) side, long dorsal and
// anal fringes along the two edges and a rounded tail, all lying flat.
// Mottled olive-brown above, white below. Swim it with the dorsoventral gait.
#include <cmath>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kPeduncle = 0.86f;
constexpr float kAxisLead = 0.015f;

// "Depth" is the thickness and "width" the breadth of a fish lying flat.
float half_depth(float x) {
  const float u = x / kPeduncle;
  return 0.032f * profile(u, 0.5f, 0.8f) + 0.006f * std::pow(u, 3.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return 0.19f * profile(u, 0.6f, 0.85f) + 0.02f * std::pow(u, 4.0f);
}
Vec3f body_color(float x, float y_over_h) {
  const Vec3f white = {0.78f, 0.77f, 0.72f}, olive = {0.22f, 0.18f, 0.1f}, dark = {0.08f, 0.06f, 0.03f};
  // y_over_h > 0 is the upper, eyed side.
  const float spots = smoothstep(0.6f, 0.95f, std::sin(x * 40 + 1.3f) * std::sin(x * 17 + y_over_h * 3.1f));
  const Vec3f top = lerp(olive, dark, 0.6f * spots);
  return lerp(white, top, smoothstep(-0.3f, 0.3f, y_over_h));
}
const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_flounder(const SpeciesParams& params) {
  check(params, "flounder");
  SpeciesBuilder b(plan(), params, fish_materials(0.55f, 0.5f, 0.45f));
  // Small ctenoid scales on the eyed side.
  b.look({.scale_rows = 36, .scale_relief = 0.1f, .ctenoid = true, .lateral_line = 0.15f});
  const int fin_res = b.fin_res();
  const Vec3f fin_colour = {0.25f, 0.2f, 0.12f};
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  // Both eyes on the upper side, one a little behind the other.
  const int eye_res = std::max(8, params.ring_vertices / 4);
  for (auto [name, x, z] : {std::tuple{"eye_left", 0.1f, 0.03f}, {"eye_right", 0.12f, -0.015f}})
    b.add(make_eye_at(b.eye_parts(name), {x, half_depth(x) * 0.9f + 0.004f, z}, 0.014f, normalize(Vec3f{-0.2f, 1, 0}),
                      eye_res, Vec3f{0.5f, 0.45f, 0.25f}));
  // The fringes along both edges, lying flat: the dorsal from over the eyes, the anal from behind the gut.
  b.add(make_edge_fin(plan(), b.part("dorsal_fin", kFin), 1, 0.09f, 0.84f,
                      {{0.09f, 0}, {0.15f, 0.03f}, {0.45f, 0.055f}, {0.75f, 0.045f}, {0.86f, 0.015f}, {0.84f, 0}},
                      4 * fin_res, 3, fin_colour));
  b.add(make_edge_fin(plan(), b.part("anal_fin", kFin), -1, 0.3f, 0.84f,
                      {{0.3f, 0}, {0.35f, 0.03f}, {0.55f, 0.05f}, {0.76f, 0.04f}, {0.86f, 0.013f}, {0.84f, 0}},
                      3 * fin_res, 3, fin_colour));
  b.add(make_tail(b.part("caudal_fin", kFin),
                  {.root = kPeduncle - 0.015f,
                   .span = 0.075f,
                   .reach = 0.12f,
                   .lead = 0.3f,
                   .middle = 0.16f,
                   .trail_exp = 2,
                   .tip_span = 0.95f,
                   .horizontal = true},
                  fin_res, fin_res / 2, fin_colour));
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
