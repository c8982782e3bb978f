// Fish from glTF 2.0 files (.gltf with external or embedded buffers, .glb),
// read with tinygltf: the only file that includes it is gltf_model.cpp.
//
// The default scene's node hierarchy is walked with its transforms; every
// triangle primitive of every mesh (or only those of the mesh or node named)
// becomes a part named "MESH" or "MESH/INDEX". Materials take their
// metallic-roughness factors; a base colour texture is named for the caller
// to decode (fish/ knows no image library). Missing normals are computed.
//
// The fish is then rigged (method.md §4): its body axis is the mesh's
// principal axis, from 2 % of its length in front of the head to the far end
// of the tail. The head is the end whose body, 15-30 % of the length in from
// the end, is the thicker (a tail narrows to its peduncle there); "up" is the
// file's +Y made perpendicular to the axis. Both can be given instead. The
// model is returned in fish space: head toward -x, up +y, axis centred on the
// origin, at the file's scale.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fish/fish_model.h"

namespace finray::fish {

struct GltfOptions {
  std::string mesh;                // only the mesh or node of this name ("" = all)
  std::optional<Vec3f> head;       // direction from the middle to the head, in file coordinates
  std::optional<Vec3f> up;         // dorsal direction, in file coordinates
};

struct GltfFish {
  FishModel model;
  // The image files of each material's textures; an empty path is none.
  struct TextureFiles {
    std::filesystem::path base_color;  // sRGB colour
    std::filesystem::path normal;      // tangent-space normals, linear data
    float normal_scale = 1;
    std::filesystem::path metallic_roughness;  // linear data: green roughness, blue metallic
    std::filesystem::path emissive;            // sRGB colour
  };
  std::vector<TextureFiles> textures;  // per material
  std::vector<std::string> warnings;                       // what was loaded but not honoured
};

// Throws std::runtime_error naming the file (and the element) for anything it
// cannot read: a missing or malformed file, Draco compression, sparse
// accessors, a primitive without positions, no triangles at all.
GltfFish load_gltf_fish(const std::filesystem::path& path, const GltfOptions& options = {});

}  // namespace finray::fish
