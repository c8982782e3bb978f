#include "fish/photo_parts.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "fish/species.h"

namespace finray::fish {
namespace {

constexpr float kFinCell = 0.012f;   // a fin sheet's grid, in body lengths (it bends with its axis)
constexpr float kRootDepth = 0.35f;  // a fin's sheet reaches this share of the half-depth into the body

// A fin's sheet: a grid over its box, reaching into the body to its root,
// in body-plan coordinates; only the cells its pixels (or the body's) touch.
Mesh fin_sheet(const Silhouette& s, const SilhouetteFin& fin, std::uint32_t part, float px_per_length,
               const std::function<Vec3f(float, float)>& to_plan) {
  cv::Rect box = fin.box;
  const int cols = std::max(1, box.width);
  float reach_lo = float(box.y), reach_hi = float(box.y + box.height);
  for (int x = box.x; x < box.x + cols; ++x) {
    const float c = s.centre(float(x)), h = s.half_depth(float(x));
    if (fin.kind == FinKind::dorsal) reach_hi = std::max(reach_hi, c - (1 - kRootDepth) * h);
    if (fin.kind == FinKind::anal || fin.kind == FinKind::pelvic)
      reach_lo = std::min(reach_lo, c + (1 - kRootDepth) * h);
  }
  float x_lo = float(box.x);
  if (fin.kind == FinKind::caudal) x_lo = std::min(x_lo, float(s.peduncle) - 0.02f * px_per_length);
  const float x_hi = float(box.x + box.width), w = x_hi - x_lo, hgt = reach_hi - reach_lo;
  const float cell = std::max(2.0f, kFinCell * px_per_length);
  const int na = std::max(2, int(std::ceil(w / cell))), nb = std::max(2, int(std::ceil(hgt / cell)));
  cv::Mat1b touch;
  cv::dilate(fin.mask | s.body, touch, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::Mat1i sum;
  cv::integral(touch, sum, CV_32S);
  auto covered = [&](float ax, float ay, float bx, float by) {
    const int x0 = std::clamp(int(std::floor(ax)), 0, touch.cols), x1 = std::clamp(int(std::ceil(bx)), 0, touch.cols);
    const int y0 = std::clamp(int(std::floor(ay)), 0, touch.rows), y1 = std::clamp(int(std::ceil(by)), 0, touch.rows);
    return x1 > x0 && y1 > y0 && sum(y1, x1) - sum(y0, x1) - sum(y1, x0) + sum(y0, x0) > 0;
  };
  Mesh m =
      make_sheet(part, na, nb, [&](float a, float b) { return to_plan(x_lo + a * w, reach_lo + b * hgt); }, {1, 1, 1});
  std::vector<bool> keep(triangle_count(m));
  for (std::size_t t = 0; t < keep.size(); ++t) {
    float ax = 1e30f, ay = 1e30f, bx = -1e30f, by = -1e30f;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = m.indices[3 * t + std::size_t(k)];
      const int i = int(v) / (nb + 1), j = int(v) % (nb + 1);
      const float px = x_lo + float(i) / float(na) * w, py = reach_lo + float(j) / float(nb) * hgt;
      ax = std::min(ax, px), bx = std::max(bx, px), ay = std::min(ay, py), by = std::max(by, py);
    }
    keep[t] = covered(ax, ay, bx, by);
  }
  return keep_triangles(m, keep);
}

// A paired fin's sheet, made in the midplane, turned out to its side about
// its root (its top, inside the belly) by `splay`, and moved off the midplane.
void splay(Mesh& sheet, float side, const BodyPlan& plan, float splay_deg) {
  float root = -1e30f;
  for (const Vec3f& p : sheet.positions) root = std::max(root, p.y);
  const float a = radians(splay_deg);
  for (Vec3f& p : sheet.positions) {
    const float d = root - p.y;
    p = {p.x, root - d * std::cos(a), side * (0.5f * plan.half_width(p.x) + d * std::sin(a))};
  }
  sheet.normals = compute_normals(sheet.positions, sheet.indices);
}

}  // namespace

void add_photo_fins(FishModel& model, const Silhouette& s, const PlanSpace& space, const BodyPlan& plan, bool flukes,
                    std::vector<NamedFinPart>& fins, PhotoReport& report) {
  Mesh& mesh = model.mesh;
  int count[5] = {}, seen[5] = {};
  for (const SilhouetteFin& f : s.fins) count[int(f.kind)] += reported_fin(f, flukes);
  auto to_plan = [&](float x, float y) { return space.to_plan(x, y); };
  auto part = [&](const std::string& name) {
    mesh.parts.push_back({name, kPhotoFin});
    return std::uint32_t(mesh.parts.size() - 1);
  };
  std::optional<std::uint32_t> fringe;
  const float m_per_px = 1.0f / space.length;  // body lengths, scaled to metres by the caller
  int colour = 0;                              // in the parts picture, in the order parts_picture gives
  for (const SilhouetteFin& f : s.fins) {
    if (flukes && f.kind == FinKind::caudal) continue;
    if (!f.moving) {
      if (!fringe) fringe = part("fin_fringe");
      append_geometry(mesh, fin_sheet(s, f, *fringe, space.length, to_plan));
      continue;
    }
    std::string name = std::string(name_of(f.kind)) + "_fin";
    if (count[int(f.kind)] > 1) name.append("_").append(std::to_string(++seen[int(f.kind)]));
    report.fins.push_back({f.kind, name, float(f.area) * m_per_px * m_per_px, false, colour++});
    if (f.kind != FinKind::pelvic) {
      append_geometry(mesh, fin_sheet(s, f, part(name), space.length, to_plan));
      fins.push_back({name, f.kind, 0});
      continue;
    }
    for (float side : {1.0f, -1.0f}) {
      const std::string paired = name + (side > 0 ? "_left" : "_right");
      Mesh sheet = fin_sheet(s, f, part(paired), space.length, to_plan);
      splay(sheet, side, plan, 20);
      append_geometry(mesh, sheet);
      fins.push_back({paired, f.kind, side});
    }
  }
}

PhotoTexture parts_picture(const PhotoTexture& texture, const Silhouette& s, double k, bool flukes) {
  // Each pixel of the silhouette's frame: 0 off the fish, 1 the body, 2 a
  // fringe, 3 + n the n-th reported fin.
  cv::Mat1i label(s.fish.size(), 0);
  label.setTo(1, s.fish);
  int n = 0;
  for (const SilhouetteFin& f : s.fins) label.setTo(reported_fin(f, flukes) ? 3 + n++ : f.moving ? 1 : 2, f.mask);
  PhotoTexture out{texture.width, texture.height, texture.rgb, std::vector<float>(texture.rgb.size(), 1.0f)};
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u) {
      const int x = std::clamp(int((u + 0.5) / k), 0, label.cols - 1),
                y = std::clamp(int((v + 0.5) / k), 0, label.rows - 1);
      Vec3f& c = out.rgb[std::size_t(v) * std::size_t(out.width) + std::size_t(u)];
      const int l = label(y, x);
      if (l == 0) c = Vec3f{0.8f, 0.8f, 0.8f};
      if (l == 2) c = kPhotoFringeColour.rgb;
      if (l >= 3) c = kPhotoPartColours[(l - 3) % kPhotoPartColourCount].rgb;
    }
  return out;
}

