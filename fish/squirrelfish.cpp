// A procedural spiny squirrelfish (Sargocentron spinosissimum, the thesis'
// Fig. 5.2, "togari-ebisu"): an oblong, laterally compressed body, red with
// pale longitudinal stripes; very large eyes; a long spiny dorsal fin and a
// soft one behind it; an anal fin; a forked caudal fin; large pectoral fins.
#include "fish/species.h"

#include <cmath>

namespace finray::fish {
namespace {

// Proportions in body lengths from the snout (x = 0) to the caudal tips
// (x = 1), after photographs of Sargocentron species: greatest depth about
// 0.36 L a third of the way back, a blunt head, a body about 0.4 as wide as
// deep, a slender peduncle, a forked tail spanning ~0.3 L.
constexpr float kPeduncle = 0.80f;
constexpr float kHalfDepth = 0.18f;
constexpr float kHalfWidth = 0.07f;
constexpr float kAxisLead = 0.02f;

float half_depth(float x) {
  const float u = x / kPeduncle;
  return kHalfDepth * profile(u, 0.7f, 1.05f) + 0.05f * std::pow(u, 5.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return kHalfWidth * profile(u, 0.6f, 1.2f) + 0.018f * std::pow(u, 5.0f);
}
// Scarlet above, paler below, with silvery-white stripes along the scale rows.
Vec3f body_color(float x, float y_over_h) {
  const Vec3f back = {0.32f, 0.02f, 0.015f}, flank = {0.62f, 0.06f, 0.035f}, belly = {0.75f, 0.42f, 0.36f};
  Vec3f c = lerp(belly, flank, smoothstep(-0.75f, -0.2f, y_over_h));
  c = lerp(c, back, smoothstep(0.4f, 0.9f, y_over_h));
  const float stripes = smoothstep(0.7f, 0.98f, std::cos(y_over_h * kPi * 8.0f - 0.4f));
  const float on_body =
      smoothstep(0.14f, 0.24f, x) * smoothstep(0.82f, 0.7f, x) * smoothstep(0.9f, 0.6f, std::abs(y_over_h));
  return lerp(c, Vec3f{0.8f, 0.68f, 0.62f}, 0.6f * stripes * on_body);
}

const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, 2.0f, half_depth, half_width, body_color};
  return p;
}

// The spiny dorsal: 11 spines, each tip standing above the notched membrane.
std::vector<Vec2f> spiny_outline(float x0, float x1) {
  std::vector<Vec2f> c = {{x0, 0}};
  constexpr int kSpines = 11;
  for (int k = 0; k < kSpines; ++k) {
    const float x = lerp(x0, x1, (float(k) + 0.6f) / (kSpines + 0.4f));
    const float height = 0.12f * profile(float(k + 1) / (kSpines + 1), 0.4f, 0.9f) + 0.025f;
    c.push_back({x + 0.006f, height});
    c.push_back({x + 0.016f, 0.62f * height});
  }
  c.push_back({x1, 0});
  return c;
}

}  // namespace

FishModel make_squirrelfish(const SpeciesParams& params) {
  check(params, "squirrelfish");
  const Vec3f red_fin = {0.6f, 0.08f, 0.05f}, pale_fin = {0.75f, 0.3f, 0.22f};
  std::vector<Material> materials = fish_materials(0.4f, 0.5f, 0.45f);
  materials[kFin].transmission_color = {0.9f, 0.25f, 0.15f};  // red membranes glow red
  SpeciesBuilder b(plan(), params, std::move(materials));
  // Large spiny (ctenoid) scales with dark margins, a sheen over the stripes.
  b.look({.scale_rows = 16,
          .scale_aspect = 1.0f,
          .scale_relief = 0.18f,
          .scale_margin = 0.3f,
          .ctenoid = true,
          .silver = 0.3f,
          .silver_top = 0.8f,
          .lateral_line = 0.2f},
         {.ray_spacing = 0.01f, .ray_darkness = 0.45f});
  const int fin_res = std::max(4, params.rings / 8);
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  // The nocturnal squirrelfish's eyes: very large, dark, with a silver-red iris.
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.105f, 0.045f, 0.042f, std::max(8, params.ring_vertices / 3),
                   Vec3f{0.55f, 0.3f, 0.25f}));
  const std::uint32_t spiny = b.part("dorsal_fin_spiny", kFin), soft = b.part("dorsal_fin_soft", kFin),
                      anal = b.part("anal_fin", kFin), caudal = b.part("caudal_fin", kFin);
  b.add(
      make_median_fin(plan(), spiny, 1, 0.27f, 0.58f, spiny_outline(0.27f, 0.58f), 4 * fin_res, fin_res / 2, red_fin));
  // The soft dorsal and the anal fin: rounded lobes swept back over the peduncle.
  b.add(make_median_fin(plan(), soft, 1, 0.585f, 0.72f,
                        {{0.585f, 0}, {0.6f, 0.09f}, {0.65f, 0.13f}, {0.72f, 0.1f}, {0.75f, 0.04f}, {0.72f, 0}},
                        fin_res, fin_res / 2, pale_fin));
  b.add(make_median_fin(plan(), anal, -1, 0.6f, 0.72f,
                        {{0.6f, 0}, {0.62f, 0.09f}, {0.67f, 0.12f}, {0.73f, 0.09f}, {0.75f, 0.03f}, {0.72f, 0}},
                        fin_res, fin_res / 2, pale_fin));
  // Forked caudal fin: the trailing edge runs forward into the fork at the midline.
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.02f,
                   .span = 0.15f,
                   .reach = 1 - (kPeduncle - 0.02f),
                   .lead = 0.55f,
                   .lead_exp = 1.4f,
                   .middle = 0.1f,
                   .trail_exp = 0.8f,
                   .tip_span = 0.98f},
                  2 * fin_res, fin_res / 2, red_fin));
  // Large, rounded pectoral fins low on the flank behind the gill cover.
  const PairedFinShape pectoral{.xa = 0.27f,
                                .ya = -0.01f,
                                .xb = 0.29f,
                                .yb = -0.065f,
                                .open_deg = 38,
                                .lift = 0.15f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},          {-0.012f, 0.07f}, {0.0f, 0.16f},
                                                                {0.025f, 0.22f}, {0.055f, 0.205f}, {chord, 0.11f},
                                                                {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, pale_fin);
  b.moving_fin(spiny, FinKind::dorsal);
  b.moving_fin(soft, FinKind::dorsal);
  b.moving_fin(anal, FinKind::anal);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
