#include "app/shot/helpers.h"

#include <algorithm>
#include <array>
#include <map>

#include "app/scene/json_reader.h"
#include "core/shapes.h"
#include "deform/bind.h"

namespace finray::app {
namespace {

enum Colour : std::uint32_t { kRed, kYellow, kWhite, kGrey, kGreen, kBlue, kColours };

// Sizes in body lengths.
constexpr float kPointRadius = 0.016f;
constexpr float kFinVertexRadius = 0.0035f;
constexpr float kCurveRadius = 0.0045f;
constexpr float kLineRadius = 0.0018f;
constexpr float kArrowRadius = 0.0035f;
constexpr float kArrowLength = 0.09f;
constexpr int kCurveSamples = 96;

// World points of rest-space points carried by the body as posed: bound to
// the rest spine and rebuilt on the deformed one, as the mesh is.
std::vector<Vec3f> carry(const swim::Rig& rig, const swim::FishPose& pose, std::vector<Vec3f> points) {
  const deform::Binding binding = deform::bind_to_axis(rig.rest_samples, points);
  std::vector<Vec3f> out(points.size());
  deform::deform_positions(pose.samples, binding, points, out);
  return out;
}

std::vector<Vec3f> curve_points(const deform::ControlAxis& axis, int samples) {
  std::vector<Vec3f> line;
  for (int k = 0; k <= samples; ++k) line.push_back(to_float(deform::eval_point(axis, double(k) / samples)));
  return line;
}

const fish::FinAxis& chosen_fin(const swim::Rig& rig, const std::string& name) {
  for (const fish::FinAxis& fin : rig.fin_axes)
    if (fin.part == name) return fin;
  std::string names;
  for (const fish::FinAxis& fin : rig.fin_axes) names += (names.empty() ? "" : ", ") + fin.part;
  throw SceneError("helpers: the fish has no fin \"" + name + "\" (its fins: " + (names.empty() ? "none" : names) +
                   ")");
}

const swim::FinRig& moving_fin(const swim::Rig& rig, const std::string& name) {
  chosen_fin(rig, name);  // names the fins when there is no such fin at all
  for (const swim::FinRig& fin : rig.fins)
    if (fin.axis.part == name) return fin;
  throw SceneError("helpers: fin \"" + name + "\" does not move in this gait, so it has no axis of its own");
}

void append_sphere(Mesh& mesh, Vec3f centre, float radius, std::uint32_t part, int rings = 6) {
  append_geometry(mesh, make_uv_sphere(centre, radius, rings, part));
}

}  // namespace

std::vector<Material> helper_materials() {
  auto flat = [](const char* name, Vec3f colour) {
    return Material{.name = name, .base_color = colour, .roughness = 0.35f, .specular = 0.5f};
  };
  return {flat("helper_red", {0.8f, 0.03f, 0.02f}),    flat("helper_yellow", {0.9f, 0.7f, 0.03f}),
          flat("helper_white", {0.85f, 0.85f, 0.85f}), flat("helper_grey", {0.25f, 0.25f, 0.25f}),
          flat("helper_green", {0.04f, 0.6f, 0.05f}),  flat("helper_blue", {0.03f, 0.12f, 0.8f})};
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> fin_outline(const Mesh& mesh,
                                                                 const std::vector<std::uint32_t>& vertices) {
  std::vector<bool> in(mesh.positions.size(), false);
  for (std::uint32_t v : vertices) in.at(v) = true;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const std::uint32_t* tri = &mesh.indices[3 * t];
    if (!in[tri[0]] || !in[tri[1]] || !in[tri[2]]) continue;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& [edge, n] : uses)
    if (n == 1) out.push_back(edge);
  return out;
}

Mesh helper_mesh(const HelperDesc& desc, const swim::Rig& rig, const swim::SwimState& state, const swim::FishPose& pose,
                 std::uint32_t first_material) {
  Mesh mesh;
  const std::array<const char*, kColours> names = {"helper_red",  "helper_yellow", "helper_white",
                                                   "helper_grey", "helper_green",  "helper_blue"};
  for (std::uint32_t c = 0; c < kColours; ++c) mesh.parts.push_back({names[c], first_material + c});
  const float s = rig.model.length * desc.scale;
  auto points_of = [](const std::vector<Vec3d>& p) {
    std::vector<Vec3f> out;
    for (const Vec3d& q : p) out.push_back(to_float(q));
    return out;
  };
  const std::vector<Vec3f> control = points_of(pose.axis.points);

  if (desc.rest_control_points)
    for (const Vec3d& p : rig.rest_axis.points) append_sphere(mesh, to_float(p), 0.8f * kPointRadius * s, kGrey);
  if (desc.control_points)
    for (Vec3f p : control) append_sphere(mesh, p, kPointRadius * s, kRed);
  if (desc.control_polygon)
    for (std::size_t j = 0; j + 1 < control.size(); ++j) {
      const std::array<Vec3f, 2> edge = {control[j], control[j + 1]};
      append_tube(mesh, edge, kLineRadius * s, kWhite);
    }
  if (desc.control_curve) append_tube(mesh, curve_points(pose.axis, kCurveSamples), kCurveRadius * s, kYellow);
  if (desc.sub_axes)
    for (std::size_t j = 0; j < control.size(); ++j) {
      const Frame& f = pose.axis.sub_axes[j];
      const Vec3f p = control[j];
      append_arrow(mesh, p, p + to_float(f.e1) * (kArrowLength * s), kArrowRadius * s, kRed);
      append_arrow(mesh, p, p + to_float(f.e2) * (kArrowLength * s), kArrowRadius * s, kGreen);
      append_arrow(mesh, p, p + to_float(f.e3) * (kArrowLength * s), kArrowRadius * s, kBlue);
    }
  if (desc.bound_vertex) {
    const std::uint32_t i = *desc.bound_vertex;
    if (i >= pose.positions.size())
      throw SceneError("helpers: \"bound_vertex\" " + std::to_string(i) + " is not a vertex of the fish (it has " +
                       std::to_string(pose.positions.size()) + ")");
    const deform::Binding& binding = pose.finned_binding.vertices.empty() ? rig.binding : pose.finned_binding;
    const deform::BoundVertex& b = binding.vertices[i];
    const deform::AxisSample m = deform::eval_sampled(pose.samples, b.station);
    // P = M(t) + u e2 + v e3 (3.1): M, then u along e2, then v along e3, reaching P.
    const Vec3f corner = m.origin + m.e2 * b.u;
    append_sphere(mesh, m.origin, 0.7f * kPointRadius * s, kYellow);
    append_sphere(mesh, pose.positions[i], 0.7f * kPointRadius * s, kRed);
    append_arrow(mesh, m.origin, corner, kArrowRadius * s, kGreen);
    append_arrow(mesh, corner, corner + m.e3 * b.v, kArrowRadius * s, kBlue);
    const std::array<Vec3f, 2> mp = {m.origin, pose.positions[i]};
    append_tube(mesh, mp, kLineRadius * s, kWhite);
  }
  for (const std::string& name : desc.fin_vertices)
    for (std::uint32_t v : chosen_fin(rig, name).vertices)
      append_sphere(mesh, pose.positions[v], kFinVertexRadius * s, kRed, 3);
  for (const std::string& name : desc.fin_outlines)
    for (const auto& [a, b] : fin_outline(rig.model.mesh, chosen_fin(rig, name).vertices)) {
      const std::array<Vec3f, 2> edge = {pose.positions[a], pose.positions[b]};
      append_tube(mesh, edge, 0.6f * kLineRadius * s, kWhite, 6);
    }
  for (const std::string& name : desc.fin_axes) {
    const deform::ControlAxis axis = swim::move_fin(moving_fin(rig, name), state);
    for (Vec3f p : carry(rig, pose, points_of(axis.points))) append_sphere(mesh, p, 0.6f * kPointRadius * s, kRed);
    append_tube(mesh, carry(rig, pose, curve_points(axis, 32)), 0.7f * kCurveRadius * s, kYellow);
  }
  return mesh;
}

}  // namespace finray::app
