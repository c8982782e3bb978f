#include "fish/species.h"

#include <iterator>
#include <string_view>

namespace finray::fish {

namespace {

// Each species' maker by its name; the list that scenes read
// (fish/species_list.h) is header-only, so the two are checked against each
// other as they compile: the same names, in the same order.
struct Maker {
  std::string_view name;
  FishModel (*make)(const SpeciesParams&);
};
constexpr Maker kMakers[] = {{"tuna", make_tuna},
                             {"squirrelfish", make_squirrelfish},
                             {"eel", make_eel},
                             {"horse_mackerel", make_horse_mackerel},
                             {"boxfish", make_boxfish},
                             {"filefish", make_filefish},
                             {"porcupinefish", make_porcupinefish},
                             {"flounder", make_flounder},
                             {"dolphin", make_dolphin}};

constexpr bool makers_match_names() {
  if (std::size(kMakers) != std::size(kSpeciesNames)) return false;
  for (std::size_t i = 0; i < std::size(kMakers); ++i)
    if (kMakers[i].name != kSpeciesNames[i].name) return false;
  return true;
}
static_assert(makers_match_names(), "kMakers names kSpeciesNames' species, in its order");

}  // namespace

const std::vector<Species>& species() {
  static const std::vector<Species> all = [] {
    std::vector<Species> v;
    for (std::size_t i = 0; i < std::size(kSpeciesNames); ++i) v.push_back({kSpeciesNames[i], kMakers[i].make});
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
