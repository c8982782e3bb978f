// The procedural species: every fish finray makes itself, one for each
// swimming mode of docs/method.md §1, built from fish/procedural.h's body plans.
// Each has named parts (body, eyes, every fin), vertex colours, side-view
// uvs, and axes for the fins that move on their own.
//
// Fish space for all: snout at x = -length/2, caudal tip at x = +length/2
// (it swims toward -x), dorsal +y, left side +z.
#pragma once

#include <string>
#include <vector>

#include "fish/procedural.h"
#include "fish/species_list.h"

namespace finray::fish {

// Each throws std::invalid_argument for a non-positive length or too few rings.
FishModel make_tuna(const SpeciesParams& params = {});            // bluefin tuna: thunniform
FishModel make_squirrelfish(const SpeciesParams& params = {});    // spiny squirrelfish: the thesis' Fig. 5.2
FishModel make_eel(const SpeciesParams& params = {});             // Japanese eel: anguilliform
FishModel make_horse_mackerel(const SpeciesParams& params = {});  // Japanese jack mackerel (aji): carangiform
FishModel make_boxfish(const SpeciesParams& params = {});         // yellow boxfish: ostraciiform
FishModel make_filefish(const SpeciesParams& params = {});        // thread-sail filefish (kawahagi): balistiform
FishModel make_porcupinefish(const SpeciesParams& params = {});   // porcupinefish: labriform
FishModel make_flounder(const SpeciesParams& params = {});        // olive flounder (hirame): dorsoventral, lying flat
FishModel make_dolphin(const SpeciesParams& params = {});         // bottlenose dolphin: dorsoventral, flukes

// The dolphin's flukes and flippers, in its body plan (its length 1, its
// body to kDolphinPeduncle, its half-depth along it): what a photo fish with
// flukes gets (its flukes where it has no top view).
inline constexpr float kDolphinPeduncle = 0.88f;
TailShape dolphin_flukes();
PairedFinShape dolphin_flippers();
float dolphin_half_depth(float x);

struct Species {
  const SpeciesName& names;
  FishModel (*make)(const SpeciesParams&);
  const char* name() const { return names.name; }
};
// Every species, in kSpeciesNames' order (tuna first).
const std::vector<Species>& species();
// The species called `name`, or nullptr.
const Species* find_species(const std::string& name);

}  // namespace finray::fish
