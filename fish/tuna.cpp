#include "fish/tuna.h"

#include "fish/fins.h"
#include "fish/procedural.h"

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
constexpr float kPeduncle = 0.88f;        // end of the body proper
constexpr float kHalfDepth = 0.125f;      // greatest half-depth
constexpr float kHalfWidth = 0.085f;      // greatest half-width
constexpr float kSection = 2.2f;          // superellipse exponent of the cross-section
constexpr float kAxisLead = 0.02f;        // body axis starts this far in front of the snout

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
  const float bars = smoothstep(0.55f, 1.0f, std::sin(x * 2 * kPi * 28)) * smoothstep(0.25f, 0.0f, std::abs(y_over_h + 0.1f));
  return lerp(c, Vec3f{0.45f, 0.5f, 0.55f}, 0.35f * bars * smoothstep(0.3f, 0.45f, x) * smoothstep(0.85f, 0.7f, x));
}

enum Part : std::uint32_t { kBody, kEyeLeft, kEyeRight, kDorsal1, kDorsal2, kAnal, kFinletsDorsal, kFinletsVentral,
                            kCaudal, kPectoralLeft, kPectoralRight, kPartCount };
enum MaterialId : std::uint32_t { kSkin, kFin, kEye };

// Lunate caudal fin in the x-y plane: at each height the sheet runs from the
// convex leading edge to the concave trailing edge; both meet at the tips.
Mesh make_caudal_fin(int na, int nb, Vec3f color) {
  const float x_root = kPeduncle - 0.015f, span = 0.16f, root_chord = 0.045f, reach = 1.0f - x_root;
  return make_sheet(
      kCaudal, na, nb,
      [&](float a, float b) {
        const float s = 2 * a - 1, m = std::abs(s);
        const Vec3f lead = {x_root + reach * std::pow(m, 1.7f), span * s, 0};
        const Vec3f trail = {x_root + root_chord + (reach - root_chord) * std::pow(m, 1.25f), 0.97f * span * s, 0};
        return lerp(lead, trail, b);
      },
      color);
}

const BodyPlan& plan() {
  static const BodyPlan p{kPeduncle, kSection, half_depth, half_width, body_color};
  return p;
}

}  // namespace

