// A procedural bluefin tuna (Thunnus thynnus): fusiform body, lunate caudal
// fin, two dorsal fins, anal fin, dorsal and ventral finlets, two pectoral fins
// and eyes, each a named part; countershaded dark blue back and silver belly.
//
// Fish space: snout at x = -length/2, caudal tip at x = +length/2 (it swims
// toward -x), dorsal +y, left side +z.
#pragma once

#include "fish/fish_model.h"

namespace finray::fish {

struct TunaParams {
  float length = 1.0f;   // snout to caudal tips, metres
  int rings = 160;       // body cross-sections, snout to peduncle
  int ring_vertices = 64;// vertices around each cross-section
};

// Throws std::invalid_argument for a non-positive length or too few rings.
FishModel make_tuna(const TunaParams& params = {});

}  // namespace finray::fish
