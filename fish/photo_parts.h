// The photo fish's parts, which photo_fish.cpp assembles: its body plan
// from the silhouette's profiles (photo_body.cpp), and its fins
// (photo_fins.cpp): the fins the silhouette shows, each a sheet in its plane
// cut by the photograph's alpha, the pelvic fins a splayed pair, and the
// pectorals a side view rarely shows.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fish/fins.h"
#include "fish/photo.h"
#include "fish/photo_silhouette.h"
#include "fish/procedural.h"

namespace finray::fish {

// A fin of the photo fish: its part, what kind, which side (paired fins).
struct NamedFinPart {
  std::string part;
  FinKind kind = FinKind::dorsal;
  float side = 0;
};

// Body-plan space over the canonical frame: x from the snout in body
// lengths (`length` pixels, snout to tail), y up from the axis' row.
struct PlanSpace {
  float snout = 0, axis = 0, length = 1;
  Vec3f to_plan(float x, float y) const { return {(x - snout) / length, (axis - y) / length, 0}; }
  Vec2f to_canonical(Vec3f p) const { return {snout + p.x * length, axis - p.y * length}; }
};

// The top view laid over the side's body plan as width_from_top lays it:
// its snout to its peduncle over the side's, about its centre line at the
// peduncle; rows down the picture are the fish's left (+z), as a fish
// facing left is seen from above.
struct TopSpace {
  float snout = 0, axis = 0, plan_per_px = 1;
  Vec2f to_plan(float x, float y) const { return {(x - snout) * plan_per_px, (y - axis) * plan_per_px}; }  // x, z
  Vec2f to_top(float x, float z) const { return {snout + x / plan_per_px, axis + z / plan_per_px}; }
};
TopSpace top_space(const Silhouette& top, const Silhouette& side, const PlanSpace& space);
// The body's half-width along it, from a top-view photograph: the top
// view's body half extent column by column, laid over the side's plan (the
// top view has its own scale, and its caudal fin, edge-on, shows as a line
// or not at all).
std::function<float(float)> width_from_top(const Silhouette& top, const TopSpace& ts);

// How alike two silhouettes' profiles run from snout to tail: the
// correlation of their half-depths at 64 stations.
float profile_agreement(const Silhouette& a, const Silhouette& b);
// How much deeper (or, from above, wider) the silhouette's front quarter is
// than its back quarter, snout to tail, by their columns' mean extents.
float front_over_back(const Silhouette& s);
// The canonical frame's body-plan space for silhouette `s`: from its snout,
// its length, about the body's centre line.
PlanSpace plan_space(const Silhouette& s);
// The body plan of silhouette `s`: its depth column by column, its width
// `width` times its depth at the deepest (`shape` says how the width runs
// along the body, narrower to the tail stock above `flukes`), or the top
// view's when there is one.
BodyPlan body_plan(const Silhouette& s, const PlanSpace& space, float width, BodyShape shape, bool flukes,
                   const Silhouette* top);
// The body shape a silhouette's proportions say (for the defaults).
BodyShape shape_of(const Silhouette& s);

// The photograph's fins, each a sheet (pelvic fins a pair), and the fringes
// one part; the caudal fin left out where the tail is flukes (add_flukes).
void add_photo_fins(FishModel& model, const Silhouette& s, const PlanSpace& space, const BodyPlan& plan, bool flukes,
                    std::vector<NamedFinPart>& fins, PhotoReport& report);

// Whether add_photo_fins makes `f` a fin of its own, named in the report
// (not a fringe, nor a caudal fin where the tail is flukes).
inline bool reported_fin(const SilhouetteFin& f, bool flukes) {
  return f.moving && !(flukes && f.kind == FinKind::caudal);
}

// PhotoFish::parts: over `texture` (k texels a pixel of the silhouette's
// frame), the body, the fins and the fringes of `s` as PhotoFish says.
PhotoTexture parts_picture(const PhotoTexture& texture, const Silhouette& s, double k, bool flukes);

// A side view of a fish with flukes, which show edge-on: a thin part
// behind the narrowest column shorter than half the flukes' reach is the
// tail stock's end (the procedural dolphin's keel), given back to the body;
// a longer one is the flukes' edge, no fin (add_photo_fins leaves it out).
Silhouette flukes_seen_edge_on(const Silhouette& side);

// A cetacean's flukes, horizontal, rooted at the body's peduncle: the top
// view's caudal fin (`top`, laid over the plan by `ts`; painted with the
// top photograph), or where there is none the procedural dolphin's flukes
// scaled to the body, in `colour`. Adds the part "flukes" and its report;
// returns the fork's x in the plan (the notch between the flukes).
float add_flukes(FishModel& model, const BodyPlan& plan, const Silhouette* top, const TopSpace& ts, Vec3f colour,
                 PhotoReport& report);

// The pectoral fins a side photograph rarely shows on its outline: a
// rounded pair behind the gill cover, low on the flank (a tuna's and a
// barramundi's place, 0.27 of the body; an elongate body's, 0.12, an eel's),
// or with `flukes` a cetacean's flippers (the procedural dolphin's, made to
// the body's length and depth), in `colour` (pectoral_colour's).
void add_pectorals(FishModel& model, const BodyPlan& plan, BodyShape shape, bool flukes, Vec3f colour);

// The colour the photograph shows where the added pectorals lie against the
// flank: the fin's own where the photograph shows it there (a side view
// often does, on the flank behind the gill cover), else the flank's.
Vec3f pectoral_colour(const PhotoTexture& t, const BodyPlan& plan, BodyShape shape, bool flukes, const PlanSpace& space,
                      float k);

// The mean colour of the photograph's fins (for the fins' transmission), or of the body, darker.
Vec3f fin_colour(const PhotoTexture& t, const Silhouette& s, float k);

}  // namespace finray::fish
