// The scene file's "fish" section: where the fish's mesh comes from, which
// fins it has, and its rig (body axis, placement, gait, changes, path).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/scene/json_reader.h"
#include "app/scene/photo_source.h"
#include "app/scene/track_file.h"
#include "fish/fins.h"
#include "swim/rig.h"

namespace finray::app {

// Which fins move on their own.
enum class FinSource {
  model,      // the procedural fish's named fins (a glTF model has none: found automatically)
  automatic,  // found as thin sheets standing off the body (fish/fins.h)
  regions,    // only the scene's fin regions
  none,
};

// The scene's fish: where its mesh comes from, which fins it has, and its rig.
struct FishDesc {
  // Where the section is: a rig that cannot be made of it (make_scene_fish)
  // is an error there.
  ScenePlace place;
  std::string species =
      "tuna";  // procedural species (fish/species_list.h) when no model is given, or fish::kFinBox (Figs. 4.2/4.3)
  std::filesystem::path model;     // a glTF 2.0 file (.gltf or .glb) instead of a species
  std::optional<PhotoDesc> photo;  // a side photograph instead of a species or a model (fish/photo.h)
  std::string mesh;                // only this mesh or node of the model ("" = all)
  std::optional<Vec3f> head;       // model: direction toward the head in file coordinates (default: found)
  std::optional<Vec3f> up;         // model: dorsal direction in file coordinates (default: +Y)
  float length = 1.0f;             // metres, snout to caudal tip
  // A model is made `length` long when the scene gives a length, else
  // `scale` times larger (its units in metres: glTF's are metres, 0.01 for a
  // file modelled in centimetres).
  bool length_given = false;
  float scale = 1.0f;
  int rings = 160;         // body cross-sections
  int ring_vertices = 64;  // vertices per cross-section
  FinSource fin_source = FinSource::model;
  std::vector<fish::FinRegion> fin_regions;
  bool highlight_fins = false;  // paint the chosen fins in flat colours by kind, to check what was found
  swim::RigSpec rig;            // its body axis, placement and swim
  // fish.track: a tracked swim it replays instead of its gait's body wave and
  // path (its fins still beat with the gait); the individual, in the world.
  std::optional<TrackDesc> track;
  std::shared_ptr<const swim::TrackedFish> tracked;
  std::vector<std::string> track_warnings;  // what reading the track assumed
  // fish.axis.control_points was not given: make_scene_fish takes the fewest
  // from rig.control_points on that carry the gait's body wave.
  bool choose_control_points = false;
};

// The scene file's spelling of each length preservation mode.
constexpr Named<swim::LengthPreservation> kLengthPreservations[] = {
    {"arc_length", swim::LengthPreservation::arc_length},
    {"control_edges", swim::LengthPreservation::control_edges},
    {"none", swim::LengthPreservation::none}};

// The swimming modes, as scene files spell them (fish.gait.mode).
inline constexpr Named<swim::SwimMode> kSwimModes[] = {
    {"anguilliform", swim::SwimMode::anguilliform}, {"subcarangiform", swim::SwimMode::subcarangiform},
    {"carangiform", swim::SwimMode::carangiform},   {"thunniform", swim::SwimMode::thunniform},
    {"ostraciiform", swim::SwimMode::ostraciiform}, {"balistiform", swim::SwimMode::balistiform},
    {"labriform", swim::SwimMode::labriform},       {"dorsoventral", swim::SwimMode::dorsoventral}};

// Which fins a fish's rig takes: FinSource::model means found ones for a glTF model, which names none.
inline FinSource fin_source(const FishDesc& f) {
  return f.fin_source == FinSource::model && !f.model.empty() ? FinSource::automatic : f.fin_source;
}

// "tuna", or the model's file name, for messages.
inline std::string fish_name(const FishDesc& f) {
  if (f.photo) return f.photo->image.stem().string();
  return f.model.empty() ? f.species : f.model.filename().string();
}

// The "fish" object of a scene file, in a shot of `frame_rate` frames a second.
FishDesc read_fish(JsonReader fish, double frame_rate);

// The warnings a replay's report calls for: points missing and bridged, a
// gap longer than the track's "long_gap".
std::vector<std::string> replay_warnings(const swim::TrackReport& report, const swim::TrackOptions& options);
// The warning for tracks that begin after the shot's first frame or end
// before its last (at `shot_end` seconds), if they do.
std::optional<std::string> coverage_warning(std::span<const swim::TrackedFish> tracks, double shot_end);

}  // namespace finray::app
