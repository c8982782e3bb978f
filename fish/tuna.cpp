// A procedural bluefin tuna (Thunnus thynnus): fusiform body, lunate caudal
// fin, two dorsal fins, anal fin, dorsal and ventral finlets, two pectoral fins
// and eyes, each a named part; countershaded dark blue back and silver belly.
#include "fish/species.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace finray::fish {
namespace {

// Proportions in body lengths, measured from the snout (x = 0) to the caudal
// tips (x = 1), after photographs and the FAO species sheet of Thunnus
// thynnus: greatest depth ~0.25 L at ~0.35 L, a narrow keeled peduncle wider
// than it is deep, a short pectoral fin, a lunate tail spanning ~0.3 L.
constexpr float kPeduncle = 0.88f;    // end of the body proper
constexpr float kHalfDepth = 0.125f;  // greatest half-depth
constexpr float kHalfWidth = 0.085f;  // greatest half-width
constexpr float kSection = 2.2f;      // superellipse exponent of the cross-section
constexpr float kAxisLead = 0.02f;    // body axis starts this far in front of the snout

float half_depth(float x) {
  const float u = x / kPeduncle;
  return kHalfDepth * profile(u, 0.75f, 1.3f) + 0.010f * std::pow(u, 4.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return kHalfWidth * profile(u, 0.7f, 1.2f) + 0.018f * std::pow(u, 4.0f);
}
// Countershading: silver belly, metallic-blue flank, navy back (linear RGB).
Vec3f body_color(float x, float y_over_h) {
  const Vec3f belly = {0.62f, 0.65f, 0.68f}, flank = {0.035f, 0.08f, 0.17f}, back = {0.008f, 0.016f, 0.05f};
  Vec3f c = lerp(belly, flank, smoothstep(-0.3f, 0.3f, y_over_h));
  c = lerp(c, back, smoothstep(0.3f, 0.85f, y_over_h));
  // Faint pale vertical bars on the lower flank, as on live bluefin.
  const float bars =
      smoothstep(0.55f, 1.0f, std::sin(x * 2 * kPi * 28)) * smoothstep(0.25f, 0.0f, std::abs(y_over_h + 0.1f));
  return lerp(c, Vec3f{0.45f, 0.5f, 0.55f}, 0.35f * bars * smoothstep(0.3f, 0.45f, x) * smoothstep(0.85f, 0.7f, x));
}

const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, kSection, half_depth, half_width, body_color};
  return p;
}

// `count` finlets on side `side` (1 dorsal, -1 ventral) of part `part`: the
// first at `first` along the body, `height` tall, each next one 0.026 further
// back and 0.0012 lower.
void add_finlets(SpeciesBuilder& b, std::uint32_t part, float side, int count, float first, float height,
                 Vec3f colour) {
  const int fin_res = 4, fin_rows = 2;
  for (int k = 0; k < count; ++k) {
    const float x0 = first + 0.026f * float(k), hgt = height - 0.0012f * float(k);
    b.add(make_median_fin(plan(), part, side, x0, x0 + 0.012f,
                          {{x0, 0}, {x0 + 0.012f, hgt}, {x0 + 0.02f, hgt * 0.8f}, {x0 + 0.012f, 0}}, fin_res, fin_rows,
                          colour));
  }
}

}  // namespace

