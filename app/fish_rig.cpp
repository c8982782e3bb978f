#include "app/fish_rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "app/json_reader.h"
#include "deform/body_wave.h"
#include "deform/distance.h"
#include "fish/fin_box.h"
#include "fish/fins.h"
#include "fish/gltf_model.h"
#include "fish/species.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

// Each textured material takes its textures (with their mip pyramids) for
// the renderer to sample at the mesh's uvs, per pixel.
std::vector<std::string> attach_textures(fish::GltfFish& f) {
  std::vector<std::string> warnings;
  const Mesh& mesh = f.model.mesh;
  // The texture of `image`; with `alpha`, its alpha channel too (when it has one).
  auto load = [&](std::size_t m, const fish::TextureImage& image, bool data,
                  std::shared_ptr<const Texture>* alpha = nullptr) -> std::shared_ptr<const Texture> {
    if (image.empty()) return nullptr;
    if (mesh.uvs.empty()) {
      warnings.push_back("material \"" + f.model.materials[m].name + "\": a texture but no TEXCOORD_0, not used");
      return nullptr;
    }
    if (!image.bytes && !std::filesystem::is_regular_file(image.file)) {
      warnings.push_back("texture " + image.file.string() + " is missing, not used");
      return nullptr;
    }
    std::optional<render::Image> a;
    render::Image img;
    try {
      img = image.bytes ? render::read_image(*image.bytes, image.mime, image.name, data, alpha ? &a : nullptr)
                        : render::read_image(image.file, data, alpha ? &a : nullptr);
    } catch (const std::exception& e) {
      warnings.push_back(std::string(e.what()) + ", not used");
      return nullptr;
    }
    if (a) *alpha = std::make_shared<Texture>(a->width, a->height, std::move(a->pixels));
    return std::make_shared<Texture>(img.width, img.height, std::move(img.pixels));
  };
  for (std::size_t m = 0; m < f.textures.size(); ++m) {
    Material& material = f.model.materials[m];
    // A cut-out material takes its alpha from the base colour texture.
    material.base_color_texture = load(m, f.textures[m].base_color, false,
                                       material.alpha_mode != AlphaMode::opaque ? &material.alpha_texture : nullptr);
    material.normal_texture = load(m, f.textures[m].normal, true);
    material.metallic_roughness_texture = load(m, f.textures[m].metallic_roughness, true);
    material.emission_texture = load(m, f.textures[m].emissive, false);
    material.normal_scale = f.textures[m].normal_scale;
  }
  return warnings;
}

// v turned about +y by the fish's heading.
Vec3f turn_by_heading(Vec3f v, float heading_deg) {
  const float h = radians(heading_deg), c = std::cos(h), s = std::sin(h);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// Rodrigues: v turned by `angle` about the unit axis k.
Vec3d rotate(Vec3d v, Vec3d k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
}

deform::FinGait mix(const deform::FinGait& a, const deform::FinGait& b, double w) {
  auto m = [w](double x, double y) { return x + (y - x) * w; };
  return {m(a.row_deg, b.row_deg),         m(a.flap_deg, b.flap_deg),
          m(a.feather_deg, b.feather_deg), m(a.phase_deg, b.phase_deg),
          m(a.median_wave_deg, b.median_wave_deg), m(a.median_wavelength, b.median_wavelength),
          m(a.caudal_flex_deg, b.caudal_flex_deg), m(a.ratio, b.ratio), m(a.spread, b.spread)};
}

// The gait at time t, without what it accumulates: the change under way (or
// the last one) blended from the gait before it.
struct Moment {
  double speed, frequency;
  deform::WaveMix wave;
  deform::FinGait fins;
};

Moment moment_at(const FishDesc& d, double t) {
  const deform::GaitPreset* from = &d.gait;
  const deform::GaitPreset* to = &d.gait;
  double speed_from = d.speed, speed_to = d.speed, f_from = d.gait.wave.frequency, f_to = f_from, w = 0;
  for (std::size_t i = 0; i < d.changes.size() && d.changes[i].time <= t; ++i) {
    const GaitChange& c = d.changes[i];
    from = i == 0 ? &d.gait : &d.changes[i - 1].gait;
    speed_from = i == 0 ? d.speed : d.changes[i - 1].speed;
    f_from = i == 0 ? d.gait.wave.frequency : d.changes[i - 1].frequency;
    to = &c.gait, speed_to = c.speed, f_to = c.frequency;
    w = c.blend > 0 ? smoothstep(c.time, c.time + c.blend, t) : 1.0;
  }
  Moment m;
  m.speed = speed_from + (speed_to - speed_from) * w;
  m.frequency = f_from + (f_to - f_from) * w;
  m.wave.from = from->wave, m.wave.to = to->wave, m.wave.weight = w;
  m.wave.gain_from = deform::body_recruitment(*from, m.speed);
  m.wave.gain_to = deform::body_recruitment(*to, m.speed);
  m.fins = mix(from->fins, to->fins, w);
  return m;
}

}  // namespace

