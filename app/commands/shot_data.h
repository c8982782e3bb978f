// What `finray stats` measures and `finray export --gltf` writes, for those
// commands and for `finray report`, which shows both.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "app/scene/scene_file.h"
#include "app/shot/scene_fish.h"
#include "fish/gltf_writer.h"

namespace finray::app {

// The per-frame measures of the swimming body over `frames` (its length,
// edge stretch, tail and head amplitude, wavelength, beat, Strouhal number,
// fin roots) and their summary: `finray stats --json`.
nlohmann::json shot_stats(const std::string& scene_name, const swim::Rig& rig, const std::vector<int>& frames);

// The swim as glTF morph targets: one cycle of the steady gait in place in
// `keys` keys (0: one per frame of the cycle), or the shot's `frames` as
// they are (travel, gait changes and all). `what` says which, for messages.
fish::GltfAnimation swim_animation(const Scene& scene, const SceneFish& fish, const std::string& frames, int keys,
                                   std::string& what);

}  // namespace finray::app