FishModel make_tuna(const SpeciesParams& params) {
  check(params, "tuna");
  const Vec3f dark_fin = {0.015f, 0.025f, 0.05f}, yellow = {0.75f, 0.55f, 0.04f};
  // The fins' roughness as the others'; the skin a little rougher, under its coat, and the fins pass 30 %.
  std::vector<Material> materials = fish_materials(0.45f, 0.6f, 0.3f);
  materials[kFin].roughness = 0.55f;
  materials[kFin].transmission_color = {0.6f, 0.55f, 0.45f};  // thick, pigmented rays
  SpeciesBuilder b(plan(), params, std::move(materials));
  // Small scales, the flank and belly silvered, the lateral line faint.
  b.look({.scale_rows = 70,
          .scale_relief = 0.03f,
          .scale_margin = 0.12f,
          .silver = 0.45f,
          .silver_top = 0.15f,
          .lateral_line = 0.12f},
         {.ray_spacing = 0.003f});
  const int fin_res = b.fin_res();
  b.add(make_body(plan(), params.rings, params.ring_vertices, b.part("body", kSkin)));
  // Eyes: a pale golden iris.
  for (auto [name, side] : {std::pair{"eye_left", 1.0f}, {"eye_right", -1.0f}})
    b.add(make_eye(plan(), b.eye_parts(name), side, 0.075f, 0.014f, 0.017f, std::max(8, params.ring_vertices / 4),
                   Vec3f{0.45f, 0.38f, 0.18f}));
  // First dorsal: low, triangular, folding into a groove (fin heights from photographs).
  const std::uint32_t dorsal1 = b.part("dorsal_fin_1", kFin), dorsal2 = b.part("dorsal_fin_2", kFin),
                      anal_fin = b.part("anal_fin", kFin), finlets_dorsal = b.part("finlets_dorsal", kFin),
                      finlets_ventral = b.part("finlets_ventral", kFin), caudal = b.part("caudal_fin", kFin);
  b.add(make_median_fin(plan(), dorsal1, 1, 0.31f, 0.45f,
                        {{0.31f, 0}, {0.335f, 0.05f}, {0.36f, 0.065f}, {0.40f, 0.03f}, {0.45f, 0}}, fin_res,
                        fin_res / 2, dark_fin));
  // Second dorsal and anal: tall, sickle-shaped, swept back.
  const std::vector<Vec2f> sickle = {{0.53f, 0},      {0.55f, 0.05f}, {0.585f, 0.09f}, {0.60f, 0.095f},
                                     {0.595f, 0.06f}, {0.60f, 0.02f}, {0.61f, 0}};
  b.add(make_median_fin(plan(), dorsal2, 1, 0.53f, 0.61f, sickle, fin_res, fin_res / 2, Vec3f{0.06f, 0.05f, 0.03f}));
  std::vector<Vec2f> anal = sickle;
  for (Vec2f& p : anal) p.x += 0.04f, p.y *= 0.85f;
  b.add(make_median_fin(plan(), anal_fin, -1, 0.57f, 0.65f, anal, fin_res, fin_res / 2, Vec3f{0.25f, 0.25f, 0.26f}));
  // Finlets: 9 dorsal and 8 ventral, small yellow flaps pointing back (Collette & Nauen 1983).
  add_finlets(b, finlets_dorsal, 1, 9, 0.645f, 0.022f, yellow);
  add_finlets(b, finlets_ventral, -1, 8, 0.67f, 0.02f, yellow);
  // Lunate caudal fin: the convex leading edge and the concave trailing edge meet at the tips.
  b.add(make_tail(caudal,
                  {.root = kPeduncle - 0.015f,
                   .span = 0.16f,
                   .reach = 1 - (kPeduncle - 0.015f),
                   .lead = 1,
                   .lead_exp = 1.7f,
                   .middle = 0.045f,
                   .trail_exp = 1.25f,
                   .tip_span = 0.97f},
                  2 * fin_res, fin_res / 2, dark_fin));
  // Pectoral fins: a short sickle whose root is an oblique chord behind the
  // gill cover, lying back along the body and opened 25 degrees from it.
  const PairedFinShape pectoral{.xa = 0.235f,
                                .ya = 0.008f,
                                .xb = 0.258f,
                                .yb = -0.022f,
                                .open_deg = 25,
                                .lift = 0.12f,
                                .outline =
                                    [](float chord) {
                                      return std::vector<Vec2f>{{0, 0},           {-0.006f, 0.045f}, {0.0f, 0.11f},
                                                                {0.012f, 0.155f}, {0.024f, 0.11f},   {chord, 0.03f},
                                                                {chord, 0}};
                                    },
                                .tip = 3};
  b.paired_fins("pectoral_fin", kFin, FinKind::pectoral, pectoral, fin_res, fin_res / 2, Vec3f{0.02f, 0.03f, 0.06f});
  // The median fins and the tail get their axes fitted (the finlets ride on the body).
  b.moving_fin(dorsal1, FinKind::dorsal);
  b.moving_fin(dorsal2, FinKind::dorsal);
  b.moving_fin(anal_fin, FinKind::anal);
  b.moving_fin(caudal, FinKind::caudal);
  return b.finish(kAxisLead);
}

}  // namespace finray::fish
