// The error a scene's text gives when read (as the file scenes/shot.json),
// or "" when it reads.
#pragma once

#include <string>

#include "app/scene/scene_file.h"

namespace finray::app {

inline std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "scenes/shot.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace finray::app
