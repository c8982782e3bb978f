// A school's fish swum: each fish's body laid along its own simulated track
// (swim/school.h), so that it bends into its turns, its tail beating at the
// frequency its speed asks for (the gait's Strouhal number), from a phase of
// its own.
#pragma once

#include <cstddef>

#include "swim/pose.h"
#include "swim/rig.h"
#include "swim/school.h"

namespace finray::swim {

// One fish of a school, as the rig of its kind swims it.
struct SchoolSwimmer {
  std::size_t track = 0;  // its index in the tracks
  double scale = 1;       // its length over the rig's
  double phase = 0;       // its body wave's phase at the start of its track, radians
};

// The point of the rig's rest fish that a track carries: the middle of its
// body axis, from snout to caudal tip.
Vec3d body_middle(const Rig& rig);

// The swim state of `fish` at `time` seconds from the first frame: the rig's
// steady gait at the fish's own speed, its phase advanced by the body
// lengths it has swum (the frequency is proportional to the speed).
SwimState school_state(const Rig& rig, const SchoolTracks& tracks, const SchoolSwimmer& fish, double time);

// The fish posed at `time` along its track: the rig (at rest at the origin,
// not travelling) posed with the body axis laid on a path through the
// track's points around that moment, the middle of the body where the
// track is, then scaled to the fish's size. pose.positions are in the world.
// With `on_track`, the body is then moved so that its spine's middle lies on
// the track exactly (a tracked fish, whose track sways with its body).
void pose_school_fish(const Rig& rig, const SchoolTracks& tracks, const SchoolSwimmer& fish, double time,
                      FishPose& pose, bool on_track = false);

// The capsule the simulation keeps apart for fish of this rig at scale 1:
// its length, and as radius the 95th percentile of the bound vertices'
// distance from the axis (fin tips reach past it) plus half the tail's
// sideways excursion.
SchoolBody school_body(const Rig& rig);

}  // namespace finray::swim
