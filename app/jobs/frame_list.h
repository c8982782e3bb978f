// The command line's frame lists (--frames) and image sizes (--size).
#pragma once

#include <string>
#include <vector>

#include "app/scene/scene_file.h"

namespace finray::app {

// Parses a frame list: "12", "0-47", "0-47:2" (every 2nd), or several joined
// by commas ("0,4,8-10"). Each frame must be in [0, frame_count). The result
// is sorted without repeats. Throws SceneError for anything else.
std::vector<int> parse_frame_list(const std::string& spec, int frame_count);

// All frames of the shot when `spec` is empty, else parse_frame_list.
std::vector<int> frames_to_render(const std::string& spec, int frame_count);

// "WIDTHxHEIGHT" into the scene's settings (SceneError when malformed).
void override_size(Scene& scene, const std::string& size);

}  // namespace finray::app
