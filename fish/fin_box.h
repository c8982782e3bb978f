// The thesis' fin test subject (Figs. 4.2/4.3): a box standing off a flat
// wall, the box a pectoral fin whose root face joins the wall (the body).
// Rowing its axis' outer control points shows how much of the fin deforms
// with even and with clustered control points.
//
// Fish space as for the procedural fish: the wall spans x in [-length/2,
// length/2] (the body axis runs along it), dorsal +y; the box stands off its
// left side (+z), its root face on the wall at z = 0.
#pragma once

#include "fish/fish_model.h"

namespace finray::fish {

// Throws std::invalid_argument for a non-positive length.
FishModel make_fin_box(float length = 1.0f);

}  // namespace finray::fish
