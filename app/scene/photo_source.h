// The scene's fish from a photograph (fish.photo, finray fish-from-photo):
// the images read through the renderer's image reader, the fish built by
// fish/photo.h, its texture encoded for a model file.
#pragma once

#include <filesystem>
#include <vector>

#include "fish/gltf_model.h"
#include "fish/photo.h"

namespace finray::app {

struct PhotoDesc {
  std::filesystem::path image;  // the side view
  std::filesystem::path mask;   // white where the fish is ("": found)
  std::filesystem::path top;    // a top view, for the width profile ("": none)
  fish::PhotoOptions options;
};

// Photographs of up to this many pixels are read; a larger one is an error
// before it is decoded (a 30,000-pixel scan would take 10 GB as floats).
inline constexpr double kMaxPhotoPixels = 100e6;

// An image file as the photo fish takes it. Throws std::runtime_error naming
// the file: missing, unreadable or truncated, too large.
fish::PhotoImage read_photo(const std::filesystem::path& path);

// The fish of `desc`, its images read. Throws std::runtime_error naming the file.
fish::PhotoFish build_photo_fish(const PhotoDesc& desc);

// Per material (of `materials`), the images a model file embeds: the
// texture as an sRGB PNG with the silhouette as its alpha, for the skin and
// the fins. Encoded when a file is written, not when a fish is rendered.
std::vector<fish::GltfFish::MaterialTextures> photo_texture_files(const fish::PhotoTexture& texture,
                                                                  std::size_t materials);

}  // namespace finray::app
