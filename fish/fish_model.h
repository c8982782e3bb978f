// A fish as the rest of finray needs it: a mesh with named parts, its
// materials, and where its body control axis runs.
#pragma once

#include <vector>

#include "core/material.h"
#include "core/mesh.h"

namespace finray::fish {

struct FishModel {
  Mesh mesh;                        // rest pose, metres
  std::vector<Material> materials;  // indexed by mesh.parts[i].material
  Vec3f axis_start;                 // body axis start: just in front of the snout (method.md §4)
  Vec3f axis_end;                   // body axis end: the tip of the caudal fin
  Vec3f up = {0, 1, 0};             // dorsal direction
  float length = 1;                 // body length, snout to caudal tip, metres
};

}  // namespace finray::fish
