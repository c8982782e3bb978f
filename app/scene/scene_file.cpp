#include "app/scene/scene_file.h"

#include "app/scene/scene_sections.h"

namespace finray::app {

Scene read_scene(const JsonDocument& doc) {
  Scene scene;
  scene.path = doc.path;
  JsonReader root(doc);
  JsonReader frames = root.object("frames");
  scene.frame_count = frames.integer("count", scene.frame_count, 1, 1000000);
  scene.frame_rate = frames.number("rate", scene.frame_rate, 1e-3, 1000);
  frames.finish();

  read_image(root.object("image"), scene);
  scene.settings.seed = std::uint64_t(root.integer("seed", int(scene.settings.seed), 0));
  read_output(root.object("output"), scene);
  read_camera(root.object("camera"), scene);
  std::optional<float> water_surface;
  if (root.has("water")) water_surface = read_water(root.object("water"), scene);
  if (root.has("floor")) scene.floor = read_floor(root.object("floor"));
  if (root.has("sun")) scene.lights.suns.push_back(read_sun(root.object("sun"), water_surface));
  if (root.has("environment")) {
    scene.lights.environment = read_environment(root.object("environment"));
    if (root.has("sky")) root.fail("sky", "give either \"sky\" or \"environment\", not both");
  }
  read_sky(root.object("sky"), scene.lights.sky);
  scene.fish = read_fish(root.object("fish"), scene.frame_rate);
  const double shot_end = (scene.frame_count - 1) / scene.frame_rate;
  if (scene.fish.tracked)
    if (const auto w = coverage_warning({scene.fish.tracked.get(), 1}, shot_end))
      scene.fish.track_warnings.push_back(scene.fish.track->file.filename().string() + ": " + *w);
  if (root.has("school")) {
    scene.school = read_school(root.object("school"), root.object("fish"), scene.frame_rate);
    if (scene.school->track)
      if (const auto w = coverage_warning(scene.school->tracked, shot_end))
        scene.school->track_warnings.push_back(scene.school->track->file.filename().string() + ": " + *w);
    // Said with the scene's fish's own warnings, wherever those are.
    for (const std::string& w : scene.school->track_warnings) scene.fish.track_warnings.push_back(w);
  }
  if (root.has("helpers")) scene.helpers = read_helpers(root.object("helpers"));
  if (root.has("figure")) scene.figure = read_figure(root.object("figure"), doc, scene);
  if (root.has("variations")) scene.variations = read_variations(root.object("variations"), doc, root.has("school"), scene.frame_rate);
  root.finish();
  return scene;
}

Scene load_scene(const std::filesystem::path& path) { return read_scene(load_json(path)); }
Scene parse_scene(const std::string& text, const std::filesystem::path& path) {
  return read_scene(parse_json(text, path));
}

}  // namespace finray::app
