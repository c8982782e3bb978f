// The procedural species by name, header-only so that the scene parser can
// check a name without linking the species themselves (fish/species.h has
// the makers, in this order).
#pragma once

#include <cstddef>
#include <string_view>

namespace finray::fish {

struct SpeciesName {
  const char* name;    // the scene file's fish.species
  const char* common;  // for people
  const char* latin;
  const char* mode;  // the swimming mode its body is for (docs/method.md §1)
};

inline constexpr SpeciesName kSpeciesNames[] = {
    {"tuna", "Atlantic bluefin tuna", "Thunnus thynnus", "thunniform"},
    {"squirrelfish", "spiny squirrelfish", "Sargocentron spinosissimum", "labriform (the thesis' Fig. 5.2)"},
    {"eel", "Japanese eel", "Anguilla japonica", "anguilliform"},
    {"horse_mackerel", "Japanese jack mackerel", "Trachurus japonicus", "carangiform"},
    {"boxfish", "yellow boxfish", "Ostracion cubicus", "ostraciiform"},
    {"filefish", "thread-sail filefish", "Stephanolepis cirrhifer", "balistiform"},
    {"porcupinefish", "long-spine porcupinefish", "Diodon holocanthus", "labriform"},
    {"flounder", "olive flounder", "Paralichthys olivaceus", "dorsoventral (lying on its side)"},
    {"dolphin", "common bottlenose dolphin", "Tursiops truncatus", "dorsoventral (flukes)"},
};

// Not a species: the thesis' test model of Figs. 4.2 and 4.3, a box with a
// fin (fish/fin_box.h), which a scene names as its fish.species too.
inline constexpr const char* kFinBox = "fin_box";

constexpr bool is_species(std::string_view name) {
  for (const SpeciesName& s : kSpeciesNames)
    if (name == s.name) return true;
  return false;
}

}  // namespace finray::fish
