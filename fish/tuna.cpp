#include "fish/tuna.h"

#include "fish/fins.h"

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

// Shape profile u^a (1-u)^b scaled to peak at 1.
float profile(float u, float a, float b) {
  const float peak_u = a / (a + b);
  const float peak = std::pow(peak_u, a) * std::pow(1 - peak_u, b);
  return std::pow(clamp(u, 0.0f, 1.0f), a) * std::pow(clamp(1 - u, 0.0f, 1.0f), b) / peak;
}
float half_depth(float x) {
  const float u = x / kPeduncle;
  return kHalfDepth * profile(u, 0.75f, 1.3f) + 0.010f * std::pow(u, 4.0f);
}
float half_width(float x) {
  const float u = x / kPeduncle;
  return kHalfWidth * profile(u, 0.7f, 1.2f) + 0.018f * std::pow(u, 4.0f);
}
// |z| of the body surface at (x, y), for placing eyes and fin roots on it.
float surface_z(float x, float y) {
  const float h = half_depth(x);
  const float r = clamp(std::abs(y) / h, 0.0f, 1.0f);
  return half_width(x) * std::pow(1 - std::pow(r, kSection), 1 / kSection);
}
float signed_pow(float v, float e) { return std::copysign(std::pow(std::abs(v), e), v); }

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

// Grid surface of (na+1) x (nb+1) vertices at f(a, b), a, b in [0, 1].
Mesh make_sheet(std::uint32_t part, int na, int nb, const std::function<Vec3f(float, float)>& f, Vec3f color) {
  Mesh m;
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb; ++j) m.positions.push_back(f(float(i) / float(na), float(j) / float(nb)));
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      const auto v = std::uint32_t(i * (nb + 1) + j), w = v + std::uint32_t(nb + 1);
      m.indices.insert(m.indices.end(), {v, w, w + 1, v, w + 1, v + 1});
    }
  m.normals = compute_normals(m.positions, m.indices);
  m.colors.assign(m.positions.size(), color);
  m.triangle_part.assign(m.indices.size() / 3, part);
  return m;
}

// Closed outline through the control points (Catmull-Rom), resampled to n+1
// points evenly spaced by arc length.
std::vector<Vec2f> resample_outline(const std::vector<Vec2f>& c, int n) {
  std::vector<Vec2f> dense;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    const Vec2f p0 = c[k == 0 ? 0 : k - 1], p1 = c[k], p2 = c[k + 1], p3 = c[std::min(k + 2, c.size() - 1)];
    for (int s = 0; s < 32; ++s) {
      const float t = float(s) / 32, t2 = t * t, t3 = t2 * t;
      auto cr = [&](float a, float b, float cc, float d) {
        return 0.5f * (2 * b + (-a + cc) * t + (2 * a - 5 * b + 4 * cc - d) * t2 + (-a + 3 * b - 3 * cc + d) * t3);
      };
      dense.push_back({cr(p0.x, p1.x, p2.x, p3.x), cr(p0.y, p1.y, p2.y, p3.y)});
    }
  }
  dense.push_back(c.back());
  std::vector<float> len(dense.size(), 0);
  for (std::size_t k = 1; k < dense.size(); ++k)
    len[k] = len[k - 1] + std::hypot(dense[k].x - dense[k - 1].x, dense[k].y - dense[k - 1].y);
  std::vector<Vec2f> out;
  std::size_t k = 1;
  for (int i = 0; i <= n; ++i) {
    const float target = len.back() * float(i) / float(n);
    while (k + 1 < dense.size() && len[k] < target) ++k;
    const float seg = len[k] - len[k - 1];
    const float t = seg > 0 ? clamp((target - len[k - 1]) / seg, 0.0f, 1.0f) : 0.0f;
    out.push_back({lerp(dense[k - 1].x, dense[k].x, t), lerp(dense[k - 1].y, dense[k].y, t)});
  }
  return out;
}

// A fin on the dorsal (side = +1) or ventral (-1) midline. The root runs along
// the body surface from x0 to x1, just inside it; `outline` gives the fin's
// edge as (x, height above the root) from (x0, 0) round to (x1, 0).
Mesh make_median_fin(std::uint32_t part, float side, float x0, float x1, const std::vector<Vec2f>& outline, int na,
                     int nb, Vec3f color) {
  const std::vector<Vec2f> edge = resample_outline(outline, na);
  return make_sheet(
      part, na, nb,
      [&](float a, float b) {
        const int i = int(std::lround(a * float(na)));
        const float xr = lerp(x0, x1, a);
        const float surface = side * (half_depth(xr) * 0.96f);
        const Vec3f root = {xr, surface, 0};
        const Vec3f tip = {edge[std::size_t(i)].x, surface + side * edge[std::size_t(i)].y, 0};
        return lerp(root, tip, b);
      },
      color);
}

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

