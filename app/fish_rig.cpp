#include "app/fish_rig.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "app/json_reader.h"
#include "deform/body_wave.h"
#include "deform/distance.h"
#include "fish/gltf_model.h"
#include "fish/tuna.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

// Bilinear sample of a linear image at glTF texture coordinates (origin top
// left, wrapping).
Vec3f sample(const render::Image& img, Vec2f uv) {
  const float x = (uv.x - std::floor(uv.x)) * float(img.width) - 0.5f;
  const float y = (uv.y - std::floor(uv.y)) * float(img.height) - 0.5f;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int i, int j) {
    return img.at(((i % img.width) + img.width) % img.width, ((j % img.height) + img.height) % img.height);
  };
  return lerp(lerp(at(x0, y0), at(x0 + 1, y0), fx), lerp(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

// Each vertex of a textured material takes the texture's colour at its UV,
// times its COLOR_0 if it has one (glTF multiplies the two): the renderer
// shades with vertex colours, so this keeps a model's pattern.
std::vector<std::string> bake_base_color(fish::GltfFish& f) {
  std::vector<std::string> warnings;
  Mesh& mesh = f.model.mesh;
  for (std::size_t m = 0; m < f.base_color_textures.size(); ++m) {
    const std::filesystem::path& tex = f.base_color_textures[m];
    if (tex.empty()) continue;
    if (mesh.uvs.empty()) {
      warnings.push_back("material \"" + f.model.materials[m].name + "\": a texture but no TEXCOORD_0, not used");
      continue;
    }
    if (!std::filesystem::is_regular_file(tex)) {
      warnings.push_back("texture " + tex.string() + " is missing: using the base colour factor");
      continue;
    }
    const render::Image img = render::read_image(tex);
    if (mesh.colors.empty()) mesh.colors.assign(mesh.positions.size(), {1, 1, 1});
    std::vector<bool> done(mesh.positions.size(), false);
    for (std::size_t t = 0; t < mesh.triangle_part.size(); ++t)
      if (mesh.parts[mesh.triangle_part[t]].material == m)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
          if (!done[i]) mesh.colors[i] *= sample(img, mesh.uvs[i]), done[i] = true;
        }
  }
  return warnings;
}

// v turned about +y by the fish's heading.
Vec3f turn_by_heading(Vec3f v, float heading_deg) {
  const float h = radians(heading_deg), c = std::cos(h), s = std::sin(h);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// What a rate (per second) adds up to by a frame, summed frame by frame: the
// way a rate that changes during the shot must be integrated (references.md).
double accumulate_over_frames(int frame, double frame_rate, double per_second) {
  double total = 0;
  for (int k = 0; k < frame; ++k) total += per_second / frame_rate;
  return total;
}

}  // namespace

// Fractions of the root-to-tip distance at which the fin axis' control points
// sit: three clustered at the root and held, two outside them; or evenly, the
// layout of Fig. 4.2 that deforms too little of the fin (Fig. 4.3).
constexpr double kClusteredFinStations[5] = {0.0, 0.06, 0.12, 0.55, 1.0};
constexpr double kEvenFinStations[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
constexpr std::size_t kFixedFinPoints = 3;

FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, FinSpacing spacing) {
  FinRig fin;
  fin.axis = axis;
  std::uint32_t part = 0;
  while (part < mesh.parts.size() && mesh.parts[part].name != axis.part) ++part;
  if (part == mesh.parts.size()) throw std::invalid_argument("no fin part \"" + axis.part + "\"");
  std::vector<bool> in(mesh.positions.size(), false);
  for (std::size_t t = 0; t < mesh.triangle_part.size(); ++t)
    if (mesh.triangle_part[t] == part)
      for (int k = 0; k < 3; ++k) in[mesh.indices[3 * t + std::size_t(k)]] = true;
  for (std::uint32_t i = 0; i < in.size(); ++i)
    if (in[i]) {
      fin.vertices.push_back(i);
      fin.rest_positions.push_back(mesh.positions[i]);
      fin.rest_normals.push_back(mesh.normals[i]);
    }
  std::vector<Vec3d> points;
  for (double s : spacing == FinSpacing::clustered ? kClusteredFinStations : kEvenFinStations)
    points.push_back(lerp(to_double(axis.root), to_double(axis.tip), s));
  // The frame comes from V (method.md §5): e2 is V's part across the axis.
  fin.rest_axis = deform::make_control_axis(std::move(points), {.up = to_double(axis.reference)});
  // On a straight axis the closest point is the projection (4.1); arc-length
  // stations make the station |AB| t.
  fin.rest_samples = deform::sample_axis(fin.rest_axis, {.stations = deform::Stations::arc_length, .samples = 256});
  fin.binding = deform::bind_to_axis(fin.rest_samples, fin.rest_positions);
  return fin;
}

deform::ControlAxis row_fin(const FinRig& fin, double angle) {
  std::vector<Vec3d> points = fin.rest_axis.points;
  const Vec3d k = normalize(to_double(fin.axis.hinge)), joint = to_double(fin.axis.root);
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t i = kFixedFinPoints; i < points.size(); ++i) {
    const Vec3d v = points[i] - joint;
    points[i] = joint + v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));  // Rodrigues
  }
  return deform::remake_control_axis(fin.rest_axis, std::move(points), {.up = to_double(fin.axis.reference)});
}

