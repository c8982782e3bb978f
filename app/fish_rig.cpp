#include "app/fish_rig.h"

#include <cmath>
#include <numbers>

#include "deform/body_wave.h"
#include "deform/distance.h"
#include "app/json_reader.h"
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

// Each vertex of a textured material takes the texture's colour at its UV:
// the renderer shades with vertex colours, so this keeps a model's pattern.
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
    for (std::size_t t = 0; t < mesh.triangle_part.size(); ++t)
      if (mesh.parts[mesh.triangle_part[t]].material == m)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
          mesh.colors[i] = sample(img, mesh.uvs[i]);
        }
  }
  return warnings;
}

}  // namespace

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
    } catch (const std::runtime_error& e) {
      throw SceneError(e.what());
    }
  }

  // Place the fish in the world: turn by the heading about +y, then move.
  const float h = radians(desc.heading_deg), c = std::cos(h), s = std::sin(h);
  auto place = [&](Vec3f p) { return Vec3f{c * p.x + s * p.z, p.y, -s * p.x + c * p.z} + desc.position; };
  auto turn = [&](Vec3f n) { return Vec3f{c * n.x + s * n.z, n.y, -s * n.x + c * n.z}; };
  for (Vec3f& p : rig.model.mesh.positions) p = place(p);
  for (Vec3f& n : rig.model.mesh.normals) n = turn(n);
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
  return rig;
}

double swim_phase(const FishDesc& desc, int frame, double frame_rate) {
  double phase = 0;
  const double dt = 1.0 / frame_rate;
  for (int k = 0; k < frame; ++k) phase += 2 * std::numbers::pi * desc.wave.frequency * dt;
  return phase;
}

void pose_fish(const FishRig& rig, double phase, FishPose& pose) {
  std::vector<Vec3d> targets = deform::body_wave_targets(rig.rest_axis, rig.desc.wave, phase, rig.model.length);
  if (rig.desc.preserve_length != LengthPreservation::none)
    targets = deform::preserve_distances(rig.rest_axis.points, targets, 0);
  pose.axis = deform::remake_control_axis(rig.rest_axis, std::move(targets), rig.axis_options);
  pose.samples = deform::sample_axis_like(rig.rest_samples, pose.axis);
  const Mesh& rest = rig.model.mesh;
  pose.positions.resize(rest.positions.size());
  pose.normals.resize(rest.normals.size());
  deform::deform_mesh(rig.rest_samples, pose.samples, rig.binding, rest.positions, rest.normals, pose.positions,
                      pose.normals);
}

FishPose pose_fish(const FishRig& rig, double phase) {
  FishPose pose;
  pose_fish(rig, phase, pose);
  return pose;
}

}  // namespace finray::app
