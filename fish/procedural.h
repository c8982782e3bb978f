// The building blocks of the procedural species (tuna.cpp, squirrelfish.cpp):
// a body of superellipse cross-sections along its length, and fins, eyes and
// sheets placed on its surface. Body-plan space: snout at x = 0, the caudal
// tips near x = 1 (body lengths), dorsal +y, left side +z.
#pragma once

#include <functional>
#include <vector>

#include "fish/fish_model.h"
#include "fish/skin_look.h"

namespace finray::fish {

// The size and resolution of a procedural fish.
struct SpeciesParams {
  float length = 1.0f;     // snout to caudal tips, metres
  int rings = 160;         // body cross-sections, snout to peduncle
  int ring_vertices = 64;  // vertices around each cross-section
};
// Throws std::invalid_argument naming `species` for a non-positive length or too few rings.
void check(const SpeciesParams& params, const char* species);

// The body proper, from the snout (x = 0) to the end of the peduncle.
struct BodyPlan {
  float peduncle = 0.88f;                               // where the body proper ends (the caudal fin's root)
  float section = 2.2f;                                 // superellipse exponent of the cross-section (2: an ellipse)
  std::function<float(float x)> half_depth;             // half the body's height at x
  std::function<float(float x)> half_width;             // half its width
  std::function<Vec3f(float x, float y_over_h)> color;  // linear RGB of the skin
  std::function<float(float x)> mid;                    // the cross-section's centre height at x (empty: 0)
  float centre(float x) const { return mid ? mid(x) : 0.0f; }
};

// Shape profile u^a (1-u)^b scaled to peak at 1, for u in [0, 1].
float profile(float u, float a, float b);

// |z| of the body surface at (x, y) (y measured from the axis, like the centre).
float surface_z(const BodyPlan& plan, float x, float y);

// The closed body: a point at the snout, `rings` cross-sections of `around`
// vertices spaced densely at both ends, and a cap just behind the peduncle;
// vertex colours from the plan.
Mesh make_body(const BodyPlan& plan, int rings, int around, std::uint32_t part);

// Grid surface of (na+1) x (nb+1) vertices at f(a, b), a, b in [0, 1], in one colour.
Mesh make_sheet(std::uint32_t part, int na, int nb, const std::function<Vec3f(float, float)>& f, Vec3f color);

// Closed outline through the control points (Catmull-Rom), resampled to n+1
// points evenly spaced by arc length.
std::vector<Vec2f> resample_outline(const std::vector<Vec2f>& c, int n);

// A fin on the dorsal (side = +1) or ventral (-1) midline. The root runs along
// the body surface from x0 to x1, just inside it; `outline` gives the fin's
// edge as (x, height above the root) from (x0, 0) round to (x1, 0).
Mesh make_median_fin(const BodyPlan& plan, std::uint32_t part, float side, float x0, float x1,
                     const std::vector<Vec2f>& outline, int na, int nb, Vec3f color);

// A paired fin on the left (side = +1, +z) or right flank: its root an
// oblique chord on the body surface from (xa, ya) to (xb, yb), the fin
// lying back along the body, opened `open_deg` away from it and lifted by
// `lift` (the span's y per unit x). `outline(chord)` gives its edge as
// (along the chord, along the span) from (0, 0) round to (chord, 0), where
// `chord` is the root's length; point `tip` of it is the fin's tip. `axis`
// receives where the fin axis runs.
struct PairedFinShape {
  float xa, ya, xb, yb;
  float open_deg = 25;
  float lift = 0.12f;
  std::function<std::vector<Vec2f>(float chord)> outline;
  std::size_t tip = 0;
};
Mesh make_paired_fin(const BodyPlan& plan, std::uint32_t part, float side, const PairedFinShape& shape, int na, int nb,
                     Vec3f color, FinAxis& axis);

// An eye at (x, y) on the surface, radius r, sunk a third into the head,
// looking out and a little forward: a black pupil in an `iris` ring, a darker
// rim beyond (painted by fish/skin.h's eye pattern),
// in part `part`, under a clear cornea in part `part` + 1
// (SpeciesBuilder::eye_parts makes the two).
Mesh make_eye(const BodyPlan& plan, std::uint32_t part, float side, float x, float y, float r, int res, Vec3f iris);
// The same eye centred at `centre`, looking along `outward` (a flatfish's, on its upper side).
Mesh make_eye_at(std::uint32_t part, Vec3f centre, float r, Vec3f outward, int res, Vec3f iris);

// A fin along the body's left (side = +1) or right edge in the x-z plane, as
// make_median_fin is along its back: a flatfish's fringes lying flat.
Mesh make_edge_fin(const BodyPlan& plan, std::uint32_t part, float side, float x0, float x1,
                   const std::vector<Vec2f>& outline, int na, int nb, Vec3f color);

// A caudal fin in the x-y plane (or the x-z plane: `horizontal`, a flatfish's
// or a dolphin's flukes), from the root at x = `root`. At each height s in
// [-1, 1] it runs from the leading edge, root + lead reach |s|^lead_exp, to
// the trailing edge, root + middle + (reach - middle) |s|^trail_exp: a
// middle shorter than the reach makes a forked or lunate tail, longer a
// rounded one. The tips are at +-span (the trailing edge's at tip_span of it).
struct TailShape {
  float root, span, reach;
  float lead = 1, lead_exp = 1.5f;
  float middle, trail_exp = 1;
  float tip_span = 0.97f;
  bool horizontal = false;
};
Mesh make_tail(std::uint32_t part, const TailShape& shape, int na, int nb, Vec3f color);

// Every procedural species' materials, in this order: a wet skin (a satin
// base, its colour from the vertices, under a clear coat of mucus, silvered
// where the species is: fish/skin.h), thin fins that pass some light
// through, the eyeballs, and their clear corneas.
enum FishMaterial : std::uint32_t { kSkin, kFin, kEye, kCornea };
// The silvering's film: guanine platelets (index 1.83) in cytoplasm (1.33)
// (Denton & Nicol 1965), as a film in air of the same index ratio.
inline constexpr float kSilveringFilmIor = 1.83f / 1.33f;
inline constexpr float kCorneaIor = 1.37f;  // a fish cornea (relative to air; to water it is barely 1.03)
std::vector<Material> fish_materials(float skin_roughness, float coat, float fin_transmission);

// Assembles a procedural species: named parts with their materials, the
// pieces that draw them, the paired fins (axes placed by make_paired_fin) and
// the median fins (axes fitted to their vertices), then into fish space.
class SpeciesBuilder {
 public:
  SpeciesBuilder(const BodyPlan& plan, const SpeciesParams& params, std::vector<Material> materials);
  const BodyPlan& plan() const { return plan_; }
  // Fin sheet resolution for the body's: about a tenth of its rings.
  int fin_res() const { return fin_res_; }
  // A new part of material `material` (an index into the materials); its index.
  std::uint32_t part(const std::string& name, std::uint32_t material);
  // An eye's two parts, `name` (the eyeball) and `name`_cornea, for make_eye; the first's index.
  std::uint32_t eye_parts(const std::string& name);
  // How the skin and the fins are painted (fish/skin.h); the defaults otherwise.
  void look(const SkinLook& skin, const FinLook& fins = {}) { skin_ = skin, fins_ = fins; }
  // Geometry whose triangle_part are indices from part().
  void add(const Mesh& piece);
  // The left and right paired fins of `shape`: two parts `name`_left/_right.
  void paired_fins(const std::string& name, std::uint32_t material, FinKind kind, const PairedFinShape& shape, int na,
                   int nb, Vec3f color);
  // A part that moves as a median or caudal fin: its axis is fitted at finish().
  void moving_fin(std::uint32_t part, FinKind kind);
  // Into fish space (to_fish_space), the fins' vertices and axes, validated.
  FishModel finish(float axis_lead);

 private:
  const BodyPlan& plan_;
  SpeciesParams params_;
  int fin_res_;
  FishModel model_;
  std::vector<std::pair<std::uint32_t, FinKind>> moving_;
  SkinLook skin_;
  FinLook fins_;
};

// From body-plan space to fish space: centred on the origin, `length` long;
// the uvs are the side view (u = x, v = 0.5 - y in body lengths), one
// picture for both flanks and every fin, without seams.
void to_fish_space(FishModel& model, float length, float axis_lead);

}  // namespace finray::fish
