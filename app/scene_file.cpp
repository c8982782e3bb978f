#include "app/scene_file.h"

#include <algorithm>
#include <cstdio>
#include <iterator>

#include "app/json_reader.h"
#include "swim/gait.h"
#include "swim/path.h"
#include "fish/species_list.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

std::string format_seconds(double t) {
  char s[32];
  std::snprintf(s, sizeof s, "%g s", t);
  return s;
}

swim::SwimMode read_mode(JsonReader& r) {
  const char* modes[] = {"anguilliform", "subcarangiform", "carangiform", "thunniform",
                         "ostraciiform", "balistiform",   "labriform",   "dorsoventral"};
  const std::string mode = r.choice("mode", "", {modes[0], modes[1], modes[2], modes[3], modes[4], modes[5],
                                                 modes[6], modes[7]});
  return swim::SwimMode(std::find(std::begin(modes), std::end(modes), mode) - std::begin(modes));
}

Scene read_scene(const JsonDocument& doc) {
  Scene scene;
  scene.path = doc.path;
  JsonReader root(doc);

  JsonReader frames = root.object("frames");
  scene.frame_count = frames.integer("count", scene.frame_count, 1, 1000000);
  scene.frame_rate = frames.number("rate", scene.frame_rate, 1e-3, 1000);
  frames.finish();

  JsonReader image = root.object("image");
  render::RenderSettings& s = scene.settings;
  s.width = image.integer("width", s.width, 1, 16384);
  s.height = image.integer("height", s.height, 1, 16384);
  s.spp = image.integer("spp", s.spp, 1, 1 << 20);
  s.max_depth = image.integer("max_depth", s.max_depth, 0, 64);
  scene.exposure = float(image.number("exposure", scene.exposure, -20, 20));
  s.filter = image.choice("filter", "gaussian", {"gaussian", "box"}) == "box" ? render::PixelFilter::box
                                                                             : render::PixelFilter::gaussian;
  s.clamp_indirect = float(image.number("clamp_indirect", 0, 0, 1e6));
  s.adaptive.noise_threshold = float(image.number("noise_threshold", 0, 0, 1));
  s.adaptive.min_spp = image.integer("min_spp", s.adaptive.min_spp, 1, 1 << 20);
  if (image.has("min_spp") && s.adaptive.min_spp > s.spp) image.fail("min_spp", "\"min_spp\" is more than \"spp\"");
  scene.denoise = image.boolean("denoise", false);
  const std::string sampling = image.choice("light_sampling", "mis", {"mis", "lights", "bsdf"});
  s.light_sampling = sampling == "mis"      ? render::LightSampling::mis
                     : sampling == "lights" ? render::LightSampling::lights_only
                                            : render::LightSampling::bsdf_only;
  image.finish();
  // Adaptive sampling judges noise as the picture will show it: the darkest
  // level it judges relatively is 2 % of white after the exposure.
  s.adaptive.floor = 0.02f * std::exp2(-scene.exposure);
  s.seed = std::uint64_t(root.integer("seed", int(s.seed), 0));

  JsonReader output = root.object("output");
  scene.output_dir = output.path("dir", "out/" + doc.path.stem().string());
  const std::string format = output.choice("format", "png", {"png", "exr", "both"});
  scene.format = output_format(format);
  scene.png_bits = output.integer("png_bits", 8, 8, 16);
  if (scene.png_bits != 8 && scene.png_bits != 16) output.fail("png_bits", "PNG frames are 8 or 16 bit");
  output.finish();

  JsonReader camera = root.object("camera");
  render::Camera& c = scene.camera;
  c.position = camera.vec3("position", c.position);
  c.look_at = camera.vec3("look_at", c.look_at);
  c.up = camera.vec3("up", c.up);
  c.fov_deg = float(camera.number("fov", c.fov_deg, 0.1, 179));
  scene.camera_follows = camera.boolean("follow", false);
  const std::string projection = camera.choice("projection", "perspective", {"perspective", "orthographic"});
  c.projection = projection == "perspective" ? render::Projection::perspective : render::Projection::orthographic;
  c.ortho_height = float(camera.number("height", c.ortho_height, 1e-4, 1e4));
  c.aperture_radius = float(camera.number("aperture_radius", 0, 0, 10));
  c.focus_distance = float(camera.number("focus_distance", 0, 0, 1e5));
  // A perspective key from a file that the orthographic one extends is superseded, not an error.
  if (c.projection == render::Projection::orthographic)
    for (const char* key : {"fov", "aperture_radius", "focus_distance"})
      if (camera.has(key) && camera.file_of(key) <= camera.file_of("projection"))
        camera.fail(key, std::string("an orthographic camera has no \"") + key + "\": give its \"height\"");
  scene.shutter = float(camera.number("shutter", 0, 0, 1));
  for (JsonReader key : camera.objects("keys")) {
    CameraKey k;
    if (!key.has("time")) key.fail("", "a camera key needs a \"time\" (seconds)");
    k.time = key.number("time", 0, 0, 1e6);
    if (!scene.camera_keys.empty() && k.time <= scene.camera_keys.back().time)
      key.fail("time", "camera keys must be in increasing time");
    k.position = key.vec3("position", c.position);
    k.look_at = key.vec3("look_at", c.look_at);
    k.fov_deg = float(key.number("fov", c.fov_deg, 0.1, 179));
    if (length(cross(k.look_at - k.position, c.up)) == 0)
      key.fail("look_at", "at this key the camera looks along its \"up\" (or position equals look_at)");
    key.finish();
    scene.camera_keys.push_back(k);
  }
  if (length(cross(c.look_at - c.position, c.up)) == 0)
    camera.fail("up", "the camera's \"up\" is parallel to its view direction (or position equals look_at)");
  camera.finish();

  std::optional<float> water_surface;
  if (root.has("water")) {
    JsonReader water = root.object("water");
    const std::string preset =
        water.choice("preset", "jerlov_I", {"pure", "jerlov_I", "jerlov_III", "coastal_1", "coastal_9"});
    render::Medium m = *water_preset(preset);
    m.absorption = water.vec3("absorption", m.absorption);
    m.scattering = water.vec3("scattering", m.scattering);
    for (auto [key, v] : {std::pair{"absorption", m.absorption}, std::pair{"scattering", m.scattering}})
      if (std::min({v.x, v.y, v.z}) < 0) water.fail(key, std::string("\"") + key + "\" must not be negative");
    m.anisotropy = float(water.number("anisotropy", m.anisotropy, -0.99, 0.99));
    if (water.has("surface")) {
      water_surface = float(water.number("surface", 0, -1e4, 1e4));
      m.region.hi.y = *water_surface;
    }
    if (water.has("box")) {
      JsonReader box = water.object("box");
      if (!box.has("min") || !box.has("max")) box.fail("", "a box needs \"min\" and \"max\"");
      m.region = {box.vec3("min", {}), box.vec3("max", {})};
      if (!(m.region.lo.x < m.region.hi.x && m.region.lo.y < m.region.hi.y && m.region.lo.z < m.region.hi.z))
        box.fail("max", "the box's \"max\" must be above its \"min\" on every axis");
      box.finish();
      if (water_surface) water.fail("surface", "give either \"surface\" or \"box\" (whose top is the surface), not both");
      water_surface = m.region.hi.y;
    }
    water.finish();
    scene.water = m;
  }

  if (root.has("floor")) {
    JsonReader floor = root.object("floor");
    FloorDesc d;
    d.height = float(floor.number("height", d.height, -1e4, 1e4));
    d.size = float(floor.number("size", d.size, 0.01, 1e4));
    d.kind = floor.choice("kind", "sand", {"sand", "rock"}) == "sand" ? FloorKind::sand : FloorKind::rock;
    d.resolution = floor.integer("resolution", d.resolution, 2, 4096);
    floor.finish();
    scene.floor = d;
  }

  if (root.has("sun")) {
    JsonReader sun = root.object("sun");
    render::Sun light;
    light.direction = sun.vec3("direction", light.direction);
    if (length(light.direction) == 0) sun.fail("direction", "the sun's direction must not be zero");
    light.irradiance = sun.vec3("irradiance", light.irradiance);
    light.angular_diameter_deg = float(sun.number("angular_diameter", light.angular_diameter_deg, 0.01, 90));
    if (sun.has("caustics")) {
      JsonReader caustics = sun.object("caustics");
      render::Caustics k;
      k.surface_height = float(caustics.number("surface", water_surface.value_or(k.surface_height), -1e4, 1e4));
      k.wave_height = float(caustics.number("wave_height", k.wave_height, 0, 10));
      k.wavelength = float(caustics.number("wavelength", k.wavelength, 0.01, 100));
      k.focus_depth = float(caustics.number("focus_depth", k.focus_depth, 0.01, 1000));
      k.strength = float(caustics.number("strength", k.strength, 0, 1));
      caustics.finish();
      light.caustics = k;
    }
    sun.finish();
    scene.lights.suns.push_back(light);
  }

  if (root.has("environment")) {
    JsonReader env = root.object("environment");
    render::EnvironmentMap map;
    if (!env.has("map")) env.fail("", "an environment needs a \"map\" (a latitude-longitude image)");
    const std::filesystem::path file = env.path("map", "");
    try {
      map.radiance = std::make_shared<const render::Image>(render::read_image(file));
    } catch (const std::exception& e) {
      env.fail("map", e.what());
    }
    map.scale = float(env.number("scale", map.scale, 0, 1e6));
    map.rotation_deg = float(env.number("rotation", map.rotation_deg, -360, 360));
    env.finish();
    scene.lights.environment = map;
    if (root.has("sky")) root.fail("sky", "give either \"sky\" or \"environment\", not both");
  }

  JsonReader sky = root.object("sky");
  render::Sky& k = scene.lights.sky;
  k.zenith = sky.vec3("zenith", k.zenith);
  k.horizon = sky.vec3("horizon", k.horizon);
  k.nadir = sky.vec3("nadir", k.nadir);
  sky.finish();

  JsonReader fish = root.object("fish");
  FishDesc& f = scene.fish;
  if (fish.has("model")) {
    if (fish.has("species")) fish.fail("species", "give either \"species\" or \"model\", not both");
    f.model = fish.path("model", "");
    if (!std::filesystem::is_regular_file(f.model))
      fish.fail("model", "model file " + f.model.string() + " does not exist");
    f.mesh = fish.string("mesh", "");
    if (fish.has("head")) f.head = fish.vec3("head", {});
    if (fish.has("up")) f.up = fish.vec3("up", {});
    if ((f.head && length(*f.head) == 0) || (f.up && length(*f.up) == 0))
      fish.fail(f.head && length(*f.head) == 0 ? "head" : "up", "a direction must not be zero");
  } else {
    f.species = fish.string("species", f.species);
    if (f.species != "fin_box" && !fish::is_species(f.species)) {
      std::string names;
      for (const fish::SpeciesName& s : fish::kSpeciesNames) names += std::string(names.empty() ? "" : ", ") + s.name;
      fish.fail("species", "no procedural species \"" + f.species + "\" (there are " + names + ", and fin_box)");
    }
  }
  f.length = float(fish.number("length", f.length, 1e-3, 100));
  f.rings = fish.integer("rings", f.rings, 8, 100000);
  f.ring_vertices = fish.integer("ring_vertices", f.ring_vertices, 8, 100000);
  f.rig.position = fish.vec3("position", f.rig.position);
  f.rig.heading_deg = float(fish.number("heading", f.rig.heading_deg, -360, 360));
  JsonReader axis = fish.object("axis");
  f.rig.control_points = axis.integer("control_points", f.rig.control_points, 2, 64);
  f.rig.degree = axis.integer("degree", f.rig.degree, 1, 5);
  if (f.rig.control_points < f.rig.degree + 1)
    axis.fail("control_points", "a degree-" + std::to_string(f.rig.degree) + " axis needs at least " +
                                    std::to_string(f.rig.degree + 1) + " control points");
  const std::string keep = axis.choice("preserve_length", "arc_length", {"arc_length", "control_edges", "none"});
  f.rig.preserve_length = keep == "none" ? swim::LengthPreservation::none
                      : keep == "control_edges" ? swim::LengthPreservation::control_edges
                                                : swim::LengthPreservation::arc_length;
  axis.finish();
  JsonReader gait = fish.object("gait");
  swim::GaitPreset& g = f.rig.swim.gait;
  deform::BodyWave& w = g.wave;
  // A mode sets every default; keys given beside it, or in files that extend
  // the one that names it, change them one by one. Keys from a base that the
  // mode's file extends are superseded by the mode (they are still checked).
  const int mode_file = gait.file_of("mode");
  if (mode_file >= 0) g = swim::gait_preset(read_mode(gait));
  auto applies = [&](const char* key) {
    return gait.has(key) && (mode_file < 0 || gait.file_of(key) <= mode_file);
  };
  auto number = [&](const char* key, double& value, double lo, double hi) {
    const double v = gait.number(key, value, lo, hi);
    if (applies(key)) value = v;
  };
  number("tail_amplitude", w.tail_amplitude, 0, 1);
  number("wavelength", w.wavelength, 0.05, 100);
  if (applies("envelope") && applies("envelope_rate") && gait.file_of("envelope") == gait.file_of("envelope_rate"))
    gait.fail("envelope_rate", "give either \"envelope\" (quadratic) or \"envelope_rate\" (exponential), not both");
  const auto envelope = gait.array3("envelope", w.envelope);
  const double rate = gait.number("envelope_rate", w.rate, 0, 100);
  const bool quadratic = applies("envelope") && (!applies("envelope_rate") || gait.file_of("envelope") < gait.file_of("envelope_rate"));
  if (quadratic) {
    w.shape = deform::EnvelopeShape::quadratic;
    w.envelope = envelope;
  } else if (applies("envelope_rate")) {
    w.shape = deform::EnvelopeShape::exponential;
    w.rate = rate;
  }
  const std::string plane = gait.choice("plane", "lateral", {"lateral", "dorsoventral"});
  if (applies("plane")) w.plane = plane == "lateral" ? deform::WavePlane::lateral : deform::WavePlane::dorsoventral;
  if (w.shape == deform::EnvelopeShape::quadratic && w.envelope[0] + w.envelope[1] + w.envelope[2] == 0)
    gait.fail("envelope", "the envelope is zero at the tail, so it cannot be scaled to \"tail_amplitude\"");
  swim::FinGait& fins = g.fins;
  number("pectoral_amplitude", fins.row_deg, 0, 80);
  number("pectoral_flap", fins.flap_deg, 0, 80);
  number("pectoral_feather", fins.feather_deg, -90, 90);
  number("pectoral_phase", fins.phase_deg, -360, 360);
  number("fin_ratio", fins.ratio, 0.05, 20);
  number("median_wave", fins.median_wave_deg, 0, 80);
  number("median_wavelength", fins.median_wavelength, 0.1, 10);
  number("caudal_flex", fins.caudal_flex_deg, 0, 60);
  number("fin_spread", fins.spread, 0.05, 1);
  number("recruit_from", g.recruit_from, 0, 100);
  number("recruit_to", g.recruit_to, 0, 100);
  if (g.recruit_to > 0 && g.recruit_to <= g.recruit_from)
    gait.fail("recruit_to", "\"recruit_to\" must be above \"recruit_from\" (the speeds over which the body joins in)");
  // Speed or frequency: the one given nearest the scene file wins; both in one file is an error.
  const int speed_file = applies("speed") ? gait.file_of("speed") : -1;
  const int frequency_file = applies("frequency") ? gait.file_of("frequency") : -1;
  if (speed_file >= 0 && speed_file == frequency_file)
    gait.fail("frequency", "give either \"speed\" (the frequency follows from it) or \"frequency\", not both");
  const double speed = gait.number("speed", 1, 0, 100), frequency = gait.number("frequency", w.frequency, 0, 100);
  if (speed_file >= 0 && (frequency_file < 0 || speed_file < frequency_file)) {
    w.frequency = swim::frequency_for_speed(g, speed);
    f.rig.swim.speed = speed;
  }
  else if (frequency_file >= 0)
    w.frequency = frequency;
  else if (mode_file >= 0)
    w.frequency = swim::frequency_for_speed(g, f.rig.swim.speed = 1.0);  // a mode alone cruises at 1 body length/s
  f.rig.recoil = gait.boolean("recoil", false);
  f.rig.swim.travel = gait.boolean("travel", false);

  // Changes of speed or mode during the shot.
  double free_from = 0;  // when the previous change's blend is over
  for (JsonReader change : gait.objects("changes")) {
    swim::GaitChange c;
    const swim::GaitPreset& before = f.rig.swim.changes.empty() ? f.rig.swim.gait : f.rig.swim.changes.back().gait;
    c.time = change.number("time", 0, 0, 1e6);
    c.blend = change.number("blend", c.blend, 0, 1e3);
    if (!change.has("time")) change.fail("", "a gait change needs a \"time\" (seconds)");
    if (c.time < free_from)
      change.fail("time", "this change starts before the one before it has finished blending (at " +
                              format_seconds(free_from) + ")");
    free_from = c.time + c.blend;
    c.gait = change.has("mode") ? swim::gait_preset(read_mode(change)) : before;
    if (c.gait.wave.plane != f.rig.swim.gait.wave.plane)
      change.fail("mode", "a gait cannot change between the lateral and the dorsoventral plane");
    if (!change.has("speed") && !change.has("mode")) change.fail("", "a gait change needs a \"speed\" or a \"mode\"");
    const double previous = f.rig.swim.changes.empty() ? f.rig.swim.speed : f.rig.swim.changes.back().speed;
    if (!(previous > 0) && !change.has("speed"))
      change.fail("", "give this change a \"speed\": the gait before it has none");
    c.speed = change.number("speed", previous, 0, 100);
    if (!(f.rig.swim.speed > 0)) gait.fail("changes", "gait changes need the gait's \"speed\" to start from");
    c.frequency = swim::frequency_for_speed(c.gait, c.speed);
    change.finish();
    f.rig.swim.changes.push_back(c);
  }
  if (f.rig.swim.travel && !(f.rig.swim.speed > 0)) gait.fail("travel", "a fish that travels needs a \"speed\"");
  gait.finish();

  if (fish.has("path")) {
    JsonReader path = fish.object("path");
    for (Vec3f p : path.vec3_list("points")) f.rig.path.push_back(to_double(p));
    f.rig.path_closed = path.boolean("closed", false);
    if (f.rig.path.size() < (f.rig.path_closed ? 3u : 2u))
      path.fail("points", std::string("a") + (f.rig.path_closed ? " closed" : "n open") + " path needs at least " +
                              (f.rig.path_closed ? "3" : "2") + " points");
    try {
      swim::SwimPath check(f.rig.path, f.rig.path_closed);
    } catch (const std::invalid_argument& e) {
      path.fail("points", e.what());
    }
    for (const char* key : {"position", "heading"})
      if (fish.has(key)) fish.fail(key, std::string("a fish on a path starts at its first point: drop \"") + key + "\"");
    if (!(f.rig.swim.speed > 0)) path.fail("", "a fish on a path travels along it: give the gait a \"speed\"");
    f.rig.swim.travel = true;
    path.finish();
  }

  JsonReader fins_section = fish.object("fins");
  const std::string find = fins_section.choice("find", "model", {"model", "auto", "regions", "none"});
  f.fin_source = find == "model" ? FinSource::model
                 : find == "auto" ? FinSource::automatic
                 : find == "regions" ? FinSource::regions : FinSource::none;
  for (JsonReader region : fins_section.objects("regions")) {
    fish::FinRegion r;
    r.name = region.string("name", "");
    if (r.name.empty()) region.fail("", "a fin region needs a \"name\"");
    const std::string kind = region.choice("kind", "pectoral", {"pectoral", "pelvic", "dorsal", "anal", "caudal"});
    for (fish::FinKind k : {fish::FinKind::pectoral, fish::FinKind::pelvic, fish::FinKind::dorsal,
                            fish::FinKind::anal, fish::FinKind::caudal})
      if (kind == fish::name_of(k)) r.kind = k;
    if (region.has("side")) r.side = region.choice("side", "left", {"left", "right"}) == "left" ? 1.0f : -1.0f;
    r.part = region.string("part", "");
    r.vertices = region.index_list("vertices");
    if (region.has("box")) {
      JsonReader box = region.object("box");
      r.box = std::pair{box.vec3("min", {}), box.vec3("max", {})};
      if (!box.has("min") || !box.has("max")) box.fail("", "a box needs \"min\" and \"max\"");
      box.finish();
    }
    if (region.has("sphere")) {
      JsonReader sphere = region.object("sphere");
      r.sphere = std::pair{sphere.vec3("center", {}), float(sphere.number("radius", 0, 0, 1e6))};
      if (!sphere.has("center") || !sphere.has("radius")) sphere.fail("", "a sphere needs \"center\" and \"radius\"");
      sphere.finish();
    }
    if (region.has("half_space")) {
      JsonReader half = region.object("half_space");
      r.half_space = std::pair{half.vec3("point", {}), half.vec3("normal", {})};
      if (!half.has("point") || length(r.half_space->second) == 0)
        half.fail("", "a half space needs a \"point\" and a non-zero \"normal\"");
      half.finish();
    }
    if (r.part.empty() && r.vertices.empty() && !r.box && !r.sphere && !r.half_space)
      region.fail("", "a fin region needs a selector: \"part\", \"vertices\", \"box\", \"sphere\" or \"half_space\"");
    region.finish();
    f.fin_regions.push_back(std::move(r));
  }
  f.highlight_fins = fins_section.boolean("highlight", false);
  f.rig.fin_spacing = fins_section.choice("spacing", "clustered", {"clustered", "even"}) == "even" ? swim::FinSpacing::even
                                                                                             : swim::FinSpacing::clustered;
  fins_section.finish();
  fish.finish();
  f.rig.swim.frame_rate = scene.frame_rate;

  if (root.has("helpers")) {
    JsonReader helpers = root.object("helpers");
    HelperDesc& h = scene.helpers;
    h.control_points = helpers.boolean("control_points", false);
    h.rest_control_points = helpers.boolean("rest_control_points", false);
    h.control_polygon = helpers.boolean("control_polygon", false);
    h.control_curve = helpers.boolean("control_curve", false);
    h.sub_axes = helpers.boolean("sub_axes", false);
    if (helpers.has("bound_vertex")) h.bound_vertex = std::uint32_t(helpers.integer("bound_vertex", 0, 0));
    h.fin_vertices = helpers.strings("fin_vertices");
    h.fin_outlines = helpers.strings("fin_outlines");
    h.fin_axes = helpers.strings("fin_axes");
    h.fish_alpha = float(helpers.number("fish_alpha", 1, 0.02, 1));
    h.scale = float(helpers.number("scale", 1, 0.01, 100));
    helpers.finish();
  }

  if (root.has("figure")) {
    JsonReader figure = root.object("figure");
    Figure fig;
    fig.caption = figure.string("caption", "");
    fig.columns = figure.integer("columns", 0, 0, 64);
    // Each panel's scene: this one, or with the panel's "scene" merged over it.
    const auto shared_base = std::make_shared<const Scene>(scene);
    std::vector<JsonReader> panels = figure.objects("panels");
    if (panels.empty()) figure.fail("panels", "a figure needs at least one panel");
    for (std::size_t k = 0; k < panels.size(); ++k) {
      JsonReader& panel = panels[k];
      FigurePanel p;
      p.scene = shared_base;
      if (panel.has("scene")) {
        panel.object("scene");  // read below, merged over the figure's scene
        p.scene = std::make_shared<const Scene>(
            read_scene(overlay(doc, "/figure/panels/" + std::to_string(k) + "/scene", "figure")));
      }
      p.frame = panel.integer("frame", 0, 0, p.scene->frame_count - 1);
      p.rest = panel.boolean("rest", false);
      if (panel.has("move")) {
        JsonReader move = panel.object("move");
        AxisMove m;
        const int n = p.scene->fish.rig.control_points;
        if (!move.has("point") || !move.has("offset")) move.fail("", "a move needs a \"point\" and an \"offset\"");
        m.point = move.integer("point", 0, 0, n - 1);
        m.offset = move.vec3("offset", {});
        m.preserve = move.boolean("preserve", false);
        m.steps = move.integer("steps", -1, -1, n);
        if (move.has("steps") && !m.preserve) move.fail("steps", "\"steps\" are steps of distance preservation: give \"preserve\": true");
        move.finish();
        p.move = m;
      }
      if (p.rest && p.move) panel.fail("move", "a panel is either at \"rest\" or has a \"move\", not both");
      panel.finish();
      fig.panels.push_back(std::move(p));
    }
    figure.finish();
    scene.figure = std::move(fig);
  }

  root.finish();
  return scene;
}

}  // namespace

