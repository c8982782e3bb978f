#include "fish/species.h"

#include <iterator>

namespace finray::fish {

const std::vector<Species>& species() {
  // In kSpeciesNames' order.
  static constexpr FishModel (*kMakers[])(const SpeciesParams&) = {
      make_tuna,     make_squirrelfish,  make_eel,      make_horse_mackerel, make_boxfish,
      make_filefish, make_porcupinefish, make_flounder, make_dolphin};
  static_assert(std::size(kMakers) == std::size(kSpeciesNames), "a maker for every species name");
  static const std::vector<Species> all = [] {
    std::vector<Species> v;
    for (std::size_t i = 0; i < std::size(kSpeciesNames); ++i) v.push_back({kSpeciesNames[i], kMakers[i]});
    return v;
  }();
  return all;
}

const Species* find_species(const std::string& name) {
  for (const Species& s : species())
    if (name == s.name()) return &s;
  return nullptr;
}

}  // namespace finray::fish
