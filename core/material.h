// Surface description shared by the model sources (procedural fish, files)
// and the renderer.
#pragma once

#include <memory>
#include <string>

#include "core/pattern.h"
#include "core/texture.h"
#include "core/vecmath.h"

namespace finray {

// glTF's alphaMode: how a material's alpha (its factor times its texture's)
// cuts it out. Cut-out surfaces let rays and shadows through.
enum class AlphaMode {
  opaque,  // alpha is ignored
  mask,    // transparent where alpha < alpha_cutoff
  blend,   // transparent with probability 1 - alpha (hashed per hit point, so deterministic)
};

// glTF-style metallic-roughness material: a Lambertian base under a GGX
// specular layer (see renderer/bsdf.h), with the extensions a fish needs.
struct Material {
  std::string name;                       // for messages and reports
  Vec3f base_color = {0.8f, 0.8f, 0.8f};  // linear albedo, multiplied by vertex colours
  float metallic = 0;                     // 0 dielectric .. 1 metal
  float roughness = 0.5f;                 // perceptual roughness; GGX alpha = roughness^2
  float specular = 0.5f;                  // dielectric reflectance scale: F0 = 0.08 * specular (0.5 -> 4 %)
  // Share of the diffuse base passed through to the other side of a thin
  // sheet (a fin) instead of reflected: diffuse transmission, 0 .. 1, in
  // `transmission_color` (not the base colour's: a dark membrane may pass
  // much light), as glTF's KHR_materials_diffuse_transmission has it.
  float transmission = 0;
  Vec3f transmission_color = {1, 1, 1};
  // A thin film over the specular layer, whose interference colours the
  // reflection (glTF's KHR_materials_iridescence; renderer/bsdf.h): its
  // weight 0 .. 1, its index of refraction, and its thickness in nanometres,
  // from the minimum to the maximum as a pattern's `film` goes from 0 to 1.
  float iridescence = 0;
  float iridescence_ior = 1.3f;
  float iridescence_thickness_min = 100;
  float iridescence_thickness_max = 400;
  // A clear refracting body of this index of refraction (an eye's cornea;
  // glTF's KHR_materials_transmission with KHR_materials_volume and _ior):
  // when set, the surface is a smooth or rough dielectric boundary (GGX,
  // `roughness`) and nothing else; 0: an opaque or thin surface.
  float refraction_ior = 0;
  float coat = 0;                // weight of a clear GGX coat over everything (wet skin), 0 .. 1
  float coat_roughness = 0.05f;  // perceptual roughness of the coat
  Vec3f emission = {};           // emitted radiance, W/(m^2 sr), from both sides
  // Multiplies base_color at the mesh's uvs (glTF's baseColorTexture); shared, read-only.
  std::shared_ptr<const Texture> base_color_texture;
  // Tangent-space normals (glTF's normalTexture: +x along increasing u, +y
  // along decreasing v), linear RGB in [0, 1]; x and y scaled by normal_scale.
  std::shared_ptr<const Texture> normal_texture;
  float normal_scale = 1;
  AlphaMode alpha_mode = AlphaMode::opaque;
  float alpha = 1;                               // glTF baseColorFactor's alpha
  float alpha_cutoff = 0.5f;                     // for AlphaMode::mask
  std::shared_ptr<const Texture> alpha_texture;  // alpha in every channel (the base colour texture's)
  // glTF's metallicRoughnessTexture, linear data: green multiplies roughness, blue metallic.
  std::shared_ptr<const Texture> metallic_roughness_texture;
  std::shared_ptr<const Texture> emission_texture;  // multiplies emission (glTF's emissiveTexture)
  // Painted procedurally where a ray hits, over the textures (core/pattern.h).
  std::shared_ptr<const SurfacePattern> pattern;
};

}  // namespace finray