// Fractions of the root-to-tip distance at which a paired fin axis' control
// points sit: three clustered at the root and held, two outside them; or
// evenly, the layout of Fig. 4.2 that deforms too little of the fin (Fig. 4.3).
constexpr double kClusteredFinStations[5] = {0.0, 0.06, 0.12, 0.55, 1.0};
constexpr double kEvenFinStations[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
constexpr std::size_t kFixedFinPoints = 3;
constexpr int kRayFinPoints = 9;  // median and caudal fin axes

FinRig make_fin_rig(const Mesh& mesh, const fish::FinAxis& axis, Vec3d long_axis, FinSpacing spacing) {
  FinRig fin;
  fin.axis = axis;
  fin.long_axis = normalize(long_axis);
  fin.vertices = axis.vertices;
  std::sort(fin.vertices.begin(), fin.vertices.end());
  if (fin.vertices.empty()) throw std::invalid_argument("fin \"" + axis.part + "\" has no vertices");
  for (std::uint32_t i : fin.vertices) {
    fin.rest_positions.push_back(mesh.positions[i]);
    fin.rest_normals.push_back(mesh.normals[i]);
  }
  std::vector<Vec3d> points;
  const bool paired = axis.kind == fish::FinKind::pectoral || axis.kind == fish::FinKind::pelvic;
  if (paired) {
    for (double s : spacing == FinSpacing::clustered ? kClusteredFinStations : kEvenFinStations)
      points.push_back(lerp(to_double(axis.root), to_double(axis.tip), s));
  } else {
    for (int k = 0; k < kRayFinPoints; ++k)
      points.push_back(lerp(to_double(axis.root), to_double(axis.tip), double(k) / (kRayFinPoints - 1)));
  }
  // The frame comes from V (method.md §5): e2 is V's part across the axis.
  fin.rest_axis = deform::make_control_axis(std::move(points), {.up = to_double(axis.reference)});
  // On a straight axis the closest point is the projection (4.1); arc-length
  // stations make the station |AB| t.
  fin.rest_samples = deform::sample_axis(fin.rest_axis, {.stations = deform::Stations::arc_length, .samples = 256});
  fin.binding = deform::bind_to_axis(fin.rest_samples, fin.rest_positions);
  // Roots: where the fin joins the body (fit_fin_axis found them), else a
  // paired fin's vertices at its axis' start, a median or caudal fin's along
  // the axis itself.
  const double length = distance(axis.root, axis.tip);
  if (!axis.roots.empty()) {
    for (std::uint32_t i : axis.roots)
      if (const auto it = std::lower_bound(fin.vertices.begin(), fin.vertices.end(), i);
          it != fin.vertices.end() && *it == i)
        fin.roots.push_back(std::uint32_t(it - fin.vertices.begin()));
  } else {
    double reach = 0;
    for (const deform::BoundVertex& b : fin.binding.vertices) reach = std::max(reach, double(std::abs(b.u)));
    for (std::uint32_t j = 0; j < fin.binding.vertices.size(); ++j) {
      const deform::BoundVertex& b = fin.binding.vertices[j];
      if (paired ? b.station < 1e-3 * length : std::abs(b.u) < 0.01 * reach) fin.roots.push_back(j);
    }
  }
  // The fin's own motion fades in from its roots over a tenth of its length,
  // so the roots stay exactly where the body puts them.
  fin.weights.assign(fin.vertices.size(), 1.0f);
  for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
    double nearest = 1e300;
    for (std::uint32_t r : fin.roots) nearest = std::min(nearest, double(distance(fin.rest_positions[j], fin.rest_positions[r])));
    fin.weights[j] = float(smoothstep(0.0, 0.1 * length, nearest));
  }
  fin.lateral_sign = dot(fin.rest_axis.sub_axes[0].e3, cross(fin.long_axis, to_double(axis.hinge))) >= 0 ? 1.0 : -1.0;
  return fin;
}