FishRig make_fish_rig(const FishDesc& desc) {
  FishRig rig;
  rig.desc = desc;
  if (desc.model.empty()) {
    rig.model = fish::make_tuna({desc.length, desc.rings, desc.ring_vertices});
  } else {
    try {
      fish::GltfFish loaded = fish::load_gltf_fish(desc.model, {desc.mesh, desc.head, desc.up});
      rig.warnings = bake_base_color(loaded);
      rig.warnings.insert(rig.warnings.begin(), loaded.warnings.begin(), loaded.warnings.end());
      rig.model = std::move(loaded.model);
    } catch (const std::exception& e) {  // the loader's messages name the file
      throw SceneError(e.what());
    }
  }

  // Place the fish in the world: turn by the heading about +y, then move.
  auto turn = [&](Vec3f v) { return turn_by_heading(v, desc.heading_deg); };
  auto place = [&](Vec3f p) { return turn(p) + desc.position; };
  for (Vec3f& p : rig.model.mesh.positions) p = place(p);
  for (Vec3f& n : rig.model.mesh.normals) n = turn(n);
  for (fish::FinAxis& fin : rig.model.fins) {
    fin.root = place(fin.root), fin.tip = place(fin.tip);
    fin.reference = turn(fin.reference), fin.hinge = turn(fin.hinge);
  }
  rig.model.axis_start = place(rig.model.axis_start);
  rig.model.axis_end = place(rig.model.axis_end);

  // Collinear control points at the Greville abscissae: a straight axis with
  // uniform speed, so t is proportional to the distance from the snout.
  rig.axis_options.degree = desc.degree;
  rig.axis_options.up = to_double(rig.model.up);
  const auto basis = deform::make_bspline_basis(desc.control_points, desc.degree);
  std::vector<Vec3d> points;
  for (double g : deform::greville_abscissae(basis))
    points.push_back(lerp(to_double(rig.model.axis_start), to_double(rig.model.axis_end), g));
  rig.rest_axis = deform::make_control_axis(std::move(points), rig.axis_options);
  const bool by_length = desc.preserve_length == LengthPreservation::arc_length;
  rig.rest_samples = deform::sample_axis(
      rig.rest_axis, {.stations = by_length ? deform::Stations::arc_length : deform::Stations::parameter});
  rig.binding = deform::bind_to_axis(rig.rest_samples, rig.model.mesh.positions);
  rig.walk = desc.preserve_length == LengthPreservation::none            ? deform::AxisWalk::none
             : desc.preserve_length == LengthPreservation::control_edges ? deform::AxisWalk::thesis
                                                                         : deform::AxisWalk::reach_tail;
  // A body bound by arc length has its tail where the rest spine ends, however the deformed curve's length varies.
  rig.tail_arc_length = by_length ? rig.rest_samples.last_station() : 0.0;
  if (desc.pectoral_amplitude_deg > 0)
    for (const fish::FinAxis& fin : rig.model.fins) rig.fins.push_back(make_fin_rig(rig.model.mesh, fin));
  return rig;
}

Vec3f swim_offset(const FishDesc& desc, int frame, double frame_rate, float body_length) {
  if (!desc.travel) return {};
  const double distance = accumulate_over_frames(frame, frame_rate, desc.speed * body_length);
  return turn_by_heading(Vec3f{-1, 0, 0}, desc.heading_deg) * float(distance);  // heading 0 swims toward -x
}

double swim_phase(const FishDesc& desc, int frame, double frame_rate) {
  return accumulate_over_frames(frame, frame_rate, 2 * std::numbers::pi * desc.wave.frequency);
}

void pose_fish(const FishRig& rig, double phase, FishPose& pose) {
  pose.axis = deform::remake_control_axis(
      rig.rest_axis,
      deform::swim_axis_points(rig.rest_axis, rig.desc.wave, phase, rig.model.length, rig.walk, rig.tail_arc_length),
      rig.axis_options);
  pose.samples = deform::sample_axis_like(rig.rest_samples, pose.axis);
  const Mesh& rest = rig.model.mesh;
  pose.positions.resize(rest.positions.size());
  pose.normals.resize(rest.normals.size());
  if (rig.fins.empty()) {
    deform::deform_mesh(rig.rest_samples, pose.samples, rig.binding, rest.positions, rest.normals, pose.positions,
                        pose.normals);
    return;
  }
  // Fins first, in rest space, on their own axes; then the body axis carries
  // them (method.md §5): a fin's root, which its fixed control points hold
  // still, moves exactly with the body, so the fin never separates from it.
  if (pose.finned_positions.empty()) {
    pose.finned_positions = rest.positions;
    pose.finned_normals = rest.normals;
    pose.finned_binding = rig.binding;
  }
  const double amplitude = radians(float(rig.desc.pectoral_amplitude_deg));
  const double beat = std::sin(phase + radians(float(rig.desc.pectoral_phase_deg)));
  std::vector<Vec3f> p, n;
  for (const FinRig& fin : rig.fins) {
    const deform::SampledAxis moved = deform::sample_axis_like(fin.rest_samples, row_fin(fin, fin.axis.side * amplitude * beat));
    p.resize(fin.vertices.size());
    n.resize(fin.vertices.size());
    deform::deform_mesh(fin.rest_samples, moved, fin.binding, fin.rest_positions, fin.rest_normals, p, n);
    for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
      pose.finned_positions[fin.vertices[j]] = p[j];
      pose.finned_normals[fin.vertices[j]] = n[j];
    }
    deform::rebind_at_stations(rig.rest_samples, pose.finned_binding, fin.vertices, pose.finned_positions);
  }
  deform::deform_mesh(rig.rest_samples, pose.samples, pose.finned_binding, pose.finned_positions, pose.finned_normals,
                      pose.positions, pose.normals);
}

FishPose pose_fish(const FishRig& rig, double phase) {
  FishPose pose;
  pose_fish(rig, phase, pose);
  return pose;
}

}  // namespace finray::app
