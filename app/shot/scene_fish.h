// The scene's fish: its model made (a procedural species) or loaded (a model
// file, its textures attached), its fins chosen, and rigged to swim
// (swim/rig.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/scene/scene_file.h"
#include "fish/fins.h"
#include "fish/gltf_model.h"
#include "fish/photo.h"
#include "swim/rig.h"

namespace finray::app {

struct SceneFish {
  swim::Rig rig;
  std::vector<std::string> warnings;                            // what a model file had that finray did not honour
  std::optional<fish::GltfFish::AutoRig> auto_rig;              // a model's: how it was rigged
  std::vector<fish::GltfFish::MaterialTextures> texture_files;  // a model's texture images, per material (for export)
  std::shared_ptr<const fish::PhotoTexture> photo_texture;      // a photo fish's texture (encoded for export)
};

// The texture images a model file of `fish` embeds, per material.
std::vector<fish::GltfFish::MaterialTextures> export_textures(const SceneFish& fish);

// The fish of `desc`; errors in a model file, a fin region or the rig are
// SceneErrors naming what is wrong.
SceneFish make_scene_fish(const FishDesc& desc);

// When the rig's body axis cannot carry the wavelength its gait asks for
// (swim::wave_not_carried), a warning that says so and how many control
// points would. For validate, info and stats: rendering does not check.
std::optional<std::string> wave_warning(const swim::Rig& rig);

// Closest hits on `mesh` through the renderer's Embree scene, for fish::find_fins.
fish::RayCast mesh_ray_cast(const Mesh& mesh);

}  // namespace finray::app