deform::ControlAxis row_fin(const FinRig& fin, double angle) {
  std::vector<Vec3d> points = fin.rest_axis.points;
  const Vec3d k = normalize(to_double(fin.axis.hinge)), joint = to_double(fin.axis.root);
  for (std::size_t i = kFixedFinPoints; i < points.size(); ++i) points[i] = joint + rotate(points[i] - joint, k, angle);
  return deform::remake_control_axis(fin.rest_axis, std::move(points), {.up = to_double(fin.axis.reference)});
}

deform::ControlAxis move_fin(const FinRig& fin, const deform::FinGait& g, double psi, double tail_phase) {
  const std::size_t n = fin.rest_axis.points.size();
  deform::AxisOptions options{.up = to_double(fin.axis.reference)};
  options.twist.assign(n, 0.0);
  std::vector<Vec3d> points = fin.rest_axis.points;
  const double side = fin.axis.side;
  switch (fin.axis.kind) {
    case fish::FinKind::pectoral: {
      // Rowing about the hinge, flapping about the body's long axis; backward
      // (the power stroke) is where the rowing angle grows, cos psi > 0.
      const double row = side * radians(g.row_deg) * std::sin(psi);
      const double flap = side * radians(g.flap_deg) * std::cos(psi);
      const Vec3d hinge = normalize(to_double(fin.axis.hinge)), joint = to_double(fin.axis.root);
      for (std::size_t i = kFixedFinPoints; i < n; ++i)
        points[i] = joint + rotate(rotate(points[i] - joint, fin.long_axis, flap), hinge, row);
      // Feathering: edge-on at mid-recovery, broadside at mid-power; a
      // negative amplitude swaps the strokes.
      const double f = radians(g.feather_deg);
      const double feather = std::abs(f) * 0.5 * (1 - (f >= 0 ? 1 : -1) * std::cos(psi));
      for (std::size_t i = kFixedFinPoints; i < n; ++i) options.twist[i] = side * feather;
      break;
    }
    case fish::FinKind::pelvic:
      break;  // pelvic fins hold still (they may still spread or fold)
    case fish::FinKind::dorsal:
    case fish::FinKind::anal:
      // A wave of ray angle running back along the base.
      for (std::size_t i = 0; i < n; ++i) {
        const double x = double(i) / double(n - 1);
        options.twist[i] = radians(g.median_wave_deg) *
                           std::sin(2 * std::numbers::pi * x / std::max(g.median_wavelength, 1e-3) - psi);
      }
      break;
    case fish::FinKind::caudal:
      // The trailing edge lags the tail's lateral velocity, h ~ sin(tail_phase):
      // bent toward where the tail has come from, the lobes more than the middle.
      for (std::size_t i = 0; i < n; ++i) {
        const double x = 2 * std::abs(double(i) / double(n - 1) - 0.5);
        options.twist[i] = fin.lateral_sign * radians(g.caudal_flex_deg) * (0.3 + 0.7 * x * x) * std::cos(tail_phase);
      }
      break;
  }
  return deform::remake_control_axis(fin.rest_axis, std::move(points), options);
}

