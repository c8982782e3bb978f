// A fish as the rest of finray needs it: a mesh with named parts, its
// materials, and where its body control axis runs.
#pragma once

#include <string>
#include <vector>

#include "core/material.h"
#include "core/mesh.h"

namespace finray::fish {

enum class FinKind { pectoral, pelvic, dorsal, anal, caudal };

// A fin that moves on its own control axis (docs/method.md §5), and where that
// axis runs. Paired fins (pectoral, pelvic) have a straight axis from the
// middle of their root on the body to their tip, rowed about `hinge` and
// flapped about the body's long axis. Median fins (dorsal, anal) have theirs
// along the base, front to back, and caudal fins along the span, bottom to
// top, through the fin's root; their rays turn about it.
struct FinAxis {
  std::string part;  // name: the mesh part, or what found the fin ("pectoral_left", ...)
  FinKind kind = FinKind::pectoral;
  std::vector<std::uint32_t> vertices;  // the fin's vertices in the mesh
  std::vector<std::uint32_t> roots;     // those where it joins the body (empty: found by the rig)
  Vec3f root;                           // paired: on the body, where the fin joins it; else the axis' first end
  Vec3f tip;                            // paired: the far end of the fin; else the axis' other end
  Vec3f reference;                      // V, not parallel to tip - root: the fin axis' e2 is its part across the axis
  Vec3f hinge = {0, 1, 0};              // unit axis through the root that fore-aft rowing turns a paired fin about
  float side = 1;                       // +1 left, -1 right, 0 on the midline: mirrored fins move with mirrored angles
};

// "pectoral", "pelvic", "dorsal", "anal", "caudal": the scene file's spelling.
inline const char* name_of(FinKind kind) {
  constexpr const char* names[] = {"pectoral", "pelvic", "dorsal", "anal", "caudal"};
  return names[int(kind)];
}

struct FishModel {
  Mesh mesh;                        // rest pose, metres
  std::vector<Material> materials;  // indexed by mesh.parts[i].material
  Vec3f axis_start;                 // body axis start: just in front of the snout (docs/method.md §4)
  Vec3f axis_end;                   // body axis end: the tip of the caudal fin
  Vec3f up = {0, 1, 0};             // dorsal direction
  float length = 1;                 // body length, snout to caudal tip, metres
  std::vector<FinAxis> fins;        // fins that can move on their own (may be empty)
};

// The model made s times larger about the origin (a file in other units
// than metres). Directions (normals, up, fin hinges) are unchanged.
inline void scale(FishModel& m, float s) {
  for (Vec3f& p : m.mesh.positions) p *= s;
  m.axis_start *= s, m.axis_end *= s, m.length *= s;
  for (FinAxis& f : m.fins) f.root *= s, f.tip *= s, f.reference *= s;
}

}  // namespace finray::fish