FishModel make_tuna(const SpeciesParams& params) {
  check(params, "tuna");
  const int fin_res = std::max(4, params.rings / 10);
  const Vec3f dark_fin = {0.015f, 0.025f, 0.05f}, yellow = {0.75f, 0.55f, 0.04f};

  FishModel model;
  Mesh& mesh = model.mesh;
  mesh = make_body(plan(), params.rings, params.ring_vertices, kBody);
  mesh.parts.resize(kPartCount);
  const char* names[kPartCount] = {"body", "eye_left", "eye_right", "dorsal_fin_1", "dorsal_fin_2", "anal_fin",
                                   "finlets_dorsal", "finlets_ventral", "caudal_fin", "pectoral_fin_left",
                                   "pectoral_fin_right"};
  for (std::uint32_t p = 0; p < kPartCount; ++p)
    mesh.parts[p] = {names[p], p == kBody ? kSkin : (p == kEyeLeft || p == kEyeRight ? kEye : kFin)};
  // The sub-meshes carry part ids of the combined mesh.
  auto add = [&](const Mesh& piece) { append_geometry(mesh, piece); };
  // Eyes: a pale golden iris.
  for (auto [part, side] : {std::pair{kEyeLeft, 1.0f}, {kEyeRight, -1.0f}})
    add(make_eye(plan(), part, side, 0.075f, 0.014f, 0.017f, std::max(8, params.ring_vertices / 4),
                 Vec3f{0.45f, 0.38f, 0.18f}));
  // First dorsal: low, triangular, folding into a groove (fin heights from photographs).
  add(make_median_fin(plan(), kDorsal1, 1, 0.31f, 0.45f, {{0.31f, 0}, {0.335f, 0.05f}, {0.36f, 0.065f}, {0.40f, 0.03f}, {0.45f, 0}},
                      fin_res, fin_res / 2, dark_fin));
  // Second dorsal and anal: tall, sickle-shaped, swept back.
  const std::vector<Vec2f> sickle = {{0.53f, 0}, {0.55f, 0.05f}, {0.585f, 0.09f}, {0.60f, 0.095f}, {0.595f, 0.06f},
                                     {0.60f, 0.02f}, {0.61f, 0}};
  add(make_median_fin(plan(), kDorsal2, 1, 0.53f, 0.61f, sickle, fin_res, fin_res / 2, Vec3f{0.06f, 0.05f, 0.03f}));
  std::vector<Vec2f> anal = sickle;
  for (Vec2f& p : anal) p.x += 0.04f, p.y *= 0.85f;
  add(make_median_fin(plan(), kAnal, -1, 0.57f, 0.65f, anal, fin_res, fin_res / 2, Vec3f{0.25f, 0.25f, 0.26f}));
  // Finlets: 9 dorsal and 8 ventral, small yellow flaps pointing back (Collette & Nauen 1983).
  for (int k = 0; k < 9; ++k) {
    const float x0 = 0.645f + 0.026f * float(k), hgt = 0.022f - 0.0012f * float(k);
    add(make_median_fin(plan(), kFinletsDorsal, 1, x0, x0 + 0.012f,
                        {{x0, 0}, {x0 + 0.012f, hgt}, {x0 + 0.02f, hgt * 0.8f}, {x0 + 0.012f, 0}}, 4, 2, yellow));
  }
  for (int k = 0; k < 8; ++k) {
    const float x0 = 0.67f + 0.026f * float(k), hgt = 0.02f - 0.0012f * float(k);
    add(make_median_fin(plan(), kFinletsVentral, -1, x0, x0 + 0.012f,
                        {{x0, 0}, {x0 + 0.012f, hgt}, {x0 + 0.02f, hgt * 0.8f}, {x0 + 0.012f, 0}}, 4, 2, yellow));
  }
  add(make_caudal_fin(2 * fin_res, fin_res / 2, dark_fin));
  FinAxis left{.part = names[kPectoralLeft], .kind = FinKind::pectoral},
      right{.part = names[kPectoralRight], .kind = FinKind::pectoral};
  // Pectoral fins: a short sickle whose root is an oblique chord behind the
  // gill cover, lying back along the body and opened 25 degrees from it.
  const PairedFinShape pectoral{
      .xa = 0.235f, .ya = 0.008f, .xb = 0.258f, .yb = -0.022f, .open_deg = 25, .lift = 0.12f,
      .outline = [](float chord) {
        return std::vector<Vec2f>{{0, 0}, {-0.006f, 0.045f}, {0.0f, 0.11f}, {0.012f, 0.155f}, {0.024f, 0.11f},
                                  {chord, 0.03f}, {chord, 0}};
      },
      .tip = 3};
  const Vec3f pectoral_colour = {0.02f, 0.03f, 0.06f};
  add(make_paired_fin(plan(), kPectoralLeft, 1, pectoral, fin_res, fin_res / 2, pectoral_colour, left));
  add(make_paired_fin(plan(), kPectoralRight, -1, pectoral, fin_res, fin_res / 2, pectoral_colour, right));
  model.fins = {left, right};
  to_fish_space(model, params.length, kAxisLead);
  for (FinAxis& fin : model.fins) fin.vertices = part_vertices(mesh, fin.part);
  // The median fins and the tail get their axes fitted (the finlets ride on the body).
  for (auto [part, kind] : {std::pair{kDorsal1, FinKind::dorsal}, {kDorsal2, FinKind::dorsal}, {kAnal, FinKind::anal},
                            {kCaudal, FinKind::caudal}})
    model.fins.push_back(fit_fin_axis(model, kind, part_vertices(mesh, names[part]), names[part]));
  model.materials = {
      // Wet skin: a satin base under a clear, glossy coat of mucus.
      {.name = "skin", .base_color = {1, 1, 1}, .roughness = 0.45f, .specular = 0.5f, .coat = 0.6f,
       .coat_roughness = 0.25f},
      // Thin fins pass some light through: they glow against the light.
      {.name = "fin", .base_color = {1, 1, 1}, .roughness = 0.55f, .specular = 0.4f, .transmission = 0.35f},
      {.name = "eye", .base_color = {1, 1, 1}, .roughness = 0.06f, .specular = 1.0f},
  };
  validate_mesh(mesh);
  return model;
}

}  // namespace finray::fish
