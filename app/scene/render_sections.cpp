// The scene file's sections that set up the picture: image, output, camera,
// water, floor and lights.
#include <cmath>
#include <new>

#include "app/scene/scene_sections.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

constexpr Named<render::PixelFilter> kPixelFilters[] = {{"gaussian", render::PixelFilter::gaussian},
                                                        {"box", render::PixelFilter::box}};
constexpr Named<render::LightSampling> kLightSamplings[] = {{"mis", render::LightSampling::mis},
                                                            {"lights", render::LightSampling::lights_only},
                                                            {"bsdf", render::LightSampling::bsdf_only}};
constexpr Named<render::Projection> kProjections[] = {{"perspective", render::Projection::perspective},
                                                      {"orthographic", render::Projection::orthographic}};

// One of camera.keys, after `earlier` (in time order); `c` gives its defaults.
CameraKey read_camera_key(JsonReader key, const render::Camera& c, const std::vector<CameraKey>& earlier) {
  CameraKey k;
  if (!key.has("time")) key.fail("", "a camera key needs a \"time\" (seconds)");
  k.time = key.number("time", k.time, 0, 1e6);
  if (!earlier.empty() && k.time <= earlier.back().time) key.fail("time", "camera keys must be in increasing time");
  k.position = key.vec3("position", c.position);
  k.look_at = key.vec3("look_at", c.look_at);
  k.fov_deg = float(key.number("fov", c.fov_deg, 0.1, 179));
  if (length(cross(k.look_at - k.position, c.up)) == 0)
    key.fail("look_at", "at this key the camera looks along its \"up\" (or position equals look_at)");
  key.finish();
  return k;
}

}  // namespace

void read_image(JsonReader image, Scene& scene) {
  render::RenderSettings& s = scene.settings;
  s.width = image.integer("width", s.width, 1, 16384);
  s.height = image.integer("height", s.height, 1, 16384);
  s.spp = image.integer("spp", s.spp, 1, 1 << 20);
  s.max_depth = image.integer("max_depth", s.max_depth, 0, 64);
  scene.exposure = float(image.number("exposure", scene.exposure, -20, 20));
  s.filter = image.choice("filter", s.filter, kPixelFilters);
  s.clamp_indirect = float(image.number("clamp_indirect", s.clamp_indirect, 0, 1e6));
  s.adaptive.noise_threshold = float(image.number("noise_threshold", s.adaptive.noise_threshold, 0, 1));
  s.adaptive.min_spp = image.integer("min_spp", s.adaptive.min_spp, 1, 1 << 20);
  if (image.has("min_spp") && s.adaptive.min_spp > s.spp) image.fail("min_spp", "\"min_spp\" is more than \"spp\"");
  scene.denoise = image.boolean("denoise", scene.denoise);
  scene.denoise_neighbours = image.integer("denoise_neighbours", scene.denoise_neighbours, 0, 8);
  if (scene.denoise_neighbours > 0 && !scene.denoise)
    image.fail("denoise_neighbours", "\"denoise_neighbours\" pools samples for the denoiser: give \"denoise\": true");
  if (!denoise_has_samples(scene)) image.fail("denoise", kDenoiseNeedsSamples);
  s.light_sampling = image.choice("light_sampling", s.light_sampling, kLightSamplings);
  image.finish();
  // Adaptive sampling judges noise as the picture will show it: the darkest
  // level it judges relatively is 2 % of white after the exposure.
  s.adaptive.floor = 0.02f * std::exp2(-scene.exposure);
}

void read_output(JsonReader output, Scene& scene) {
  scene.output_dir = output.path("dir", "out/" + scene.path.stem().string());
  scene.format = output.choice("format", OutputFormat::png, kOutputFormats);
  scene.png_bits = output.integer("png_bits", scene.png_bits, 8, 16);
  if (scene.png_bits != 8 && scene.png_bits != 16) output.fail("png_bits", "PNG frames are 8 or 16 bit");
  scene.labels = output.boolean("labels", scene.labels);
  if (scene.labels && scene.format == OutputFormat::png)
    output.fail("labels", "the labels are layers of the EXR frames: give \"format\": \"exr\" or \"both\"");
  output.finish();
}

