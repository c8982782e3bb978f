#include "fish/procedural.h"

#include "fish/fins.h"
#include "fish/skin.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::fish {
namespace {

float signed_pow(float v, float e) { return std::copysign(std::pow(std::abs(v), e), v); }

}  // namespace

void check(const SpeciesParams& params, const char* species) {
  if (!(params.length > 0)) throw std::invalid_argument(std::string(species) + " length must be positive");
  if (params.rings < 8 || params.ring_vertices < 8)
    throw std::invalid_argument(std::string(species) + " resolution too low: need at least 8 rings of 8 vertices");
}

float profile(float u, float a, float b) {
  const float peak_u = a / (a + b);
  const float peak = std::pow(peak_u, a) * std::pow(1 - peak_u, b);
  return std::pow(clamp(u, 0.0f, 1.0f), a) * std::pow(clamp(1 - u, 0.0f, 1.0f), b) / peak;
}

float surface_z(const BodyPlan& plan, float x, float y) {
  const float h = plan.half_depth(x);
  const float r = clamp(std::abs(plan.mid ? y - plan.mid(x) : y) / h, 0.0f, 1.0f);
  return plan.half_width(x) * std::pow(1 - std::pow(r, plan.section), 1 / plan.section);
}

Mesh make_body(const BodyPlan& plan, int rings, int around, std::uint32_t part) {
  Mesh m;
  m.positions.push_back({0, plan.centre(0), 0});  // snout tip
  for (int i = 1; i <= rings; ++i) {
    // Cosine spacing: dense at the snout and the peduncle, where the shape changes fastest.
    const float x = plan.peduncle * 0.5f * (1 - std::cos(kPi * float(i) / float(rings)));
    const float h = plan.half_depth(x), w = plan.half_width(x);
    for (int j = 0; j < around; ++j) {
      const float th = 2 * kPi * float(j) / float(around);
      const float y = h * signed_pow(std::sin(th), 2 / plan.section);
      m.positions.push_back({x, plan.mid ? plan.mid(x) + y : y, w * signed_pow(std::cos(th), 2 / plan.section)});
    }
  }
  // The tail cap, inside the caudal fin root.
  m.positions.push_back({plan.peduncle + 0.004f, plan.centre(plan.peduncle), 0});
  const auto tail = std::uint32_t(m.positions.size() - 1);
  auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * around + (j % around)); };
  // Counter-clockwise seen from outside (x runs from the snout to the tail,
  // the angle from +z toward +y).
  for (int j = 0; j < around; ++j) m.indices.insert(m.indices.end(), {0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j)
      m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1), ring(i, j), ring(i + 1, j),
                                         ring(i + 1, j + 1)});
  for (int j = 0; j < around; ++j) m.indices.insert(m.indices.end(), {tail, ring(rings, j + 1), ring(rings, j)});
  m.normals = compute_normals(m.positions, m.indices);
  for (const Vec3f& p : m.positions) {
    const float h = std::max(plan.half_depth(p.x), 1e-4f);
    m.colors.push_back(plan.color(p.x, (plan.mid ? p.y - plan.mid(p.x) : p.y) / h));
  }
  m.triangle_part.assign(m.indices.size() / 3, part);
  return m;
}

Mesh make_sheet(std::uint32_t part, int na, int nb, const std::function<Vec3f(float, float)>& f, Vec3f color) {
  Mesh m;
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb; ++j) m.positions.push_back(f(float(i) / float(na), float(j) / float(nb)));
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      const auto v = std::uint32_t(i * (nb + 1) + j), w = v + std::uint32_t(nb + 1);
      // Where the sheet narrows to a point (a fin's ends) a quad's half has no
      // area (to rounding, in body lengths): left out.
      for (const std::array<std::uint32_t, 3> t : {std::array{v, w, w + 1}, std::array{v, w + 1, v + 1}}) {
        const Vec3f a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
        if (length(cross(b - a, c - a)) > 1e-10f) m.indices.insert(m.indices.end(), t.begin(), t.end());
      }
    }
  m.normals = compute_normals(m.positions, m.indices);
  m.colors.assign(m.positions.size(), color);
  m.triangle_part.assign(m.indices.size() / 3, part);
  // The sheet's own coordinates: arc length along its first edge (b = 0), and b.
  std::vector<float> along(std::size_t(na) + 1, 0);
  for (int i = 1; i <= na; ++i)
    along[std::size_t(i)] = along[std::size_t(i) - 1] + distance(m.positions[std::size_t((i - 1) * (nb + 1))],
                                                                 m.positions[std::size_t(i * (nb + 1))]);
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb; ++j) m.uvs2.push_back({along[std::size_t(i)], float(j) / float(nb)});
  return m;
}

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