Silhouette flukes_seen_edge_on(const Silhouette& side) {
  Silhouette s = side;
  const TailShape t = dolphin_flukes();
  const float reach = (1 - t.root) / kDolphinPeduncle * float(s.peduncle - s.snout);
  if (float(s.tail - s.peduncle) < 0.5f * reach) tail_into_body(s);
  return s;
}

float add_flukes(FishModel& model, const BodyPlan& plan, const Silhouette* top, const TopSpace& ts, Vec3f colour,
                 PhotoReport& report) {
  Mesh& mesh = model.mesh;
  const auto part = std::uint32_t(mesh.parts.size());
  const SilhouetteFin* caudal = nullptr;
  if (top)
    for (const SilhouetteFin& f : top->fins)
      if (!caudal && f.kind == FinKind::caudal) caudal = &f;
  Mesh sheet;
  float fork = 0, area = 0;
  if (caudal) {
    // Seen from above: the top view's own, on the body's centre line.
    mesh.parts.push_back({"flukes", kPhotoFin});
    sheet = fin_sheet(*top, *caudal, part, 1 / ts.plan_per_px, [&](float x, float y) {
      const Vec2f p = ts.to_plan(x, y);
      return Vec3f{p.x, plan.centre(std::min(p.x, plan.peduncle)), p.y};
    });
    fork = ts.to_plan(top->fork + 1, 0).x;
    area = float(caudal->area) * ts.plan_per_px * ts.plan_per_px;
  } else {
    // The procedural dolphin's, its body's length made this one's.
    TailShape t = dolphin_flukes();
    const float k = plan.peduncle / kDolphinPeduncle;
    t.root = plan.peduncle - (kDolphinPeduncle - t.root) * k;
    t.span *= k, t.reach *= k, t.middle *= k;
    mesh.parts.push_back({"flukes", kPhotoAddedFin});
    sheet = make_tail(part, t, 24, 6, colour);
    fork = t.root + t.middle;
    for (std::size_t i = 0; i + 2 < sheet.indices.size(); i += 3) {
      const Vec3f a = sheet.positions[sheet.indices[i]], b = sheet.positions[sheet.indices[i + 1]],
                  c = sheet.positions[sheet.indices[i + 2]];
      area += 0.5f * length(cross(b - a, c - a));
    }
  }
  append_geometry(mesh, sheet);
  report.fins.push_back({FinKind::caudal, "flukes", area, caudal == nullptr});
  return fork;
}

