// A procedural bluefin tuna (Thunnus thynnus): fusiform body, lunate caudal
// fin, two dorsal fins, anal fin, dorsal and ventral finlets, two pectoral fins
// and eyes, each a named part; countershaded dark blue back and silver belly.
//
// Fish space: snout at x = -length/2, caudal tip at x = +length/2 (it swims
// toward -x), dorsal +y, left side +z.
#pragma once

#include "fish/procedural.h"

namespace finray::fish {

// Throws std::invalid_argument for a non-positive length or too few rings.
FishModel make_tuna(const SpeciesParams& params = {});

}  // namespace finray::fish