namespace {

// A fin standing off the body from x0 to x1, its root just inside the
// surface: along y (over the back or belly) or along z (off a flat fish's edge).
Mesh make_fin_along(const BodyPlan& plan, std::uint32_t part, float side, float x0, float x1,
                    const std::vector<Vec2f>& outline, int na, int nb, Vec3f color, bool along_z) {
  const std::vector<Vec2f> edge = resample_outline(outline, na);
  return make_sheet(
      part, na, nb,
      [&](float a, float b) {
        const int i = int(std::lround(a * float(na)));
        const float xr = lerp(x0, x1, a);
        const float surface = side * ((along_z ? plan.half_width(xr) : plan.half_depth(xr)) * 0.96f);
        const Vec3f root = {xr, surface, 0};
        const Vec3f tip = {edge[std::size_t(i)].x, surface + side * edge[std::size_t(i)].y, 0};
        const Vec3f p = lerp(root, tip, b);
        return along_z ? Vec3f{p.x, 0, p.y} : p;
      },
      color);
}

}  // namespace

Mesh make_median_fin(const BodyPlan& plan, std::uint32_t part, float side, float x0, float x1,
                     const std::vector<Vec2f>& outline, int na, int nb, Vec3f color) {
  return make_fin_along(plan, part, side, x0, x1, outline, na, nb, color, false);
}

Mesh make_edge_fin(const BodyPlan& plan, std::uint32_t part, float side, float x0, float x1,
                   const std::vector<Vec2f>& outline, int na, int nb, Vec3f color) {
  return make_fin_along(plan, part, side, x0, x1, outline, na, nb, color, true);
}

Mesh make_paired_fin(const BodyPlan& plan, std::uint32_t part, float side, const PairedFinShape& shape, int na, int nb,
                     Vec3f color, FinAxis& axis) {
  const Vec3f r0 = {shape.xa, shape.ya, side * 0.97f * surface_z(plan, shape.xa, shape.ya)},
              r1 = {shape.xb, shape.yb, side * 0.97f * surface_z(plan, shape.xb, shape.yb)};
  const Vec3f chord = normalize(r1 - r0);
  const float open = radians(shape.open_deg);
  Vec3f span = normalize(Vec3f{std::cos(open), shape.lift, side * std::sin(open)});
  span = normalize(span - chord * dot(span, chord));
  const std::vector<Vec2f> points = shape.outline(distance(r0, r1));
  const std::vector<Vec2f> edge = resample_outline(points, na);
  axis.root = lerp(r0, r1, 0.5f);
  axis.tip = r0 + chord * points.at(shape.tip).x + span * points.at(shape.tip).y;  // the outline's tip
  axis.reference = chord;
  axis.hinge = {0, 1, 0};
  axis.side = side;
  return make_sheet(
      part, na, nb,
      [&](float a, float b) {
        const Vec2f e = edge[std::size_t(std::lround(a * float(na)))];
        return lerp(lerp(r0, r1, a), r0 + chord * e.x + span * e.y, b);
      },
      color);
}

Mesh make_eye(const BodyPlan& plan, std::uint32_t part, float side, float x, float y, float r, int res, Vec3f iris) {
  const Vec3f centre = {x, y, side * (surface_z(plan, x, y) - 0.35f * r)};
  return make_eye_at(part, centre, r, normalize(Vec3f{-0.25f, 0.05f, side}), res, iris);
}

Mesh make_eye_at(std::uint32_t part, Vec3f centre, float r, Vec3f outward, int res, Vec3f iris) {
  Mesh m = make_uv_sphere(centre, r, res, part);
  // The eye pattern (fish/skin.h) paints the pupil, the iris and the rim by
  // how far a point faces outward: the second uvs, interpolated per pixel,
  // draw round edges where the vertices are few.
  for (const Vec3f& n : m.normals) {
    m.colors.push_back(iris);
    m.uvs2.push_back({dot(n, outward), 0});
  }
  // The cornea: a clear shell bulging in front of the pupil, its front
  // alone (a ray inside it meets the eyeball; behind, it would lie inside the
  // head). Inside and outside are told by its normals, so it needs no back.
  const Vec3f cornea_centre = centre + outward * (0.12f * r);
  const Mesh cornea = make_uv_sphere(cornea_centre, 1.06f * r, res, part + 1);
  std::vector<bool> front(triangle_count(cornea));
  for (std::size_t t = 0; t < front.size(); ++t) {
    float facing = 1;
    for (int k = 0; k < 3; ++k)
      facing = std::min(facing, dot(cornea.normals[cornea.indices[3 * t + std::size_t(k)]], outward));
    front[t] = facing > 0;
  }
  append_geometry(m, keep_triangles(cornea, front));
  return m;
}

