// The readers of the scene file's sections, one per top-level key (the
// "fish" section's is in app/scene/fish_section.h). read_scene (app/scene/scene_file.cpp)
// calls them in order; each reads its object to the end (JsonReader::finish),
// so an unknown key fails in the section it is in.
#pragma once

#include <array>
#include <optional>

#include "app/scene/json_reader.h"
#include "app/scene/scene_file.h"

namespace finray::app {

// The floor's kinds, as scene files spell them.
inline constexpr Named<FloorKind> kFloorKinds[] = {{"sand", FloorKind::sand}, {"rock", FloorKind::rock}};

// The water's presets, as scene files spell them: absorption and scattering
// per linear-sRGB channel (red, green, blue), 1/m. Absorption: pure water
// from Pope & Fry 1997; the Jerlov types' diffuse attenuation Kd at 650 /
// 550 / 450 nm, which for forward-scattering water is close to absorption.
// Scattering: Morel 1974 for pure water; for the Jerlov types an
// illustrative particle scattering that grows with turbidity (to be
// replaced by Solonenko & Mobley 2015's per-type values, which this
// repository does not hold).
struct WaterPreset {
  const char* name;
  Vec3f absorption, scattering;
};
inline constexpr WaterPreset kWaterTypes[] = {
    {"pure", {0.30f, 0.06f, 0.01f}, {0.002f, 0.002f, 0.002f}},
    {"jerlov_I", {0.36f, 0.063f, 0.019f}, {0.03f, 0.03f, 0.03f}},
    {"jerlov_III", {0.445f, 0.12f, 0.135f}, {0.2f, 0.2f, 0.2f}},
    {"coastal_1", {0.45f, 0.12f, 0.25f}, {0.4f, 0.4f, 0.4f}},
    {"coastal_9", {0.76f, 0.63f, 1.6f}, {1.5f, 1.5f, 1.5f}},
};
inline constexpr const char* kDefaultWater = "jerlov_I";  // a "water" section without a preset
// Their names, for a reader's choice.
inline constexpr auto kWaterPresets = [] {
  std::array<const char*, std::size(kWaterTypes)> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = kWaterTypes[i].name;
  return names;
}();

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
// "variations": what a dataset's shots draw from (app/scene/variations.h).
// "figure": its panels, each `scene` or the panel's changes merged over it (from `doc`).
Figure read_figure(JsonReader figure, const JsonDocument& doc, const Scene& scene);

}  // namespace finray::app
