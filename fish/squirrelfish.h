// A procedural spiny squirrelfish (Sargocentron spinosissimum, the thesis'
// Fig. 5.2, "togari-ebisu"): an oblong, laterally compressed body, red with
// pale longitudinal stripes; very large eyes; a long spiny dorsal fin and a
// soft one behind it; an anal fin; a forked caudal fin; large pectoral fins.
// Each is a named part.
//
// Fish space as for the tuna: snout at x = -length/2, caudal tips at
// x = +length/2, dorsal +y, left side +z.
#pragma once

#include "fish/procedural.h"

namespace finray::fish {

// Throws std::invalid_argument for a non-positive length or too few rings.
FishModel make_squirrelfish(const SpeciesParams& params = {});

}  // namespace finray::fish
