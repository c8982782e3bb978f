// Measurements of a posed fish against its rest pose (finray stats): does the
// body keep its length, do the mesh edges stretch, do the control edges hold.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "app/fish_rig.h"

namespace finray::app {

struct PoseStats {
  int frame = 0;
  double rest_body_length = 0;        // arc length of the rest spine over the bound vertices' stations, metres
  double body_length = 0;             // the same on the deformed spine
  double edge_stretch_rms = 0;        // RMS of |e'| / |e| - 1 over the mesh edges
  double control_edge_error_max = 0;  // max of | |P'_j - P'_j+1| / |P_j - P_j+1| - 1 |
  std::size_t excluded_vertices = 0;  // left unmoved (outside the axis, exclude policy)
  std::size_t bound_vertices = 0;     // moved by the axis
};

// Every edge of the mesh's triangles once, as (smaller, larger) vertex index.
std::vector<std::pair<std::uint32_t, std::uint32_t>> unique_edges(const Mesh& mesh);

// Arc length of a sampled spine between two stations, summed over 1024 chords.
double spine_length(const deform::SampledAxis& axis, double from, double to);

PoseStats measure_pose(const FishRig& rig, const FishPose& pose,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

}  // namespace finray::app