void read_camera(JsonReader camera, Scene& scene) {
  render::Camera& c = scene.camera;
  c.position = camera.vec3("position", c.position);
  c.look_at = camera.vec3("look_at", c.look_at);
  c.up = camera.vec3("up", c.up);
  c.fov_deg = float(camera.number("fov", c.fov_deg, 0.1, 179));
  scene.camera_follows = camera.boolean("follow", scene.camera_follows);
  scene.camera_on_school = camera.boolean("on_school", scene.camera_on_school);
  scene.camera_frames = camera.boolean("frame", scene.camera_frames);
  c.projection = camera.choice("projection", c.projection, kProjections);
  c.ortho_height = float(camera.number("height", c.ortho_height, 1e-4, 1e4));
  c.aperture_radius = float(camera.number("aperture_radius", c.aperture_radius, 0, 10));
  c.focus_distance = float(camera.number("focus_distance", c.focus_distance, 0, 1e5));
  // A perspective key from a file that the orthographic one extends is superseded, not an error.
  if (c.projection == render::Projection::orthographic)
    for (const char* key : {"fov", "aperture_radius", "focus_distance"})
      if (camera.has(key) && camera.file_of(key) <= camera.file_of("projection"))
        camera.fail(key, std::string("an orthographic camera has no \"") + key + "\": give its \"height\"");
  scene.shutter = float(camera.number("shutter", scene.shutter, 0, 1));
  for (JsonReader key : camera.objects("keys")) scene.camera_keys.push_back(read_camera_key(key, c, scene.camera_keys));
  if (scene.camera_frames && !scene.camera_keys.empty())
    camera.fail("frame",
                "a camera that frames the fish stays where that puts it: give \"frame\" or \"keys\", not both");
  if (length(cross(c.look_at - c.position, c.up)) == 0)
    camera.fail("up", "the camera's \"up\" is parallel to its view direction (or position equals look_at)");
  camera.finish();
}

std::optional<float> read_water(JsonReader water, Scene& scene) {
  std::optional<float> water_surface;
  const std::string preset = water.choice("preset", kDefaultWater, kWaterPresets);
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
  return water_surface;
}

FloorDesc read_floor(JsonReader floor) {
  FloorDesc d;
  d.height = float(floor.number("height", d.height, -1e4, 1e4));
  d.size = float(floor.number("size", d.size, 0.01, 1e4));
  d.kind = floor.choice("kind", FloorKind::sand, kFloorKinds);
  d.resolution = floor.integer("resolution", d.resolution, 2, 4096);
  floor.finish();
  return d;
}

render::Sun read_sun(JsonReader sun, std::optional<float> water_surface) {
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
  return light;
}

render::EnvironmentMap read_environment(JsonReader env) {
  render::EnvironmentMap map;
  if (!env.has("map")) env.fail("", "an environment needs a \"map\" (a latitude-longitude image)");
  const std::filesystem::path file = env.path("map", "");
  try {
    map.radiance = std::make_shared<const render::Image>(render::read_image(file));
  } catch (const std::bad_alloc&) {  // out of memory is not the file's fault: exit 1, not a scene error
    throw;
  } catch (const std::exception& e) {
    env.fail("map", e.what());
  }
  map.scale = float(env.number("scale", map.scale, 0, 1e6));
  map.rotation_deg = float(env.number("rotation", map.rotation_deg, -360, 360));
  env.finish();
  return map;
}

void read_sky(JsonReader sky, render::Sky& k) {
  k.zenith = sky.vec3("zenith", k.zenith);
  k.horizon = sky.vec3("horizon", k.horizon);
  k.nadir = sky.vec3("nadir", k.nadir);
  sky.finish();
}

std::optional<render::Medium> water_preset(const std::string& name) {
  for (const WaterPreset& p : kWaterTypes)
    if (name == p.name) {
      render::Medium m;
      m.absorption = p.absorption, m.scattering = p.scattering;
      return m;
    }
  return std::nullopt;
}

}  // namespace finray::app