namespace {

// A cetacean's flippers: the procedural dolphin's, its length and depth made this body's.
PairedFinShape flippers(const BodyPlan& plan) {
  PairedFinShape f = dolphin_flippers();
  const float k = plan.peduncle / kDolphinPeduncle, q = plan.half_depth(f.xa * k) / dolphin_half_depth(f.xa);
  f.xa *= k, f.xb *= k;
  f.ya = plan.centre(f.xa) + f.ya * q, f.yb = plan.centre(f.xb) + f.yb * q;
  f.outline = [base = f.outline, k, q](float chord) {
    std::vector<Vec2f> points = base(chord / k);
    for (Vec2f& p : points) p = {p.x * k, p.y * q};
    return points;
  };
  return f;
}

// The added pectorals: behind the gill cover, low on the flank, as a
// fusiform fish's are, a quarter of the way back, reaching the body's
// half-depth there; an elongate fish's head is shorter (an eel's is an
// eighth of its length); a cetacean's are its flippers.
PairedFinShape pectorals(const BodyPlan& plan, BodyShape shape, bool flukes) {
  if (flukes) return flippers(plan);
  const float xa = (shape == BodyShape::elongate ? 0.12f : 0.27f) * plan.peduncle, xb = xa + 0.025f * plan.peduncle,
              span = plan.half_depth(xa);
  return {.xa = xa,
          .ya = plan.centre(xa) - 0.15f * span,
          .xb = xb,
          .yb = plan.centre(xb) - 0.45f * plan.half_depth(xb),
          .open_deg = 25,
          .lift = 0.05f,
          .outline =
              [span](float chord) {
                return std::vector<Vec2f>{{0, 0},
                                          {-0.1f * span, 0.35f * span},
                                          {0, 0.8f * span},
                                          {0.15f * span, span},
                                          {0.35f * span, 0.85f * span},
                                          {chord, 0.25f * span},
                                          {chord, 0}};
              },
          .tip = 3};
}

}  // namespace

void add_pectorals(FishModel& model, const BodyPlan& plan, BodyShape body_shape, bool flukes, Vec3f colour) {
  const PairedFinShape shape = pectorals(plan, body_shape, flukes);
  for (float side : {1.0f, -1.0f}) {
    FinAxis axis{.part = side > 0 ? "pectoral_fin_left" : "pectoral_fin_right", .kind = FinKind::pectoral};
    const auto part = std::uint32_t(model.mesh.parts.size());
    model.mesh.parts.push_back({axis.part, kPhotoAddedFin});
    append_geometry(model.mesh, make_paired_fin(plan, part, side, shape, 12, 6, colour, axis));
    model.fins.push_back(axis);
  }
}

Vec3f pectoral_colour(const PhotoTexture& t, const BodyPlan& plan, BodyShape shape, bool flukes, const PlanSpace& space,
                      float k) {
  // The fin laid back against the flank: from its base back by its span,
  // between its base's ends.
  const PairedFinShape at = pectorals(plan, shape, flukes);
  float span = 0;
  for (const Vec2f& p : at.outline(at.xb - at.xa)) span = std::max(span, p.y);
  const Vec2f from = space.to_canonical({at.xa, std::max(at.ya, at.yb), 0}),
              to = space.to_canonical({at.xa + span, std::min(at.ya, at.yb), 0});
  Vec3d sum;
  double n = 0;
  for (int y = int(from.y * k); y <= int(to.y * k); ++y)
    for (int x = int(from.x * k); x <= int(to.x * k); ++x) {
      if (x < 0 || y < 0 || x >= t.width || y >= t.height) continue;
      const std::size_t i = std::size_t(y) * std::size_t(t.width) + std::size_t(x);
      if (t.alpha[i] > 0.5f) sum += to_double(t.rgb[i]), n += 1;
    }
  return n > 0 ? to_float(sum / n) : Vec3f{0.5f, 0.5f, 0.5f};
}

Vec3f fin_colour(const PhotoTexture& t, const Silhouette& s, float k) {
  Vec3d sum;
  double n = 0;
  for (const SilhouetteFin& f : s.fins)
    for (int y = f.box.y; y < f.box.y + f.box.height; ++y)
      for (int x = f.box.x; x < f.box.x + f.box.width; ++x)
        if (f.mask(y, x)) {
          const int tx = std::min(t.width - 1, int(float(x) * k)), ty = std::min(t.height - 1, int(float(y) * k));
          sum += to_double(t.rgb[std::size_t(ty) * std::size_t(t.width) + std::size_t(tx)]), n += 1;
        }
  if (n > 0) return to_float(sum / n);
  Vec3d body;
  for (const Vec3f& c : t.rgb) body += to_double(c);
  return to_float(body / double(std::max<std::size_t>(t.rgb.size(), 1))) * 0.7f;
}

}  // namespace finray::fish
