#include "app/scene_file.h"

#include <algorithm>
#include <iterator>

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
  scene.format = output_format(format);
  output.finish();

  JsonReader camera = root.object("camera");
  render::Camera& c = scene.camera;
  c.position = camera.vec3("position", c.position);
  c.look_at = camera.vec3("look_at", c.look_at);
  c.up = camera.vec3("up", c.up);
  c.fov_deg = float(camera.number("fov", c.fov_deg, 0.1, 179));
  scene.camera_follows = camera.boolean("follow", false);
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
  // A mode sets every default; keys given beside it, or in files that extend
  // the one that names it, change them one by one. Keys from a base that the
  // mode's file extends are superseded by the mode (they are still checked).
  const char* modes[] = {"anguilliform", "subcarangiform", "carangiform", "thunniform",
                         "ostraciiform", "balistiform",   "labriform",   "dorsoventral"};
  deform::GaitPreset preset{.wave = w, .pectoral_amplitude_deg = f.pectoral_amplitude_deg};
  const int mode_file = gait.file_of("mode");
  if (mode_file >= 0) {
    const std::string mode = gait.choice("mode", "", {modes[0], modes[1], modes[2], modes[3], modes[4], modes[5],
                                                      modes[6], modes[7]});
    const auto at = std::find(std::begin(modes), std::end(modes), mode) - std::begin(modes);
    preset = deform::gait_preset(deform::SwimMode(at));
    w = preset.wave;
    f.pectoral_amplitude_deg = preset.pectoral_amplitude_deg;
  }
  auto applies = [&](const char* key) {
    return gait.has(key) && (mode_file < 0 || gait.file_of(key) <= mode_file);
  };
  auto number = [&](const char* key, double& value, double lo, double hi) {
    const double v = gait.number(key, value, lo, hi);
    if (applies(key)) value = v;
  };
  number("tail_amplitude", w.tail_amplitude, 0, 1);
  preset.wave.tail_amplitude = w.tail_amplitude;
  number("wavelength", w.wavelength, 0.05, 100);
  // Speed or frequency: the one given nearest the scene file wins; both in one file is an error.
  const int speed_file = applies("speed") ? gait.file_of("speed") : -1;
  const int frequency_file = applies("frequency") ? gait.file_of("frequency") : -1;
  if (speed_file >= 0 && speed_file == frequency_file)
    gait.fail("frequency", "give either \"speed\" (the frequency follows from it) or \"frequency\", not both");
  const double speed = gait.number("speed", 1, 0, 100), frequency = gait.number("frequency", w.frequency, 0, 100);
  if (speed_file >= 0 && (frequency_file < 0 || speed_file < frequency_file)) {
    w.frequency = deform::frequency_for_speed(preset, speed);
    f.speed = speed;
  }
  else if (frequency_file >= 0)
    w.frequency = frequency;
  else if (mode_file >= 0)
    w.frequency = deform::frequency_for_speed(preset, f.speed = 1.0);  // a mode alone cruises at 1 body length/s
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
  f.travel = gait.boolean("travel", false);
  if (f.travel && !(f.speed > 0)) gait.fail("travel", "a fish that travels needs a \"speed\"");
  const double pectoral = gait.number("pectoral_amplitude", f.pectoral_amplitude_deg, 0, 80);
  if (applies("pectoral_amplitude")) f.pectoral_amplitude_deg = pectoral;
  f.pectoral_phase_deg = gait.number("pectoral_phase", f.pectoral_phase_deg, -360, 360);
  if (w.shape == deform::EnvelopeShape::quadratic && w.envelope[0] + w.envelope[1] + w.envelope[2] == 0)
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
