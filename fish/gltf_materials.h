// A glTF file's materials read as finray's (gltf_model.cpp reads the rest):
// the metallic-roughness factors, the extensions finray honours, their
// textures' images kept as stored for the caller to decode.
#pragma once

#include <tiny_gltf.h>

#include <filesystem>
#include <string>
#include <vector>

#include "fish/gltf_model.h"

namespace finray::fish {

// Older exporters' materials, read as metallic-roughness.
inline constexpr const char* kSpecularGlossiness = "KHR_materials_pbrSpecularGlossiness";
// The extensions whose meaning finray reads (a required one of these is no error).
inline constexpr const char* kReadExtensions[] = {"KHR_materials_clearcoat",    kSpecularGlossiness,
                                                  "KHR_materials_iridescence",  "KHR_materials_diffuse_transmission",
                                                  "KHR_materials_transmission", "KHR_materials_volume",
                                                  "KHR_materials_ior"};

// The file's materials as finray's, made when a primitive first uses one
// (with their textures' images, in the same order), and a default material
// for primitives that name none.
struct MaterialTable {
  const tinygltf::Model& gltf;
  const std::filesystem::path& path;
  const std::string& file;
  GltfFish& out;
  std::vector<int> material_of_gltf = std::vector<int>(gltf.materials.size(), -1);
  int default_material = -1;

  // finray's index of glTF material m (-1 or out of range: the default).
  std::uint32_t index(int m);
  // The image of texture `tex` (an index into the file's textures), or none.
  TextureImage image_of(const tinygltf::Material& gm, int tex, const char* what);
};

}  // namespace finray::fish
