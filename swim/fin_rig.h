// A fin on its own control axis (docs/method.md §5): the fin's vertices bound
// to an axis of their own, which the gait rows, flaps, feathers, waves or
// flexes before the body axis carries the fin with the body.
#pragma once

#include <cstdint>
#include <vector>

#include "deform/bind.h"
#include "deform/control_axis.h"
#include "deform/sampled_axis.h"
#include "fish/fish_model.h"
#include "swim/gait.h"

namespace finray::swim {

// How a paired fin's control points are spaced along it (docs/method.md §5).
enum class FinSpacing {
  clustered,  // the 3 control points nearest the root close together (the default)
  even,       // evenly spaced, as in Fig. 4.2: too little of the fin deforms (Fig. 4.3)
};

// A paired fin's axis runs from the root to the tip with 5 control points,
// the 3 nearest the root clustered and fixed, the outer 2 turned about the
// joint; a median or caudal fin's runs along its base or span with 9 evenly
// spaced points whose sub-axes turn (twist) to swing the fin's rays. The
// fin's vertices are bound to it by projection (4.1).
struct FinRig {
  fish::FinAxis axis;
  std::vector<std::uint32_t> vertices;  // the fin's vertices in the fish mesh
  std::vector<Vec3f> rest_positions;    // theirs, in the same order
  std::vector<Vec3f> rest_normals;
  std::vector<std::uint32_t> roots;  // indices into `vertices`: where the fin joins the body
  std::vector<float> weights;        // how much of the fin's own motion each vertex takes: 0 at the roots
  Vec3d long_axis;                   // the body's snout-to-tail direction, which flapping turns about
  double lateral_sign = 1;           // caudal: +1 when the fin axis' e3 is the body's e3
  deform::ControlAxis rest_axis;
  deform::SampledAxis rest_samples;
  deform::Binding binding;
};

// The rig of one fin of the mesh; `long_axis` the body's snout-to-tail direction.
FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, Vec3d long_axis,
                    FinSpacing spacing = FinSpacing::clustered);
// Rowing: a paired fin's axis with its outer control points turned by `angle`
// radians about the hinge through the root (docs/method.md §5).
deform::ControlAxis row_fin(const FinRig& fin, double angle);

// The fin's axis as the gait moves it: paired fins row, flap and feather at
// the fin phase; median fins carry a wave of ray angle back along their base;
// the caudal fin's lobes lag the tail's motion (`tail_phase`, the body
// wave's phase at the tail).
deform::ControlAxis move_fin(const FinRig& fin, const FinGait& gait, double fin_phase, double tail_phase);
// The same at a moment of the gait, at its phases.
deform::ControlAxis move_fin(const FinRig& fin, const SwimState& state);

// Whether a fin of `kind` moves on its own in some gait of the swim (else it
// stays bound to the body alone).
bool fin_moves(const Swim& swim, fish::FinKind kind);

}  // namespace finray::swim
