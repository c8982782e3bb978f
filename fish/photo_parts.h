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

// How alike two silhouettes' profiles run from snout to tail: the
// correlation of their half-depths at 64 stations.
float profile_agreement(const Silhouette& a, const Silhouette& b);
// How much deeper (or, from above, wider) the silhouette's front quarter is
// than its back quarter, snout to tail, by their columns' mean extents.
float front_over_back(const Silhouette& s);
// The body's half-width along it, from a top-view photograph: the top
// view's body half extent column by column, its snout to its peduncle laid
// over the side view's (the top view has its own scale, and its caudal fin,
// edge-on, shows as a line or not at all).
std::function<float(float)> width_from_top(const Silhouette& top, const Silhouette& side, float side_length);
// The canonical frame's body-plan space for silhouette `s`: from its snout,
// its length, about the body's centre line.
PlanSpace plan_space(const Silhouette& s);
// The body plan of silhouette `s`: its depth column by column, its width
// `width` times its depth at the deepest (`shape` says how the width runs
// along the body), or the top view's when there is one.
BodyPlan body_plan(const Silhouette& s, const PlanSpace& space, float width, BodyShape shape, const Silhouette* top);
// The body shape a silhouette's proportions say (for the defaults).
BodyShape shape_of(const Silhouette& s);

// The photograph's fins, each a sheet (pelvic fins a pair), and the fringes one part.
void add_photo_fins(FishModel& model, const Silhouette& s, const PlanSpace& space, const BodyPlan& plan,
                    std::vector<NamedFinPart>& fins, PhotoReport& report);

// The pectoral fins a side photograph rarely shows on its outline: a
// rounded pair behind the gill cover, low on the flank (a tuna's and a
// barramundi's place, 0.27 of the body; an elongate body's, 0.12, an eel's),
// in `colour` (pectoral_colour's).
void add_pectorals(FishModel& model, const BodyPlan& plan, BodyShape shape, Vec3f colour);

// The colour the photograph shows where the added pectorals lie against the
// flank: the fin's own where the photograph shows it there (a side view
// often does, on the flank behind the gill cover), else the flank's.
Vec3f pectoral_colour(const PhotoTexture& t, const BodyPlan& plan, BodyShape shape, const PlanSpace& space, float k);

// The mean colour of the photograph's fins (for the fins' transmission), or of the body, darker.
Vec3f fin_colour(const PhotoTexture& t, const Silhouette& s, float k);

}  // namespace finray::fish
