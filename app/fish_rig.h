// A fish ready to swim: its rest mesh bound to a body control axis
// (method.md §4), and the per-frame pose from the gait.
#pragma once

#include <optional>
#include <vector>

#include "app/scene_file.h"
#include "deform/bind.h"
#include "deform/control_axis.h"
#include "deform/sampled_axis.h"
#include "deform/swim_path.h"
#include "fish/fish_model.h"
#include "fish/gltf_model.h"

namespace finray::app {

// A fin on its own control axis (method.md §5). A paired fin's axis runs from
// the root to the tip with 5 control points, the 3 nearest the root clustered
// and fixed, the outer 2 turned about the joint; a median or caudal fin's
// runs along its base or span with 9 evenly spaced points whose sub-axes turn
// (twist) to swing the fin's rays. The fin's vertices are bound to it by
// projection (4.1).
struct FinRig {
  fish::FinAxis axis;
  std::vector<std::uint32_t> vertices;  // the fin's vertices in the fish mesh
  std::vector<Vec3f> rest_positions;    // theirs, in the same order
  std::vector<Vec3f> rest_normals;
  std::vector<std::uint32_t> roots;     // indices into `vertices`: where the fin joins the body
  std::vector<float> weights;           // how much of the fin's own motion each vertex takes: 0 at the roots
  Vec3d long_axis;                      // the body's snout-to-tail direction, which flapping turns about
  double lateral_sign = 1;              // caudal: +1 when the fin axis' e3 is the body's e3
  deform::ControlAxis rest_axis;
  deform::SampledAxis rest_samples;
  deform::Binding binding;
};

// The rig of one fin of the mesh; `long_axis` the body's snout-to-tail direction.
FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, Vec3d long_axis,
                    FinSpacing spacing = FinSpacing::clustered);
// Rowing: a paired fin's axis with its outer control points turned by `angle`
// radians about the hinge through the root (method.md §5).
deform::ControlAxis row_fin(const FinRig& fin, double angle);

// The fin's axis as the gait moves it: paired fins row, flap and feather at
// the fin phase; median fins carry a wave of ray angle back along their base;
// the caudal fin's lobes lag the tail's motion at body phase `body_phase`
// (the wave's phase at the tail, `tail_phase`).
deform::ControlAxis move_fin(const FinRig& fin, const deform::FinGait& gait, double fin_phase, double tail_phase);

struct FishRig {
  fish::FishModel model;              // rest mesh and materials, in world space
  deform::AxisOptions axis_options;   // degree and up direction of the body axis
  deform::AxisWalk walk = deform::AxisWalk::reach_tail;  // how the control points follow the gait (desc.preserve_length)
  double tail_arc_length = 0;         // where the tail is along the spine for AxisWalk::reach_tail (0: the curve's end)
  deform::ControlAxis rest_axis;      // straight, from in front of the snout to the caudal tip
  deform::SampledAxis rest_samples;   // rest_axis sampled for binding
  deform::Binding binding;
  std::vector<double> recoil_mass;    // per control point, with desc.recoil (else empty)
  std::optional<deform::SwimPath> path;  // where a travelling fish swims (its snout at distance 0 at the start)
  std::vector<fish::FinAxis> fin_axes;  // the fins chosen (desc.fin_source, desc.fin_regions), moving or not
  std::vector<FinRig> fins;           // those that move on their own in this gait
  FishDesc desc;
  std::vector<std::string> warnings;  // what a model file had that finray did not honour
  std::optional<fish::GltfFish::AutoRig> auto_rig;  // a model's: how it was rigged
  std::vector<fish::GltfFish::MaterialTextures> texture_files;  // a model's texture images, per material (for export)
};

// The procedural species, or the model file (errors in it are SceneErrors
// naming the file); base colour textures are baked into vertex colours.
FishRig make_fish_rig(const FishDesc& desc);

// The gait at a moment of the shot, with what it has accumulated so far.
struct SwimState {
  double time = 0;           // seconds
  double phase = 0;          // body wave phase, radians, accumulated (never decreasing)
  double fin_phase = 0;      // the paired and median fins' beat phase, accumulated, with the gait's offset
  double distance = 0;       // metres swum (travelling fish)
  double speed = 0;          // body lengths per second now (0: not given)
  double frequency = 0;      // body wave beats per second now
  deform::WaveMix wave;      // the body wave now: a blend of gaits, recruited by speed
  deform::FinGait fins;      // fin amplitudes now, blended as the wave
};

// The state at a frame: rates summed frame by frame (phase += 2π f dt; the
// way a rate that changes during the shot must be integrated, references.md),
// so that a speed change never runs the wave backwards.
SwimState swim_state(const FishDesc& desc, double frame, double frame_rate);
// The steady gait of `desc` (its changes ignored) at the given phase, not travelling.
SwimState steady_state(const FishDesc& desc, double phase);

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

// Where a following camera moves: the displacement of the fish's middle from
// where it was at the first frame.
Vec3f follow_offset(const FishRig& rig, const SwimState& state);

// A fin's axis at a moment of the gait (the one above, at its phases).
deform::ControlAxis move_fin(const FinRig& fin, const SwimState& state);

// The undeformed fish: its rest axis and mesh.
FishPose rest_pose(const FishRig& rig);

// Fins first, in rest space, on their own axes; then the body wave moves the
// control points and distance preservation restores every control-polygon
// edge, walking from the head; a travelling fish's axis is then laid along
// its path. Reuses the storage of `pose` (a render loop poses into the same
// one every frame).
void pose_fish(const FishRig& rig, const SwimState& state, FishPose& pose);
// The same with the body axis' control points given (a figure's hand-moved
// axis, in world space), the fins as `state` moves them.
void pose_fish(const FishRig& rig, const SwimState& state, std::vector<Vec3d> axis_points, FishPose& pose);
FishPose pose_fish(const FishRig& rig, const SwimState& state);
// The steady gait at a phase (steady_state).
FishPose pose_fish(const FishRig& rig, double phase);

}  // namespace finray::app
