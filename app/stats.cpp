#include "app/stats.h"

#include <algorithm>
#include <cmath>

namespace finray::app {

std::vector<std::pair<std::uint32_t, std::uint32_t>> unique_edges(const Mesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.indices[t + std::size_t(k)], b = mesh.indices[t + std::size_t((k + 1) % 3)];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

double spine_length(const deform::SampledAxis& axis, double from, double to) {
  constexpr int kChords = 1024;
  double length = 0;
  Vec3d prev = to_double(deform::eval_sampled(axis, from).origin);
  for (int k = 1; k <= kChords; ++k) {
    const Vec3d p = to_double(deform::eval_sampled(axis, lerp(from, to, double(k) / kChords)).origin);
    length += distance(p, prev);
    prev = p;
  }
  return length;
}

PoseStats measure_pose(const FishRig& rig, const FishPose& pose,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  PoseStats s;
  const deform::Binding& b = rig.binding;
  s.rest_body_length = spine_length(rig.rest_samples, b.station_min, b.station_max);
  s.body_length = spine_length(pose.samples, b.station_min, b.station_max);

  const std::vector<Vec3f>& rest = rig.model.mesh.positions;
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [i, j] : edges) {
    const double l0 = distance(rest[i], rest[j]);
    if (!(l0 > 0)) continue;  // degenerate edges (fin tips) have no stretch to speak of
    const double r = distance(pose.positions[i], pose.positions[j]) / l0 - 1;
    sum += r * r;
    ++n;
  }
  s.edge_stretch_rms = n ? std::sqrt(sum / double(n)) : 0;

  const auto& p0 = rig.rest_axis.points;
  const auto& p1 = pose.axis.points;
  for (std::size_t j = 0; j + 1 < p0.size(); ++j)
    s.control_edge_error_max =
        std::max(s.control_edge_error_max, std::abs(distance(p1[j], p1[j + 1]) / distance(p0[j], p0[j + 1]) - 1));

  // Offsets of the spine's ends across the body, in the wave's plane, as the rest frames there see them.
  auto offset = [&](double station) {
    const deform::AxisSample r = deform::eval_sampled(rig.rest_samples, station);
    const Vec3f across = rig.desc.wave.plane == deform::WavePlane::lateral ? r.e3 : r.e2;
    return dot(deform::eval_sampled(pose.samples, station).origin - r.origin, across) / rig.model.length;
  };
  s.head_offset = offset(b.station_min);
  s.tail_offset = offset(b.station_max);

  s.excluded_vertices = b.policy == deform::OutsidePolicy::exclude ? b.outside.size() : 0;
  s.bound_vertices = b.vertices.size() - s.excluded_vertices;
  return s;
}

FinStats measure_fins(const FishRig& rig, const FishPose& pose, const FishPose& still) {
  FinStats s;
  std::size_t moved = 0, total = 0;
  for (const FinRig& fin : rig.fins) {
    const double length = distance(fin.axis.root, fin.axis.tip);
    for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
      const std::uint32_t i = fin.vertices[j];
      const double d = distance(pose.positions[i], still.positions[i]);
      if (fin.binding.vertices[j].station < 1e-3 * length)
        s.fin_root_max_displacement = std::max(s.fin_root_max_displacement, d);
      moved += d > 0.01 * length;
      ++total;
    }
  }
  s.fin_deformed_fraction = total ? double(moved) / double(total) : 0;
  return s;
}

}  // namespace finray::app
