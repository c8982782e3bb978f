// A fish ready to swim: its rest mesh bound to a body control axis
// (docs/method.md §4) and its moving fins to axes of their own (§5), placed
// in the world, with the swim it will perform. A rig is built once and then
// only read: any number of threads may pose it at once (swim/pose.h).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "deform/bind.h"
#include "deform/body_wave.h"
#include "deform/control_axis.h"
#include "deform/sampled_axis.h"
#include "fish/fish_model.h"
#include "swim/fin_rig.h"
#include "swim/gait.h"
#include "swim/path.h"

namespace finray::swim {

// How the swimming body keeps its length (docs/method.md §3 and beyond).
enum class LengthPreservation {
  none,           // control points go where the gait puts them; the body stretches (Fig. 3.6)
  control_edges,  // the thesis: every control-polygon edge keeps its rest length (Fig. 3.7)
  arc_length,     // control edges with the tail reaching its amplitude, and vertices keeping their
                  // arc length along the spine (default)
};

// Everything a rig is made from besides the fish model itself.
struct RigSpec {
  int control_points = 5;  // body axis control points (docs/method.md §4)
  int degree = 3;          // body axis B-spline degree
  LengthPreservation preserve_length = LengthPreservation::arc_length;
  FinSpacing fin_spacing = FinSpacing::clustered;
  bool recoil = false;         // the body recoils against the wave (deform::body_wave_targets)
  Vec3f position = {0, 0, 0};  // centre of the fish in the world, metres
  float heading_deg = 0;       // turn about +y; 0 swims toward -x
  std::vector<Vec3d> path;     // points of the path swum (empty: straight along the heading)
  bool path_closed = false;
  Swim swim;  // the gait over the shot
};

struct TrackReplay;  // swim/track.h

struct Rig {
  RigSpec spec;
  fish::FishModel model;             // rest mesh and materials, in world space
  deform::AxisOptions axis_options;  // degree and up direction of the body axis
  deform::AxisWalk walk =
      deform::AxisWalk::reach_tail;  // how the control points follow the gait (spec.preserve_length)
  deform::ControlAxis rest_axis;     // straight, from in front of the snout to the caudal tip
  // What each pose needs of rest_axis (deform::swim_axis_points), once: its
  // tail_arc_length is where the tail is along the spine for
  // AxisWalk::reach_tail (0: the curve's end).
  deform::SwimRest swim_rest;
  deform::SampledAxis rest_samples;  // rest_axis sampled for binding
  deform::Binding binding;
  std::vector<double> recoil_mass;      // per control point, with spec.recoil (else empty)
  std::optional<SwimPath> path;         // where a travelling fish swims (its snout at distance 0 at the start)
  std::vector<fish::FinAxis> fin_axes;  // the fins chosen, moving or not, in the world
  std::vector<FinRig> fins;             // those that move on their own in this swim
  // A tracked swim it replays (swim/track.h), instead of its gait's body wave
  // and path: set after make_rig, which the fit needs.
  std::shared_ptr<const TrackReplay> replay;
};

// `model` (in fish coordinates) placed by the spec's position and heading,
// or at the start of its path heading along it; its body bound to a
// straight axis of the spec's control points; the fins of `fin_axes` that
// the swim moves bound to axes of their own. Throws std::invalid_argument
// for a fin with no vertices or a path that is not one.
Rig make_rig(fish::FishModel model, std::vector<fish::FinAxis> fin_axes, const RigSpec& spec);

}  // namespace finray::swim
