// Binding a mesh to a control axis (method.md §2, eq. 3.1) and reconstructing
// it from a changed axis (eq. 3.2).
//
// Each vertex P is stored as its parameter t of the closest curve point M(t)
// and its coordinates in the frame there. For t inside (0, 1) the closest
// point makes MP perpendicular to e1, so the e1 coordinate w is zero up to the
// solver's tolerance and P = M(t) + u e2 + v e3 (3.1); keeping w as well makes
// an unchanged axis reproduce every vertex exactly.
//
// A vertex whose closest point is an end of the curve with P beyond it (its
// orthogonal projection would fall outside [0, 1]) is "outside". The thesis
// excludes such vertices; finray by default carries them rigidly with the end
// frame, P' = M'(end) + w e1' + u e2' + v e3', so that nothing tears.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/vecmath.h"
#include "deform/control_axis.h"

namespace finray::deform {

enum class OutsidePolicy {
  carry_rigidly,  // move with the end frame (default)
  exclude,        // leave unmoved (the thesis, §3.1.1)
};

struct BoundVertex {
  double t = 0;         // curve parameter of the closest point M(t)
  Vec3d local;          // (w, u, v): coordinates along e1, e2, e3 of the frame at t
  Vec3d local_normal;   // the vertex normal in the same frame
  bool outside = false; // its projection fell outside [0, 1]
};

struct Binding {
  std::vector<BoundVertex> vertices;
  OutsidePolicy policy = OutsidePolicy::carry_rigidly;
  std::size_t outside_count = 0;  // vertices beyond either end of the curve
  double t_min = 1, t_max = 0;    // parameter range of the vertices that are inside
};

// Globally closest point of the curve to p: a dense search over samples, then
// safeguarded Newton on (C(t) - p)·C'(t) = 0 inside the bracket around the
// best sample. Ties go to the smaller t, so the result is deterministic.
double closest_parameter(const ControlAxis& axis, Vec3d p);

// `normals` may be empty (then deform_normals is not available).
Binding bind_to_axis(const ControlAxis& axis, std::span<const Vec3f> positions, std::span<const Vec3f> normals = {},
                     OutsidePolicy policy = OutsidePolicy::carry_rigidly);

// Reconstruction (3.2). `rest_positions` supplies the unmoved positions of
// excluded vertices. Outputs are resized to the vertex count.
void deform_positions(const ControlAxis& deformed, const Binding& binding, std::span<const Vec3f> rest_positions,
                      std::vector<Vec3f>& positions);
// Positions and normals together; each normal is turned by the same frame
// rotation as its vertex (exact for the rigid part of the motion).
void deform_mesh(const ControlAxis& deformed, const Binding& binding, std::span<const Vec3f> rest_positions,
                 std::span<const Vec3f> rest_normals, std::vector<Vec3f>& positions, std::vector<Vec3f>& normals);

}  // namespace finray::deform
