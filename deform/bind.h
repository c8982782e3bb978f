// Binding a mesh to a control axis (docs/method.md §2, eq. 3.1) and reconstructing
// it from a changed axis (eq. 3.2), on the sampled axis of sampled_axis.h.
//
// Each vertex P is stored as the station of its closest spine point M and its
// coordinates (w, u, v) along (e1, e2, e3) of the frame there: 16 bytes. At
// the closest point MP is perpendicular to e1, so w is zero up to the
// sampling (P = M + u e2 + v e3, eq. 3.1); keeping w as well makes an
// unchanged axis reproduce every vertex exactly, and lets vertices beyond the
// ends ride on the end frames.
//
// The closest point is found globally: a search over every 64th sample, then
// over every 8th between the best one's neighbours, then over every sample
// between the best 8th's neighbours, then a projection onto the two polyline
// segments at the best sample. Ties go to the smaller station, so results are
// deterministic and independent of the thread count.
//
// A vertex whose closest point is an end of the spine with P beyond it is
// "outside" (its orthogonal projection would fall outside [0, 1]). The thesis
// excludes such vertices; by default finray carries them rigidly with the end
// frame, P' = M'(end) + w e1' + u e2' + v e3', so that nothing tears.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/vecmath.h"
#include "deform/sampled_axis.h"

namespace finray::deform {

enum class OutsidePolicy {
  carry_rigidly,  // move with the end frame (default)
  exclude,        // leave unmoved (the thesis, §3.1.1)
};

struct BoundVertex {
  float station = 0;          // where along the spine (SampledAxis::stations)
  float w = 0, u = 0, v = 0;  // coordinates along e1, e2, e3 of the frame there
};
static_assert(sizeof(BoundVertex) == 16);

struct Binding {
  std::vector<BoundVertex> vertices;
  std::vector<std::uint32_t> outside;  // vertices beyond either end of the spine, ascending
  OutsidePolicy policy = OutsidePolicy::carry_rigidly;
  double station_min = 0, station_max = 0;  // station range of the vertices inside
};

// Throws std::invalid_argument for a non-finite position.
Binding bind_to_axis(const SampledAxis& axis, std::span<const Vec3f> positions,
                     OutsidePolicy policy = OutsidePolicy::carry_rigidly);

// Re-expresses the listed vertices at their bound stations: (w, u, v) become
// the coordinates of positions[i] in the rest frame at vertex i's station.
// For a local deformation done first in rest space (a fin on its own axis):
// the vertices keep their place along the spine, and the spine then carries
// them, so a fin root that the fin deformation leaves still moves exactly
// with the body.
void rebind_at_stations(const SampledAxis& rest, Binding& binding, std::span<const std::uint32_t> vertices,
                        std::span<const Vec3f> positions);

// Reconstruction (3.2) on the deformed axis, sampled like the rest axis
// (sample_axis_like). `rest_positions` supplies excluded vertices, and the
// rest end of the optional per-vertex `weights` blend: P = rest + w (P' - rest),
// w in [0, 1] (1 = fully deformed; for masks and fin roots).
void deform_positions(const SampledAxis& deformed, const Binding& binding, std::span<const Vec3f> rest_positions,
                      std::span<Vec3f> positions, std::span<const float> weights = {});

// Positions as deform_positions, and normals turned by the rotation that
// takes each vertex's rest frame to its deformed frame (exact for the rigid
// part of the motion). A normal keeps its length (unit stays unit to 1e-6);
// blended by weights it is renormalised. One pass over the binding.
void deform_mesh(const SampledAxis& rest, const SampledAxis& deformed, const Binding& binding,
                 std::span<const Vec3f> rest_positions, std::span<const Vec3f> rest_normals, std::span<Vec3f> positions,
                 std::span<Vec3f> normals, std::span<const float> weights = {});

}  // namespace finray::deform