// Pectoral fin on the left (side = +1, +z) or right flank: a short sickle
// whose root is an oblique chord on the body surface behind the gill cover,
// lying back along the body and opened 25 degrees away from it. `axis`
// receives where its fin axis runs.
Mesh make_pectoral_fin(std::uint32_t part, float side, int na, int nb, FinAxis& axis) {
  const float xa = 0.235f, ya = 0.008f, xb = 0.258f, yb = -0.022f;
  const Vec3f r0 = {xa, ya, side * 0.97f * surface_z(xa, ya)}, r1 = {xb, yb, side * 0.97f * surface_z(xb, yb)};
  const Vec3f chord = normalize(r1 - r0);
  const float open = radians(25);
  Vec3f span = normalize(Vec3f{std::cos(open), 0.12f, side * std::sin(open)});
  span = normalize(span - chord * dot(span, chord));
  const float lr = distance(r0, r1);
  const std::vector<Vec2f> edge = resample_outline(
      {{0, 0}, {-0.006f, 0.045f}, {0.0f, 0.11f}, {0.012f, 0.155f}, {0.024f, 0.11f}, {lr, 0.03f}, {lr, 0}}, na);
  const Vec3f root = lerp(r0, r1, 0.5f);
  axis.root = root;
  axis.tip = r0 + chord * 0.012f + span * 0.155f;  // the outline's tip
  axis.reference = chord;
  axis.hinge = {0, 1, 0};
  axis.side = side;
  return make_sheet(
      part, na, nb,
      [&](float a, float b) {
        const Vec2f e = edge[std::size_t(std::lround(a * float(na)))];
        return lerp(lerp(r0, r1, a), r0 + chord * e.x + span * e.y, b);
      },
      Vec3f{0.02f, 0.03f, 0.06f});
}

// Eye: a sphere sunk a third into the head, black pupil in a pale golden iris.
Mesh make_eye(std::uint32_t part, float side, int res) {
  const float x = 0.075f, y = 0.014f, r = 0.017f;
  const Vec3f centre = {x, y, side * (surface_z(x, y) - 0.35f * r)};
  const Vec3f outward = normalize(Vec3f{-0.25f, 0.05f, side});
  Mesh m = make_uv_sphere(centre, r, res, part);
  for (const Vec3f& n : m.normals) {
    const float facing = dot(n, outward);
    m.colors.push_back(facing > 0.8f ? Vec3f{0.004f, 0.004f, 0.005f}
                                     : (facing > 0.55f ? Vec3f{0.45f, 0.38f, 0.18f} : Vec3f{0.3f, 0.32f, 0.34f}));
  }
  return m;
}

Mesh make_body(int rings, int around) {
  Mesh m;
  m.positions.push_back({0, 0, 0});  // snout tip
  for (int i = 1; i <= rings; ++i) {
    // Cosine spacing: dense at the snout and the peduncle, where the shape changes fastest.
    const float x = kPeduncle * 0.5f * (1 - std::cos(kPi * float(i) / float(rings)));
    const float h = half_depth(x), w = half_width(x);
    for (int j = 0; j < around; ++j) {
      const float th = 2 * kPi * float(j) / float(around);
      m.positions.push_back({x, h * signed_pow(std::sin(th), 2 / kSection), w * signed_pow(std::cos(th), 2 / kSection)});
    }
  }
  m.positions.push_back({kPeduncle + 0.004f, 0, 0});  // tail cap, inside the caudal fin root
  const auto tail = std::uint32_t(m.positions.size() - 1);
  auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * around + (j % around)); };
  // Counter-clockwise seen from outside (x runs from the snout to the tail,
  // the angle from +z toward +y).
  for (int j = 0; j < around; ++j) m.indices.insert(m.indices.end(), {0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j)
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1), ring(i, j),
                                         ring(i + 1, j), ring(i + 1, j + 1)});
  for (int j = 0; j < around; ++j) m.indices.insert(m.indices.end(), {tail, ring(rings, j + 1), ring(rings, j)});
  m.normals = compute_normals(m.positions, m.indices);
  for (const Vec3f& p : m.positions) {
    const float h = std::max(half_depth(p.x), 1e-4f);
    m.colors.push_back(body_color(p.x, p.y / h));
  }
  m.triangle_part.assign(m.indices.size() / 3, kBody);
  return m;
}

}  // namespace

