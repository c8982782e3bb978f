// The readers of the scene file's sections, one per top-level key (the
// "fish" section's is in app/fish_section.h). read_scene (app/scene_file.cpp)
// calls them in order; each reads its object to the end (JsonReader::finish),
// so an unknown key fails in the section it is in.
#pragma once

#include <optional>

#include "app/json_reader.h"
#include "app/scene_file.h"

namespace finray::app {

// The floor's kinds and the water's presets, as scene files spell them.
inline constexpr Named<FloorKind> kFloorKinds[] = {{"sand", FloorKind::sand}, {"rock", FloorKind::rock}};
inline constexpr const char* kWaterPresets[] = {"pure", "jerlov_I", "jerlov_III", "coastal_1", "coastal_9"};

// "image": size, samples, filter, adaptive sampling, denoising, exposure.
void read_image(JsonReader image, Scene& scene);
// "output": folder, format, PNG depth.
void read_output(JsonReader output, Scene& scene);
// "camera": the lens, its keys, following and the shutter.
void read_camera(JsonReader camera, Scene& scene);
// "water": the medium, into scene.water; returns its surface's height, if it has one.
std::optional<float> read_water(JsonReader water, Scene& scene);
// "floor".
FloorDesc read_floor(JsonReader floor);
// "sun", its caustics at the water's surface by default.
render::Sun read_sun(JsonReader sun, std::optional<float> water_surface);
// "environment": a latitude-longitude map instead of the sky.
render::EnvironmentMap read_environment(JsonReader environment);
// "sky": the gradient sky, into `sky`.
void read_sky(JsonReader sky, render::Sky& k);
// "helpers": the rig drawn over the fish.
HelperDesc read_helpers(JsonReader helpers);
// "variations": what a dataset's shots draw from (app/variations.h).
// "figure": its panels, each `scene` or the panel's changes merged over it (from `doc`).
Figure read_figure(JsonReader figure, const JsonDocument& doc, const Scene& scene);

}  // namespace finray::app