namespace {

// What moves a fin of this kind in some gait of the shot (else it stays bound to the body alone).
bool fin_moves(const FishDesc& d, fish::FinKind kind) {
  auto moves = [kind](const deform::FinGait& g) {
    if (g.spread != 1) return true;
    switch (kind) {
      case fish::FinKind::pectoral: return g.row_deg != 0 || g.flap_deg != 0 || g.feather_deg != 0;
      case fish::FinKind::pelvic: return false;
      case fish::FinKind::dorsal:
      case fish::FinKind::anal: return g.median_wave_deg != 0;
      case fish::FinKind::caudal: return g.caudal_flex_deg != 0;
    }
    return false;
  };
  if (moves(d.gait.fins)) return true;
  for (const GaitChange& c : d.changes)
    if (moves(c.gait.fins)) return true;
  return false;
}

// The vertices a scene's fin region selects (fish coordinates: the model before it is placed).
std::vector<std::uint32_t> select(const fish::FishModel& model, const FinRegion& r) {
  const Mesh& mesh = model.mesh;
  std::vector<bool> in(mesh.positions.size(), true);
  if (!r.part.empty()) {
    std::fill(in.begin(), in.end(), false);
    for (std::uint32_t i : fish::part_vertices(mesh, r.part)) in[i] = true;
  }
  if (!r.vertices.empty()) {
    std::vector<bool> listed(mesh.positions.size(), false);
    for (std::uint32_t i : r.vertices) {
      if (i >= mesh.positions.size())
        throw SceneError("fin \"" + r.name + "\": vertex " + std::to_string(i) + " is out of range (the mesh has " +
                         std::to_string(mesh.positions.size()) + ")");
      listed[i] = true;
    }
    for (std::size_t i = 0; i < in.size(); ++i) in[i] = in[i] && listed[i];
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3f p = mesh.positions[i];
    if (!in[i]) continue;
    if (r.box && !(p.x >= r.box->first.x && p.y >= r.box->first.y && p.z >= r.box->first.z &&
                   p.x <= r.box->second.x && p.y <= r.box->second.y && p.z <= r.box->second.z))
      continue;
    if (r.sphere && distance(p, r.sphere->first) > r.sphere->second) continue;
    if (r.half_space && dot(p - r.half_space->first, r.half_space->second) < 0) continue;
    out.push_back(i);
  }
  if (out.size() < 3)
    throw SceneError("fin \"" + r.name + "\" selects " + std::to_string(out.size()) +
                     " vertices of the mesh: a fin needs at least 3");
  return out;
}

// The fins that move on their own, in fish coordinates.
std::vector<fish::FinAxis> choose_fins(const FishDesc& desc, const fish::FishModel& model) {
  std::vector<fish::FinAxis> fins;
  const FinSource source = fin_source(desc);
  if (source == FinSource::model) fins = model.fins;
  if (source == FinSource::automatic)
    for (const fish::FoundFin& f : fish::find_fins(model)) fins.push_back(f.fin);
  for (const FinRegion& r : desc.fin_regions) {
    try {
      fins.push_back(fish::fit_fin_axis(model, r.kind, select(model, r), r.name, r.side));
    } catch (const std::invalid_argument& e) {
      throw SceneError(e.what());
    }
  }
  return fins;
}

// Each control point's share of the body's mass, for recoil: the rest
// cross-section's area (from the bound vertices' extents, in 64 slices)
// spread onto the control points' stations by hat functions.
std::vector<double> control_point_mass(const FishRig& rig) {
  constexpr int kSlices = 64;
  std::vector<double> half_h(kSlices, 0), half_w(kSlices, 0);
  const double last = rig.rest_samples.last_station();
  for (const deform::BoundVertex& b : rig.binding.vertices) {
    const int k = std::clamp(int(b.station / last * kSlices), 0, kSlices - 1);
    half_h[k] = std::max(half_h[k], double(std::abs(b.u))), half_w[k] = std::max(half_w[k], double(std::abs(b.v)));
  }
  const std::vector<double> s = deform::control_point_stations(rig.rest_axis);
  std::vector<double> mass(s.size(), 0);
  for (int k = 0; k < kSlices; ++k) {
    const double x = (k + 0.5) / kSlices, area = half_h[k] * half_w[k];
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double lo = i > 0 ? s[i - 1] : s[i] - 1, hi = i + 1 < s.size() ? s[i + 1] : s[i] + 1;
      const double hat = x < s[i] ? (x - lo) / (s[i] - lo) : (hi - x) / (hi - s[i]);
      if (hat > 0) mass[i] += area * hat;
    }
  }
  return mass;
}

}  // namespace

