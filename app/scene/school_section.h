// The scene file's "school" section: how many fish, of which kinds, where
// they start and how they move together (swim/school.h).
#pragma once

#include <optional>
#include <vector>

#include "app/scene/fish_section.h"
#include "app/scene/json_reader.h"
#include "swim/school.h"

namespace finray::app {

// One kind of fish in a school: a fish section (a species or a model, its
// gait and fins) and its share of the count.
struct SchoolKind {
  double share = 1;
  FishDesc fish;
};

struct SchoolDesc {
  int count = 100;
  std::vector<SchoolKind> kinds;  // empty: every fish is the scene's "fish"
  double length_spread = 0.08;    // standard deviation of a fish's length, a fraction of its kind's
  double colour_spread = 0.08;    // standard deviation of a fish's tint about white, per channel
  // 0: every fish deformed on its own, along its own track; K: the fish of a
  // kind share K poses of the straight swim, each fish the nearest in phase,
  // placed as a whole (they do not bend into their turns).
  int pose_variants = 0;
  swim::SchoolSpec spec;  // its bodies filled from the kinds' rigs (scene_school.h)
  // Per obstacle of spec: the fish drawn swimming its path, if any (a predator's look).
  std::vector<std::optional<FishDesc>> obstacle_fish;
  // school.track: the fish swim these tracks, the file's individuals in its
  // order, instead of the simulation's (spec then gives only the seed).
  std::optional<TrackDesc> track;
  std::vector<swim::TrackedFish> tracked;
  std::vector<std::string> track_warnings;
};

// The "school" object, in a shot of `frame_rate`; `fish` is the scene's own
// fish section (it may not place the fish: the school does).
SchoolDesc read_school(JsonReader school, JsonReader fish, double frame_rate);

}  // namespace finray::app
