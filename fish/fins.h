// Finding a fish's fins and fitting their control axes (docs/method.md §5): by
// part name, by an explicit selection, or automatically, as thin sheets
// standing off the body (the thesis' open problem).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <string_view>
#include <vector>

#include "fish/fish_model.h"

namespace finray::fish {

// The vertices of the mesh's part `name`, ascending; empty when it has none.
std::vector<std::uint32_t> part_vertices(const Mesh& mesh, std::string_view name);

// The fin axis of a fin of `kind` made of `vertices` (see FinAxis). Its root
// is the fin's vertices that share an edge with the rest of the mesh; a fin
// that is a separate sheet has as root its vertices nearest the body: for a
// paired fin those nearest the body axis, for a dorsal fin its lowest, an
// anal fin its highest, a caudal fin its foremost. `side` is +1 or -1 for a
// paired fin (0: found from where it is). Throws std::invalid_argument for
// fewer than 3 vertices or a fin with no extent.
FinAxis fit_fin_axis(const FishModel& model, FinKind kind, std::vector<std::uint32_t> vertices, std::string name,
                     float side = 0);

// Where a fin is, when the user says (else the model's own fins, or found).
// Every selector given must hold for a vertex to be in the fin.
struct FinRegion {
  std::string name;
  FinKind kind = FinKind::pectoral;
  float side = 0;                                     // paired fins: +1 left, -1 right, 0 found from where it is
  std::string part;                                   // a mesh part (glTF "MESH" or "MESH/INDEX")
  std::vector<std::uint32_t> vertices;                // explicit vertex indices
  std::optional<std::pair<Vec3f, Vec3f>> box;         // lo, hi, in fish coordinates
  std::optional<std::pair<Vec3f, float>> sphere;      // centre, radius
  std::optional<std::pair<Vec3f, Vec3f>> half_space;  // a point and the normal pointing into the region
};

// The vertices of the mesh that `region` selects, ascending. Throws
// std::invalid_argument naming the region for a vertex index out of range
// or fewer than 3 vertices selected.
std::vector<std::uint32_t> select_vertices(const Mesh& mesh, const FinRegion& region);

// What a ray from a vertex meets: the distance to the first surface, that
// surface's geometric normal (unnormalised, from the triangle's winding) and
// which triangle it is.
struct RayHit {
  float t = 0;
  Vec3f ng;
  std::uint32_t triangle = 0;  // the triangle hit, an index into the mesh's triangles
};
// The closest hit on the mesh being searched of the ray from `origin` along
// the unit `dir` within (0, t_max), or none. The caller builds it over the
// mesh (the application uses the renderer's Embree scene), so that fish/
// needs no ray tracer of its own.
using RayCast = std::function<std::optional<RayHit>(Vec3f origin, Vec3f dir, float t_max)>;

struct FinSearch {
  float max_thickness = 0.02f;  // a fin is thinner than this, in body lengths...
  float thin_ratio = 0.35f;     // ...and than this fraction of its distance from the body axis
  float min_fraction = 0.002f;  // of the mesh's vertices, for a sheet to count as a fin,
  float min_area = 0.003f;      // or of the mesh's area (a card: a few large triangles),
  float min_aspect = 4;         // and it must be this many times wider than it is thick,
  float max_flatness = 0.3f;    // and flat: sqrt of its least over its largest principal variance
};

struct FoundFin {
  FinAxis fin;
  float thickness = 0;  // median local thickness of its vertices, metres
  float station = 0;    // where along the body it sits (0 snout, 1 caudal tip)
  bool coarse = false;  // a card of too few vertices to bend with the fin: see refine_coarse_fins
};

// Automatic extraction: every vertex's local thickness is the distance to
// the surface behind it along its inward normal where the ray leaves a solid
// there (rays cast by `cast` over model.mesh; otherwise it was on an open
// sheet: thickness 0). Vertices thinner than both limits of `search` form
// connected sheets (over the mesh's edges, and between vertices at the same
// place); each large enough is a fin, named by where it is in the body's
// frame: caudal at the tail spanning both sides of the axis or reaching its
// end (every such sheet one caudal fin: lobes may be apart), pectoral on the
// flank, dorsal above, pelvic below the front half, anal below the back half.
//
// A fin may be a card: a few triangles whose texture's alpha cuts the fin's
// outline out (glTF alphaMode MASK or BLEND). Its outline, which fits the
// fin axis (root, tip, extent), is then the sheet's vertices where the alpha
// is opaque; the whole sheet still moves with the fin.
//
// A sheet whose axis cannot be fitted (a fin of no extent: a low-poly
// model's sliver) is left on the body, and said so in `skipped` when given.
std::vector<FoundFin> find_fins(const FishModel& model, const RayCast& cast, const FinSearch& search = {},
                                std::vector<std::string>* skipped = nullptr);

// Splits the triangles of the coarse fins found (cards) until no edge is
// longer than `max_edge` body lengths, so that they bend with the fin axis;
// a triangle next to a split edge is split too, leaving no crack. Vertices
// are appended: every index of the mesh stays valid. Returns whether any
// triangle was split (then find the fins again).
bool refine_coarse_fins(FishModel& model, const std::vector<FoundFin>& found, float max_edge = 0.02f);

}  // namespace finray::fish
