// The photo fish's fins (photo_fish.cpp builds the rest): the fins the
// silhouette shows, each a sheet in its plane cut by the photograph's alpha,
// the pelvic fins a splayed pair, and the pectorals a side view rarely shows.
#pragma once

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

// The photograph's fins, each a sheet (pelvic fins a pair), and the fringes one part.
void add_photo_fins(FishModel& model, const Silhouette& s, const PlanSpace& space, const BodyPlan& plan,
                    std::vector<NamedFinPart>& fins, PhotoReport& report);

// The pectoral fins a side photograph rarely shows on its outline: a
// rounded pair behind the gill cover, low on the flank (a tuna's and a
// barramundi's place, 0.27 of the body), in the mean colour of the fins seen.
void add_pectorals(FishModel& model, const BodyPlan& plan, Vec3f colour);

// The mean colour of the photograph's fins (for the pectorals it adds), or of the body, darker.
Vec3f fin_colour(const PhotoTexture& t, const Silhouette& s, float k);

}  // namespace finray::fish
