// The procedural species' skin and fins, painted where a ray hits
// (core/pattern.h) rather than baked: resolution-independent, seamless, and
// averaged away where the ray's footprint is wider than the detail.
//
// - Scales: overlapping cycloid (or ctenoid) scales in offset rows that
//   follow the body's contour, sized to the body's local depth, so they are
//   smallest toward the snout and the tail; each anterior scale lies over
//   the next, showing its free posterior margin, pigmented and raised.
// - Silvering: the flanks of many pelagic fish are mirrors of stacked
//   guanine platelets, colourless head-on and with thin-film colours at
//   grazing angles (Denton & Nicol 1965, J. Mar. Biol. Assoc. UK 45:683;
//   Land 1972, Prog. Biophys. Mol. Biol. 24:75). Here: the material's
//   metallic and iridescence, strongest on the flank and belly and faded
//   toward the back, with a film thickness that differs from scale to scale.
// - The lateral line: a row of pored scales along the flank.
// - Fins: membranes over rays that branch toward the edge; the rays darker
//   and opaque, the membrane thinning and passing more light toward the edge.
//
// The skin reads the side-view uvs (u = x, v = 0.5 - y, in body lengths, of
// fish/procedural.h), the fins the second set the fin sheets carry: along
// the fin's root (body lengths) and from the root (0) to the edge (1).
#pragma once

#include <memory>

#include "core/pattern.h"
#include "fish/procedural.h"
#include "fish/skin_look.h"

namespace finray::fish {

std::shared_ptr<const SurfacePattern> make_skin_pattern(const BodyPlan& plan, const SkinLook& look);
std::shared_ptr<const SurfacePattern> make_fin_pattern(const FinLook& look);
// An eyeball's: by its second uvs (u: how far the point faces outward,
// make_eye), a black pupil, an iris of the vertex colour, and a darker rim.
std::shared_ptr<const SurfacePattern> make_eye_pattern();

}  // namespace finray::fish