std::optional<render::Medium> water_preset(const std::string& name) {
  // Absorption: pure water from Pope & Fry 1997 in linear-sRGB channels; the
  // Jerlov types' diffuse attenuation Kd at 650 / 550 / 450 nm (red, green,
  // blue), which for forward-scattering water is close to absorption.
  // Scattering: Morel 1974 for pure water; for the Jerlov types an
  // illustrative particle scattering that grows with turbidity (to be
  // replaced by Solonenko & Mobley 2015's per-type values, which this
  // repository does not hold).
  render::Medium m;
  if (name == "pure") m.absorption = {0.30f, 0.06f, 0.01f}, m.scattering = {0.002f, 0.002f, 0.002f};
  else if (name == "jerlov_I") m.absorption = {0.36f, 0.063f, 0.019f}, m.scattering = {0.03f, 0.03f, 0.03f};
  else if (name == "jerlov_III") m.absorption = {0.445f, 0.12f, 0.135f}, m.scattering = {0.2f, 0.2f, 0.2f};
  else if (name == "coastal_1") m.absorption = {0.45f, 0.12f, 0.25f}, m.scattering = {0.4f, 0.4f, 0.4f};
  else if (name == "coastal_9") m.absorption = {0.76f, 0.63f, 1.6f}, m.scattering = {1.5f, 1.5f, 1.5f};
  else return std::nullopt;
  return m;
}

Scene load_scene(const std::filesystem::path& path) { return read_scene(load_json(path)); }
Scene parse_scene(const std::string& text, const std::filesystem::path& path) {
  return read_scene(parse_json(text, path));
}

}  // namespace finray::app
