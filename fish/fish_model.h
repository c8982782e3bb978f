// A fish as the rest of finray needs it: a mesh with named parts, its
// materials, and where its body control axis runs.
#pragma once

#include <string>
#include <vector>

#include "core/material.h"
#include "core/mesh.h"

namespace finray::fish {

// Where a fin's own control axis runs (method.md §5): a straight axis from
// the middle of the fin's root to its tip.
struct FinAxis {
  std::string part;         // the mesh part that is the fin
  Vec3f root;               // on the body, where the fin joins it
  Vec3f tip;                // the far end of the fin
  Vec3f reference;          // V, not parallel to tip - root: the fin axis' e2 is its part across the axis
  Vec3f hinge = {0, 1, 0};  // unit axis through the root that fore-aft rowing turns the fin about
  float side = 1;           // +1 left, -1 right: mirrored fins row with mirrored angles
};

struct FishModel {
  Mesh mesh;                        // rest pose, metres
  std::vector<Material> materials;  // indexed by mesh.parts[i].material
  Vec3f axis_start;                 // body axis start: just in front of the snout (method.md §4)
  Vec3f axis_end;                   // body axis end: the tip of the caudal fin
  Vec3f up = {0, 1, 0};             // dorsal direction
  float length = 1;                 // body length, snout to caudal tip, metres
  std::vector<FinAxis> fins;        // fins that can move on their own (may be empty)
};

}  // namespace finray::fish
