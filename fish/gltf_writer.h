// Writing a swimming fish as glTF 2.0 (finray export --gltf): the rest mesh
// with one morph target per key frame and an animation of the targets'
// weights that steps from key to key (each key's weight 1 at its time, the
// neighbours blending linearly between), so that any glTF viewer plays the
// swim. Materials are glTF metallic-roughness (with KHR_materials_clearcoat
// for a coat), vertex colours COLOR_0, and the model's texture images embedded.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fish/gltf_model.h"

namespace finray::fish {

struct GltfAnimation {
  std::string name = "fish";
  Mesh mesh;  // rest pose; its parts choose the materials
  std::vector<Material> materials;
  std::vector<GltfFish::MaterialTextures> textures;  // per material (may be empty: none)
  std::vector<std::vector<Vec3f>> positions;         // per key: the posed vertices
  std::vector<std::vector<Vec3f>> normals;           // per key
  std::vector<float> times;                          // per key, seconds, increasing
  float loop_end = 0;                                // > 0: a looping cycle; at this time the fish is back at key 0
  // The fins that move on their own, written as the node's extras
  // ("finray": {"head", "up", "fins": [{"part", "kind", "side", "vertices": [[first, count], ...]}]})
  // so that the file rigs as it was when read back (load_gltf_fish). The mesh is in fish space.
  std::vector<FinAxis> fins;
};

// Writes `path`: binary .glb, or .gltf with its buffer embedded as a data
// URI. The file appears whole or not at all (written beside it, then
// renamed). Returns warnings (a texture that glTF cannot carry); throws
// std::invalid_argument for inconsistent keys and std::runtime_error when it
// cannot write.
std::vector<std::string> write_gltf(const std::filesystem::path& path, const GltfAnimation& animation);

}  // namespace finray::fish
