// The scene's school made: a rig per kind of fish, each fish's kind, size,
// phase and tint drawn from the school's seed, the simulation run over the
// shot (swim/school.h), and the fish posed along their tracks or placed as
// shared poses (swim/school_swim.h).
#pragma once

#include <vector>

#include "app/scene/scene_file.h"
#include "renderer/ray_scene.h"
#include "swim/rig.h"
#include "swim/school.h"
#include "swim/school_swim.h"

namespace finray::app {

// The fish drawn: the school's own, simulated (spec.bodies), then one for
// each obstacle drawn as a fish, swimming its path.
struct SceneSchool {
  std::vector<swim::Rig> rigs;                // per kind, at rest at the origin
  std::vector<std::string> names;             // per kind: its species or model (fish_name)
  std::vector<std::size_t> kind;              // per fish: its index in rigs
  std::vector<swim::SchoolSwimmer> swimmers;  // per fish: its track, scale and phase
  std::vector<Vec3f> tints;                   // per fish
  swim::SchoolSpec spec;                      // with the fish's bodies
  swim::SchoolTracks tracks;                  // over the whole shot, and its shutter: every fish drawn
  bool tracked = false;  // the tracks were read from a file (school.track): each body's middle kept on its own
  std::size_t schooling() const { return spec.bodies.size(); }  // the school's own fish, first
};

// The school of `scene` (which has one); `fish` is the scene's fish rig,
// the only kind when the school names none. Deterministic from the seed.
SceneSchool make_scene_school(const Scene& scene, const swim::Rig& fish);

// Fish i of the school posed at `time` along its track (swim::pose_school_fish).
void pose_school_fish(const SceneSchool& school, std::size_t i, double time, swim::FishPose& pose);

// The school's centroid at `time`, its own fish only (a following camera moves with it).
Vec3f school_centre(const SceneSchool& school, double time);

// Where the shared pose of fish i goes at `time`: the rig's rest frame (its
// middle at the origin's place, heading -x, up +y) turned to the fish's
// heading, scaled and moved to its track.
render::Affine school_placement(const SceneSchool& school, std::size_t fish, double time);

// The pose variant nearest fish i's phase at `time`, of `variants`.
int nearest_variant(const SceneSchool& school, std::size_t fish, double time, int variants);

}  // namespace finray::app
