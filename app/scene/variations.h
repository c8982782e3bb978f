// A dataset's variations: the scene file's "variations" section, the ranges
// and choices each shot of `finray dataset --count N` draws from, and each
// shot's scene, drawn deterministically from the seed and the shot's number
// alone (so a shot is the same whichever process renders it).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/scene/json_reader.h"

namespace finray::app {

using Range = std::pair<double, double>;  // [low, high]

struct Variations {
  int count = 1;                  // shots, unless --count says
  std::uint64_t seed = 0;         // with the shot's number, what each shot draws from
  std::vector<std::string> fish;  // JSON pointers of the fish to choose from ("/variations/fish/2")
  std::optional<Range> length;    // metres, snout to tail
  std::vector<std::string> gait;  // swimming modes
  std::optional<Range> speed;     // a school's cruising speed (m/s), one fish's gait speed (body lengths a second)
  std::optional<Range> school_size, colour_spread;
  std::vector<std::string> water;                   // presets, or "none"
  std::optional<Range> turbidity;                   // times the preset's scattering and absorption
  std::optional<Range> sun_elevation, sun_azimuth;  // degrees
  std::optional<Range> camera_distance, camera_elevation, camera_azimuth;  // metres, degrees about camera.look_at
  std::vector<std::string> floor;                                          // kinds, or "none"
};

// The "variations" object, every range and name checked where it is written;
// `school`: the scene has a school (which school_size and colour_spread
// need); a fish section of the list is read as the scene's would be, in a
// shot of `frame_rate`.
Variations read_variations(JsonReader variations, const JsonDocument& doc, bool school, double frame_rate);

// Shot `shot`'s scene document: `doc` with the values it draws written in
// (and "variations" dropped); what it drew, for the dataset's record.
JsonDocument shot_document(const JsonDocument& doc, const Variations& v, int shot, nlohmann::json& drawn);

}  // namespace finray::app