Mesh make_tail(std::uint32_t part, const TailShape& t, int na, int nb, Vec3f color) {
  return make_sheet(
      part, na, nb,
      [&](float a, float b) {
        const float s = 2 * a - 1, m = std::abs(s);
        const Vec3f lead = {t.root + t.lead * t.reach * std::pow(m, t.lead_exp), t.span * s, 0};
        const Vec3f trail = {t.root + t.middle + (t.reach - t.middle) * std::pow(m, t.trail_exp),
                             t.tip_span * t.span * s, 0};
        const Vec3f p = lerp(lead, trail, b);
        return t.horizontal ? Vec3f{p.x, 0, p.y} : p;
      },
      color);
}

std::vector<Material> fish_materials(float skin_roughness, float coat, float fin_transmission) {
  return {
      {.name = "skin",
       .base_color = {1, 1, 1},
       .roughness = skin_roughness,
       .specular = 0.5f,
       .iridescence_ior = kSilveringFilmIor,
       .iridescence_thickness_min = 90,
       .iridescence_thickness_max = 260,
       .coat = coat,
       .coat_roughness = 0.25f},
      // The fin membrane passes a warmer light than it reflects (the
      // blood and the pigment cells it crosses).
      {.name = "fin",
       .base_color = {1, 1, 1},
       .roughness = 0.5f,
       .specular = 0.4f,
       .transmission = fin_transmission,
       .transmission_color = {1.0f, 0.85f, 0.7f}},
      // The eyeball under the cornea: its iris a little reflective, as fish irises are.
      {.name = "eye", .base_color = {1, 1, 1}, .metallic = 0.3f, .roughness = 0.35f, .specular = 0.5f},
      {.name = "cornea", .base_color = {1, 1, 1}, .roughness = 0.04f, .refraction_ior = kCorneaIor},
  };
}

SpeciesBuilder::SpeciesBuilder(const BodyPlan& plan, const SpeciesParams& params, std::vector<Material> materials)
    : plan_(plan), params_(params), fin_res_(std::max(4, params.rings / 10)) {
  model_.materials = std::move(materials);
}

std::uint32_t SpeciesBuilder::eye_parts(const std::string& name) {
  const std::uint32_t eye = part(name, kEye);
  part(name + "_cornea", kCornea);
  return eye;
}

std::uint32_t SpeciesBuilder::part(const std::string& name, std::uint32_t material) {
  model_.mesh.parts.push_back({name, material});
  return std::uint32_t(model_.mesh.parts.size() - 1);
}

void SpeciesBuilder::add(const Mesh& piece) { append_geometry(model_.mesh, piece); }

void SpeciesBuilder::paired_fins(const std::string& name, std::uint32_t material, FinKind kind,
                                 const PairedFinShape& shape, int na, int nb, Vec3f color) {
  for (const auto& [suffix, side] : {std::pair{"_left", 1.0f}, {"_right", -1.0f}}) {
    FinAxis axis{.part = name + suffix, .kind = kind};
    add(make_paired_fin(plan_, part(axis.part, material), side, shape, na, nb, color, axis));
    model_.fins.push_back(axis);
  }
}

void SpeciesBuilder::moving_fin(std::uint32_t part, FinKind kind) { moving_.push_back({part, kind}); }

FishModel SpeciesBuilder::finish(float axis_lead) {
  model_.materials[kSkin].metallic = skin_.silver;
  model_.materials[kSkin].iridescence = skin_.silver > 0 ? 0.5f : 0.0f;  // a tint over a colourless mirror
  model_.materials[kSkin].pattern = make_skin_pattern(plan_, skin_);
  model_.materials[kFin].pattern = make_fin_pattern(fins_);
  model_.materials[kEye].pattern = make_eye_pattern();
  to_fish_space(model_, params_.length, axis_lead);
  const Mesh& mesh = model_.mesh;
  for (FinAxis& fin : model_.fins) fin.vertices = part_vertices(mesh, fin.part);
  for (const auto& [part, kind] : moving_)
    model_.fins.push_back(
        fit_fin_axis(model_, kind, part_vertices(mesh, mesh.parts[part].name), mesh.parts[part].name));
  validate_mesh(model_.mesh);
  return std::move(model_);
}

void to_fish_space(FishModel& model, float length, float axis_lead) {
  const float L = length;
  // The side view as texture space, the same for both flanks and the fins:
  // u from the snout (0) to the tail (1), v down from the top (0.5 at the
  // axis), one scale for both, so a painter paints one picture of the fish.
  model.mesh.uvs.clear();
  for (const Vec3f& p : model.mesh.positions) model.mesh.uvs.push_back({p.x, 0.5f - p.y});
  auto place = [&](Vec3f p) { return Vec3f{p.x - 0.5f, p.y, p.z} * L; };
  for (Vec3f& p : model.mesh.positions) p = place(p);
  for (FinAxis& fin : model.fins) fin.root = place(fin.root), fin.tip = place(fin.tip);
  model.axis_start = Vec3f{-axis_lead - 0.5f, 0, 0} * L;
  model.axis_end = Vec3f{0.5f, 0, 0} * L;
  model.length = L;
}

}  // namespace finray::fish