FishRig make_fish_rig(const FishDesc& desc) {
  FishRig rig;
  rig.desc = desc;
  if (desc.model.empty()) {
    if (desc.species == "fin_box") {
      rig.model = fish::make_fin_box(desc.length);
    } else {
      const fish::Species* species = fish::find_species(desc.species);
      if (!species) throw SceneError("no procedural species \"" + desc.species + "\"");
      rig.model = species->make({desc.length, desc.rings, desc.ring_vertices});
    }
  } else {
    try {
      fish::GltfFish loaded = fish::load_gltf_fish(desc.model, {desc.mesh, desc.head, desc.up});
      rig.warnings = attach_textures(loaded);
      rig.warnings.insert(rig.warnings.begin(), loaded.warnings.begin(), loaded.warnings.end());
      rig.model = std::move(loaded.model);
      rig.texture_files = std::move(loaded.textures);
      rig.auto_rig = loaded.auto_rig;
    } catch (const std::exception& e) {  // the loader's messages name the file
      throw SceneError(e.what());
    }
  }
  if (desc.fin_source != FinSource::none) rig.fin_axes = choose_fins(desc, rig.model);
  if (desc.highlight_fins) {
    // Red pectoral, orange pelvic, yellow dorsal, green anal, blue caudal; the body grey.
    constexpr Vec3f kColours[] = {{0.8f, 0.02f, 0.02f}, {0.8f, 0.3f, 0.02f}, {0.8f, 0.7f, 0.02f},
                                  {0.05f, 0.6f, 0.05f}, {0.05f, 0.15f, 0.8f}};
    Mesh& mesh = rig.model.mesh;
    mesh.colors.assign(mesh.positions.size(), {0.5f, 0.5f, 0.5f});
    for (Material& m : rig.model.materials) m.base_color_texture.reset();  // flat colours only
    for (fish::GltfFish::MaterialTextures& t : rig.texture_files) t.base_color = {};
    for (const fish::FinAxis& fin : rig.fin_axes)
      for (std::uint32_t i : fin.vertices) mesh.colors[i] = kColours[int(fin.kind)];
  }

  // Place the fish in the world: turn by the heading about +y, then move.
  // A fish on a path starts along it: its snout at the first point, heading along the path.
  Vec3f position = desc.position;
  float heading = desc.heading_deg;
  if (!desc.path.empty()) {
    const deform::SwimPath& path = rig.path.emplace(desc.path, desc.path_closed);
    const Vec3d t = path.tangent(0);
    heading = float(std::atan2(t.z, -t.x) * 180 / std::numbers::pi);
    const Vec3f front = turn_by_heading(rig.model.axis_start, heading);
    position = to_float(path.position(0)) - front;
  }
  auto turn = [&](Vec3f v) { return turn_by_heading(v, heading); };
  auto place = [&](Vec3f p) { return turn(p) + position; };
  for (Vec3f& p : rig.model.mesh.positions) p = place(p);
  for (Vec3f& n : rig.model.mesh.normals) n = turn(n);
  for (std::vector<fish::FinAxis>* list : {&rig.fin_axes, &rig.model.fins})
    for (fish::FinAxis& fin : *list) {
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
  if (desc.recoil) rig.recoil_mass = control_point_mass(rig);
  if (desc.travel && !rig.path)  // straight ahead along the heading
    rig.path.emplace(std::vector<Vec3d>{rig.rest_axis.points.front(),
                                        rig.rest_axis.points.front() - normalize(to_double(rig.model.axis_end - rig.model.axis_start))},
                     false);
  const Vec3d long_axis = to_double(rig.model.axis_end - rig.model.axis_start);
  for (const fish::FinAxis& fin : rig.fin_axes)
    if (fin_moves(desc, fin.kind)) rig.fins.push_back(make_fin_rig(rig.model.mesh, fin, long_axis, desc.fin_spacing));
  return rig;
}

SwimState swim_state(const FishDesc& desc, double frame, double frame_rate) {
  SwimState s;
  Moment m = moment_at(desc, 0);
  // Whole frames, then the fraction of one (a shutter time between frames).
  for (int k = 0; k < int(std::ceil(frame)); ++k) {
    const double dt = std::min(1.0, frame - k) / frame_rate;
    s.phase += 2 * std::numbers::pi * m.frequency * dt;
    s.fin_phase += 2 * std::numbers::pi * m.frequency * m.fins.ratio * dt;
    if (desc.travel) s.distance += m.speed * desc.length * dt;
    m = moment_at(desc, (k + dt * frame_rate) / frame_rate);
  }
  s.time = frame / frame_rate;
  s.speed = m.speed, s.frequency = m.frequency;
  s.wave = m.wave, s.fins = m.fins;
  s.fin_phase += radians(m.fins.phase_deg);
  return s;
}

SwimState steady_state(const FishDesc& desc, double phase) {
  FishDesc d = desc;
  d.changes.clear();
  SwimState s = swim_state(d, 0, 1);
  s.phase = phase;
  s.fin_phase = phase * d.gait.fins.ratio + radians(d.gait.fins.phase_deg);
  return s;
}

Vec3f follow_offset(const FishRig& rig, const SwimState& state) {
  if (!rig.path) return {};
  const double middle = 0.5 * rig.model.length;
  return to_float(rig.path->position(state.distance - middle) - rig.path->position(-middle));
}

deform::ControlAxis move_fin(const FinRig& fin, const SwimState& state) {
  // The tail's phase, for the caudal fin's lag: where the wave is at s = 1.
  const double tail_phase = state.phase - 2 * std::numbers::pi / std::max(state.wave.to.wavelength, 1e-3);
  return move_fin(fin, state.fins, state.fin_phase, tail_phase);
}

FishPose rest_pose(const FishRig& rig) {
  FishPose pose;
  pose.axis = rig.rest_axis;
  pose.samples = rig.rest_samples;
  pose.positions = rig.model.mesh.positions;
  pose.normals = rig.model.mesh.normals;
  return pose;
}

void pose_fish(const FishRig& rig, const SwimState& state, FishPose& pose) {
  std::vector<Vec3d> points = deform::swim_axis_points(rig.rest_axis, state.wave, state.phase, rig.model.length,
                                                       rig.walk, rig.tail_arc_length, rig.recoil_mass);
  if (rig.path) {
    const Vec3d front = rig.rest_axis.points.front();
    points = deform::lay_on_path(*rig.path, state.distance, points, front, rig.rest_axis.points.back() - front,
                                 rig.axis_options.up);
    // The path bends the control polygon: walk it back to its rest edges.
    if (rig.walk != deform::AxisWalk::none) points = deform::preserve_distances(rig.rest_axis.points, points, 0);
  }
  pose_fish(rig, state, std::move(points), pose);
}

void pose_fish(const FishRig& rig, const SwimState& state, std::vector<Vec3d> points, FishPose& pose) {
  pose.axis = deform::remake_control_axis(rig.rest_axis, std::move(points), rig.axis_options);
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
  // them (method.md §5): a fin's root, which its axis holds still, moves
  // exactly with the body, so the fin never separates from it.
  if (pose.finned_positions.empty()) {
    pose.finned_positions = rest.positions;
    pose.finned_normals = rest.normals;
    pose.finned_binding = rig.binding;
  }
  std::vector<Vec3f> p, n;
  deform::Binding spread;
  for (const FinRig& fin : rig.fins) {
    const deform::SampledAxis moved =
        deform::sample_axis_like(fin.rest_samples, move_fin(fin, state));
    const deform::Binding* binding = &fin.binding;
    if (state.fins.spread != 1) {  // spread or folded: the fin's extent across its axis scaled
      spread = fin.binding;
      for (deform::BoundVertex& b : spread.vertices) b.u *= float(state.fins.spread);
      binding = &spread;
    }
    p.resize(fin.vertices.size());
    n.resize(fin.vertices.size());
    deform::deform_mesh(fin.rest_samples, moved, *binding, fin.rest_positions, fin.rest_normals, p, n, fin.weights);
    for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
      pose.finned_positions[fin.vertices[j]] = p[j];
      pose.finned_normals[fin.vertices[j]] = n[j];
    }
    deform::rebind_at_stations(rig.rest_samples, pose.finned_binding, fin.vertices, pose.finned_positions);
  }
  deform::deform_mesh(rig.rest_samples, pose.samples, pose.finned_binding, pose.finned_positions, pose.finned_normals,
                      pose.positions, pose.normals);
}

FishPose pose_fish(const FishRig& rig, const SwimState& state) {
  FishPose pose;
  pose_fish(rig, state, pose);
  return pose;
}

FishPose pose_fish(const FishRig& rig, double phase) { return pose_fish(rig, steady_state(rig.desc, phase)); }

}  // namespace finray::app
