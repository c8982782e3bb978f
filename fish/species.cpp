#include "fish/species.h"

namespace finray::fish {

const std::vector<Species>& species() {
  static const std::vector<Species> all = {
      {"tuna", "Atlantic bluefin tuna", "Thunnus thynnus", "thunniform", make_tuna},
      {"squirrelfish", "spiny squirrelfish", "Sargocentron spinosissimum", "labriform (the thesis' Fig. 5.2)",
       make_squirrelfish},
      {"eel", "Japanese eel", "Anguilla japonica", "anguilliform", make_eel},
      {"horse_mackerel", "Japanese jack mackerel", "Trachurus japonicus", "carangiform", make_horse_mackerel},
      {"boxfish", "yellow boxfish", "Ostracion cubicus", "ostraciiform", make_boxfish},
      {"filefish", "thread-sail filefish", "Stephanolepis cirrhifer", "balistiform", make_filefish},
      {"porcupinefish", "long-spine porcupinefish", "Diodon holocanthus", "labriform", make_porcupinefish},
      {"flounder", "olive flounder", "Paralichthys olivaceus", "dorsoventral (lying on its side)", make_flounder},
      {"dolphin", "common bottlenose dolphin", "Tursiops truncatus", "dorsoventral (flukes)", make_dolphin},
  };
  return all;
}

const Species* find_species(const std::string& name) {
  for (const Species& s : species())
    if (name == s.name) return &s;
  return nullptr;
}

}  // namespace finray::fish
