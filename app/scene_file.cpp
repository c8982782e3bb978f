#include "app/scene_file.h"

#include "app/json_reader.h"

namespace finray::app {
namespace {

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
  image.finish();
  s.seed = std::uint64_t(root.integer("seed", int(s.seed), 0));

  JsonReader output = root.object("output");
  scene.output_dir = output.path("dir", "out/" + doc.path.stem().string());
  const std::string format = output.choice("format", "png", {"png", "exr", "both"});
  scene.format = format == "png" ? OutputFormat::png : (format == "exr" ? OutputFormat::exr : OutputFormat::both);
  output.finish();

  JsonReader camera = root.object("camera");
  render::Camera& c = scene.camera;
  c.position = camera.vec3("position", c.position);
  c.look_at = camera.vec3("look_at", c.look_at);
  c.up = camera.vec3("up", c.up);
  c.fov_deg = float(camera.number("fov", c.fov_deg, 0.1, 179));
  if (length(cross(c.look_at - c.position, c.up)) == 0)
    camera.fail("up", "the camera's \"up\" is parallel to its view direction (or position equals look_at)");
  camera.finish();

  if (root.has("sun")) {
    JsonReader sun = root.object("sun");
    render::Sun light;
    light.direction = sun.vec3("direction", light.direction);
    if (length(light.direction) == 0) sun.fail("direction", "the sun's direction must not be zero");
    light.irradiance = sun.vec3("irradiance", light.irradiance);
    light.angular_diameter_deg = float(sun.number("angular_diameter", light.angular_diameter_deg, 0.01, 90));
    sun.finish();
    scene.lights.suns.push_back(light);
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
    f.species = fish.choice("species", f.species, {"tuna"});
  }
  f.length = float(fish.number("length", f.length, 1e-3, 100));
  f.rings = fish.integer("rings", f.rings, 8, 100000);
  f.ring_vertices = fish.integer("ring_vertices", f.ring_vertices, 8, 100000);
  f.position = fish.vec3("position", f.position);
  f.heading_deg = float(fish.number("heading", f.heading_deg, -360, 360));
  JsonReader axis = fish.object("axis");
  f.control_points = axis.integer("control_points", f.control_points, 2, 64);
  f.degree = axis.integer("degree", f.degree, 1, 5);
  if (f.control_points < f.degree + 1)
    axis.fail("control_points", "a degree-" + std::to_string(f.degree) + " axis needs at least " +
                                    std::to_string(f.degree + 1) + " control points");
  const std::string keep = axis.choice("preserve_length", "arc_length", {"arc_length", "control_edges", "none"});
  f.preserve_length = keep == "none" ? LengthPreservation::none
                      : keep == "control_edges" ? LengthPreservation::control_edges
                                                : LengthPreservation::arc_length;
  axis.finish();
  JsonReader gait = fish.object("gait");
  deform::BodyWave& w = f.wave;
  w.tail_amplitude = gait.number("tail_amplitude", w.tail_amplitude, 0, 1);
  w.wavelength = gait.number("wavelength", w.wavelength, 0.05, 100);
  w.frequency = gait.number("frequency", w.frequency, 0, 100);
  w.envelope = gait.array3("envelope", w.envelope);
  f.pectoral_amplitude_deg = gait.number("pectoral_amplitude", f.pectoral_amplitude_deg, 0, 80);
  f.pectoral_phase_deg = gait.number("pectoral_phase", f.pectoral_phase_deg, -360, 360);
  if (w.envelope[0] + w.envelope[1] + w.envelope[2] == 0)
    gait.fail("envelope", "the envelope is zero at the tail, so it cannot be scaled to \"tail_amplitude\"");
  gait.finish();
  fish.finish();

  root.finish();
  return scene;
}

}  // namespace

Scene load_scene(const std::filesystem::path& path) { return read_scene(load_json(path)); }
Scene parse_scene(const std::string& text, const std::filesystem::path& path) {
  return read_scene(parse_json(text, path));
}

}  // namespace finray::app