FishModel make_tuna(const TunaParams& params) {
  if (!(params.length > 0)) throw std::invalid_argument("tuna length must be positive");
  if (params.rings < 8 || params.ring_vertices < 8)
    throw std::invalid_argument("tuna resolution too low: need at least 8 rings of 8 vertices");
  const int fin_res = std::max(4, params.rings / 10);
  const Vec3f dark_fin = {0.015f, 0.025f, 0.05f}, yellow = {0.75f, 0.55f, 0.04f};

  FishModel model;
  Mesh& mesh = model.mesh;
  mesh = make_body(params.rings, params.ring_vertices);
  mesh.parts.resize(kPartCount);
  const char* names[kPartCount] = {"body", "eye_left", "eye_right", "dorsal_fin_1", "dorsal_fin_2", "anal_fin",
                                   "finlets_dorsal", "finlets_ventral", "caudal_fin", "pectoral_fin_left",
                                   "pectoral_fin_right"};
  for (std::uint32_t p = 0; p < kPartCount; ++p)
    mesh.parts[p] = {names[p], p == kBody ? kSkin : (p == kEyeLeft || p == kEyeRight ? kEye : kFin)};
  // The sub-meshes carry part ids of the combined mesh.
  auto add = [&](const Mesh& piece) { append_geometry(mesh, piece); };
  add(make_eye(kEyeLeft, 1, std::max(8, params.ring_vertices / 4)));
  add(make_eye(kEyeRight, -1, std::max(8, params.ring_vertices / 4)));
  // First dorsal: low, triangular, folding into a groove (fin heights from photographs).
  add(make_median_fin(kDorsal1, 1, 0.31f, 0.45f, {{0.31f, 0}, {0.335f, 0.05f}, {0.36f, 0.065f}, {0.40f, 0.03f}, {0.45f, 0}},
                      fin_res, fin_res / 2, dark_fin));
  // Second dorsal and anal: tall, sickle-shaped, swept back.
  const std::vector<Vec2f> sickle = {{0.53f, 0}, {0.55f, 0.05f}, {0.585f, 0.09f}, {0.60f, 0.095f}, {0.595f, 0.06f},
                                     {0.60f, 0.02f}, {0.61f, 0}};
  add(make_median_fin(kDorsal2, 1, 0.53f, 0.61f, sickle, fin_res, fin_res / 2, Vec3f{0.06f, 0.05f, 0.03f}));
  std::vector<Vec2f> anal = sickle;
  for (Vec2f& p : anal) p.x += 0.04f, p.y *= 0.85f;
  add(make_median_fin(kAnal, -1, 0.57f, 0.65f, anal, fin_res, fin_res / 2, Vec3f{0.25f, 0.25f, 0.26f}));
  // Finlets: 9 dorsal and 8 ventral, small yellow flaps pointing back (Collette & Nauen 1983).
  for (int k = 0; k < 9; ++k) {
    const float x0 = 0.645f + 0.026f * float(k), hgt = 0.022f - 0.0012f * float(k);
    add(make_median_fin(kFinletsDorsal, 1, x0, x0 + 0.012f,
                        {{x0, 0}, {x0 + 0.012f, hgt}, {x0 + 0.02f, hgt * 0.8f}, {x0 + 0.012f, 0}}, 4, 2, yellow));
  }
  for (int k = 0; k < 8; ++k) {
    const float x0 = 0.67f + 0.026f * float(k), hgt = 0.02f - 0.0012f * float(k);
    add(make_median_fin(kFinletsVentral, -1, x0, x0 + 0.012f,
                        {{x0, 0}, {x0 + 0.012f, hgt}, {x0 + 0.02f, hgt * 0.8f}, {x0 + 0.012f, 0}}, 4, 2, yellow));
  }
  add(make_caudal_fin(2 * fin_res, fin_res / 2, dark_fin));
  FinAxis left{.part = names[kPectoralLeft], .kind = FinKind::pectoral},
      right{.part = names[kPectoralRight], .kind = FinKind::pectoral};
  add(make_pectoral_fin(kPectoralLeft, 1, fin_res, fin_res / 2, left));
  add(make_pectoral_fin(kPectoralRight, -1, fin_res, fin_res / 2, right));

  // Fish space: centre the body on the origin, scale to the requested length.
  const float L = params.length;
  for (Vec3f& p : mesh.positions) p = Vec3f{p.x - 0.5f, p.y, p.z} * L;
  for (FinAxis* fin : {&left, &right}) {
    fin->root = Vec3f{fin->root.x - 0.5f, fin->root.y, fin->root.z} * L;
    fin->tip = Vec3f{fin->tip.x - 0.5f, fin->tip.y, fin->tip.z} * L;
    model.fins.push_back(*fin);
  }
  model.axis_start = Vec3f{-kAxisLead - 0.5f, 0, 0} * L;
  model.axis_end = Vec3f{0.5f, 0, 0} * L;
  model.length = L;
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
