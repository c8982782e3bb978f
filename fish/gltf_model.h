// Fish from glTF 2.0 files (.gltf with external or embedded buffers, .glb),
// read with tinygltf (which only this and gltf_writer.cpp include).
//
// The default scene's node hierarchy is walked with its transforms; every
// triangle primitive of every mesh (or only those of the mesh or node named)
// becomes a part named "MESH" or "MESH/INDEX". Materials take their
// metallic-roughness factors; each texture's image, a file or bytes embedded
// in the model, is handed to the caller to decode (fish/ knows no image
// library). Missing normals are computed.
//
// The fish is then rigged (docs/method.md §4): its body axis is the mesh's
// principal axis, from 2 % of its length in front of the head to the far end
// of the tail. The head is the end whose body, 15-30 % of the length in from
// the end, is the thicker (a tail narrows to its peduncle there); "up" is the
// file's +Y made perpendicular to the axis. Both can be given instead. The
// model is returned in fish space: head toward -x, up +y, axis centred on the
// origin, at the file's scale.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fish/fish_model.h"

namespace finray::fish {

struct GltfOptions {
  std::string mesh;              // only the mesh or node of this name ("" = all)
  std::optional<Vec3f> head;     // direction from the middle to the head, in file coordinates
  std::optional<Vec3f> up;       // dorsal direction, in file coordinates
  double read_time_limit = 120;  // seconds Assimp may take to read a file (load_assimp_fish)
};

// Where a texture's image is: a file beside the model, or encoded bytes
// embedded in it (a data URI, or a buffer view of a .glb).
struct TextureImage {
  std::filesystem::path file;                               // external
  std::shared_ptr<const std::vector<unsigned char>> bytes;  // embedded, as stored (PNG, JPEG, ...)
  std::string mime;                                         // embedded: "image/png", "image/jpeg", ...
  std::string name;                                         // for messages: the file, or "MODEL image N"
  bool empty() const { return file.empty() && !bytes; }
};

struct GltfFish {
  FishModel model;
  // The images of each material's textures; an empty one is none.
  struct MaterialTextures {
    TextureImage base_color;  // sRGB colour
    TextureImage normal;      // tangent-space normals, linear data
    float normal_scale = 1;
    TextureImage metallic_roughness;  // linear data: green roughness, blue metallic
    TextureImage emissive;            // sRGB colour
  };
  std::vector<MaterialTextures> textures;  // per material
  // How the fish was rigged, in the file's coordinates: what `finray info` reports.
  struct AutoRig {
    Vec3f head;               // unit: from the middle toward the head
    Vec3f up;                 // unit: the dorsal direction
    bool head_found = false;  // found (the wider end) rather than given
    bool up_found = false;    // turned from the file's +Y off the axis, or the second principal axis, rather than given
    Vec3f extent;             // length along the axis, height along up, width across both, file units
  } auto_rig;
  std::vector<std::string> warnings;  // what was loaded but not honoured
};

// Rigs a model read from a file (its mesh, in the file's coordinates, in
// out.model.mesh): turned and moved into fish space, its body axis found as
// the header says. Every model loader ends with it; `file` names it in errors.
void place_in_fish_space(GltfFish& out, const GltfOptions& options, const std::string& file);

// A fish from any model file: glTF (.gltf, .glb) by tinygltf, every other
// format Assimp reads (OBJ, FBX, COLLADA, STL, PLY, 3DS, ...) by
// load_assimp_fish. Throws std::runtime_error naming the file.
GltfFish load_model_fish(const std::filesystem::path& path, const GltfOptions& options = {});

// A fish from a file Assimp reads (fish/assimp_model.cpp): its node
// transforms applied, polygons triangulated, each mesh a part and each
// material its base colour, roughness, metallic, emission and opacity, with
// the base colour and normal textures it names (files beside the model, or
// embedded). OBJ's and FBX's texture v runs up, glTF's down: v is flipped.
// Assimp reads the file first in a child process, so that a file on which it
// crashes or hangs (past options.read_time_limit) is an error, not the end
// of finray.
GltfFish load_assimp_fish(const std::filesystem::path& path, const GltfOptions& options = {});

// Throws std::runtime_error naming the file (and the element) for anything it
// cannot read: a missing or malformed file, Draco compression, sparse
// accessors, a primitive without positions, no triangles at all.
GltfFish load_gltf_fish(const std::filesystem::path& path, const GltfOptions& options = {});

}  // namespace finray::fish
