// A fish ready to swim: its rest mesh bound to a body control axis
// (method.md §4), and the per-frame pose from the gait.
#pragma once

#include <vector>

#include "app/scene_file.h"
#include "deform/bind.h"
#include "deform/control_axis.h"
#include "deform/sampled_axis.h"
#include "fish/fish_model.h"

namespace finray::app {

// A fin on its own control axis (method.md §5): 5 control points from the
// root to the tip, the 3 nearest the root clustered and fixed, the outer 2
// turned about the joint; the fin's vertices bound to it by projection (4.1).
struct FinRig {
  fish::FinAxis axis;
  std::vector<std::uint32_t> vertices;  // the fin part's vertices in the fish mesh
  std::vector<Vec3f> rest_positions;    // theirs, in the same order
  std::vector<Vec3f> rest_normals;
  deform::ControlAxis rest_axis;
  deform::SampledAxis rest_samples;
  deform::Binding binding;
};

enum class FinSpacing {
  clustered,  // the 3 control points nearest the root close together (method.md §5, the default)
  even,       // evenly spaced, as in Fig. 4.2: too little of the fin deforms (Fig. 4.3)
};

// The rig of one fin of the mesh.
FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, FinSpacing spacing = FinSpacing::clustered);
// Rowing: the fin axis with its outer control points turned by `angle`
// radians about the hinge through the root (method.md §5).
deform::ControlAxis row_fin(const FinRig& fin, double angle);

struct FishRig {
  fish::FishModel model;              // rest mesh and materials, in world space
  deform::AxisOptions axis_options;   // degree and up direction of the body axis
  deform::AxisWalk walk = deform::AxisWalk::reach_tail;  // how the control points follow the gait (desc.preserve_length)
  double tail_arc_length = 0;         // where the tail is along the spine for AxisWalk::reach_tail (0: the curve's end)
  deform::ControlAxis rest_axis;      // straight, from in front of the snout to the caudal tip
  deform::SampledAxis rest_samples;   // rest_axis sampled for binding
  deform::Binding binding;
  std::vector<FinRig> fins;           // fins that move on their own
  FishDesc desc;
  std::vector<std::string> warnings;  // what a model file had that finray did not honour
};

// The procedural species, or the model file (errors in it are SceneErrors
// naming the file); base colour textures are baked into vertex colours.
FishRig make_fish_rig(const FishDesc& desc);

struct FishPose {
  deform::ControlAxis axis;          // the moved body axis
  deform::SampledAxis samples;       // and sampled at the rest stations
  std::vector<Vec3f> positions;      // deformed mesh
  std::vector<Vec3f> normals;
  // With moving fins: the rest mesh with the fins deformed in place, and the
  // body binding re-expressed for them (kept between frames: only the fin
  // vertices change).
  std::vector<Vec3f> finned_positions, finned_normals;
  deform::Binding finned_binding;
};

// How far a travelling fish has swum at a frame: its heading times the
// distance, accumulated frame by frame like the phase (zero unless desc.travel).
Vec3f swim_offset(const FishDesc& desc, int frame, double frame_rate, float body_length);

// Wave phase at a frame, accumulated frame by frame (phase += 2π f dt) so a
// gait whose frequency changes never runs backwards (references.md).
double swim_phase(const FishDesc& desc, int frame, double frame_rate);

// The body wave moves the control points laterally; distance preservation
// then restores every control-polygon edge, walking from the head. Reuses
// the storage of `pose` (a render loop poses into the same one every frame).
void pose_fish(const FishRig& rig, double phase, FishPose& pose);
FishPose pose_fish(const FishRig& rig, double phase);

}  // namespace finray::app
