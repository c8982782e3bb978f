#include "fish/gltf_materials.h"

#include <algorithm>

namespace finray::fish {
namespace {

// The number `key` of an extension's object, or `fallback`.
double number_in(const tinygltf::Value& object, const char* key, double fallback) {
  const tinygltf::Value& v = object.Get(key);
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}
// Its colour `key`, or `fallback`.
Vec3f colour_in(const tinygltf::Value& object, const char* key, Vec3f fallback) {
  const tinygltf::Value& v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() < 3) return fallback;
  return {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble()),
          float(v.Get(2).GetNumberAsDouble())};
}

// A material's factors and extensions (its textures are read elsewhere);
// what cannot be honoured as it is written goes to `warnings`.
Material make_material(const tinygltf::Material& m, std::vector<std::string>& warnings) {
  Material out;
  out.name = m.name;
  const auto& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() >= 3)
    out.base_color = {float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2])};
  out.metallic = float(pbr.metallicFactor);
  out.roughness = float(pbr.roughnessFactor);
  if (pbr.baseColorFactor.size() >= 4) out.alpha = float(pbr.baseColorFactor[3]);
  out.alpha_mode = m.alphaMode == "MASK"    ? AlphaMode::mask
                   : m.alphaMode == "BLEND" ? AlphaMode::blend
                                            : AlphaMode::opaque;
  out.alpha_cutoff = float(m.alphaCutoff);
  // emissiveFactor: an emitter the path tracer samples as a light.
  if (m.emissiveFactor.size() >= 3)
    out.emission = {float(m.emissiveFactor[0]), float(m.emissiveFactor[1]), float(m.emissiveFactor[2])};
  // KHR_materials_pbrSpecularGlossiness, from older exporters: the diffuse
  // colour as the base colour of a dielectric, roughness 1 - glossiness.
  if (const auto it = m.extensions.find(kSpecularGlossiness); it != m.extensions.end()) {
    const tinygltf::Value& diffuse = it->second.Get("diffuseFactor");
    if (diffuse.IsArray() && diffuse.ArrayLen() == 4) {
      auto at = [&](int i) { return float(diffuse.Get(i).GetNumberAsDouble()); };
      out.base_color = {at(0), at(1), at(2)};
      out.alpha = at(3);
    } else {
      out.base_color = {1, 1, 1};
    }
    const tinygltf::Value& gloss = it->second.Get("glossinessFactor");
    out.roughness = 1 - float(std::clamp(gloss.IsNumber() ? gloss.GetNumberAsDouble() : 1.0, 0.0, 1.0));
    out.metallic = 0;
  }
  auto extension = [&](const char* name) -> const tinygltf::Value* {
    const auto it = m.extensions.find(name);
    return it == m.extensions.end() ? nullptr : &it->second;
  };
  auto unit = [](double v) { return float(std::clamp(v, 0.0, 1.0)); };
  // KHR_materials_clearcoat: the wet coat (its textures are not read).
  if (const tinygltf::Value* e = extension("KHR_materials_clearcoat")) {
    out.coat = unit(number_in(*e, "clearcoatFactor", 0));
    out.coat_roughness = unit(number_in(*e, "clearcoatRoughnessFactor", 0));
  }
  // KHR_materials_iridescence: the thin film (without its textures, at its
  // maximum thickness, as the extension has it then).
  if (const tinygltf::Value* e = extension("KHR_materials_iridescence")) {
    out.iridescence = unit(number_in(*e, "iridescenceFactor", 0));
    out.iridescence_ior = float(std::max(1.0, number_in(*e, "iridescenceIor", 1.3)));
    out.iridescence_thickness_min = float(std::max(0.0, number_in(*e, "iridescenceThicknessMinimum", 100)));
    out.iridescence_thickness_max = float(std::max(0.0, number_in(*e, "iridescenceThicknessMaximum", 400)));
    if (e->Has("iridescenceTexture") || e->Has("iridescenceThicknessTexture"))
      warnings.push_back("material \"" + m.name + "\": its iridescence textures are not used");
  }
  // KHR_materials_diffuse_transmission: a thin sheet passing light through, diffused.
  if (const tinygltf::Value* e = extension("KHR_materials_diffuse_transmission")) {
    out.transmission = unit(number_in(*e, "diffuseTransmissionFactor", 0));
    out.transmission_color = colour_in(*e, "diffuseTransmissionColorFactor", {1, 1, 1});
  }
  // KHR_materials_transmission: with a volume (KHR_materials_volume, a
  // thickness), a closed refracting body of KHR_materials_ior's index;
  // without one, a thin wall, which finray passes light through diffusely.
  if (const tinygltf::Value* e = extension("KHR_materials_transmission")) {
    const float transmission = unit(number_in(*e, "transmissionFactor", 0));
    const tinygltf::Value* volume = extension("KHR_materials_volume");
    if (transmission > 0 && volume && number_in(*volume, "thicknessFactor", 0) > 0) {
      const tinygltf::Value* ior = extension("KHR_materials_ior");
      out.refraction_ior = float(std::max(1.0, ior ? number_in(*ior, "ior", 1.5) : 1.5));
      if (transmission < 1)
        warnings.push_back("material \"" + m.name + "\": transmission " + std::to_string(transmission) +
                           " with a volume is read as a fully clear refracting body");
    } else if (transmission > 0 && !extension("KHR_materials_diffuse_transmission")) {
      out.transmission = transmission;
      warnings.push_back("material \"" + m.name +
                         "\": its thin-walled transmission is read as diffuse transmission (a fin's)");
    }
  }
  return out;
}

// The texture index a specular-glossiness material gives its diffuse colour, or -1.
int diffuse_texture(const tinygltf::Material& m) {
  const auto it = m.extensions.find(kSpecularGlossiness);
  if (it == m.extensions.end()) return -1;
  const tinygltf::Value& t = it->second.Get("diffuseTexture");
  return t.IsObject() && t.Get("index").IsInt() ? t.Get("index").GetNumberAsInt() : -1;
}

}  // namespace

std::uint32_t MaterialTable::index(int m) {
  int& slot = m >= 0 && std::size_t(m) < gltf.materials.size() ? material_of_gltf[std::size_t(m)] : default_material;
  if (slot < 0) {
    slot = int(out.model.materials.size());
    if (m >= 0 && std::size_t(m) < gltf.materials.size()) {
      const tinygltf::Material& gm = gltf.materials[std::size_t(m)];
      out.model.materials.push_back(make_material(gm, out.warnings));
      const int base = gm.pbrMetallicRoughness.baseColorTexture.index >= 0
                           ? gm.pbrMetallicRoughness.baseColorTexture.index
                           : diffuse_texture(gm);
      if (gm.extensions.count(kSpecularGlossiness))
        out.warnings.push_back("material \"" + gm.name +
                               "\": specular-glossiness read as metallic-roughness (diffuse colour, 1 - glossiness)");
      out.textures.push_back(
          {image_of(gm, base, "base colour"), image_of(gm, gm.normalTexture.index, "normal"),
           float(gm.normalTexture.scale),
           image_of(gm, gm.pbrMetallicRoughness.metallicRoughnessTexture.index, "metallic-roughness"),
           image_of(gm, gm.emissiveTexture.index, "emissive")});
      if (gm.occlusionTexture.index >= 0)
        out.warnings.push_back("material \"" + gm.name +
                               "\": its occlusion texture is not used (the path tracer finds occlusion itself)");
    } else {
      out.model.materials.push_back(Material{.name = "default"});
      out.textures.emplace_back();
    }
  }
  return std::uint32_t(slot);
}

TextureImage MaterialTable::image_of(const tinygltf::Material& gm, int tex, const char* what) {
  TextureImage texture;
  if (tex < 0) return texture;
  const int source = std::size_t(tex) < gltf.textures.size() ? gltf.textures[std::size_t(tex)].source : -1;
  if (source < 0 || std::size_t(source) >= gltf.images.size()) {
    out.warnings.push_back("material \"" + gm.name + "\": its " + what + " texture has no image, not used");
    return texture;
  }
  const tinygltf::Image& image = gltf.images[std::size_t(source)];
  if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
    texture.file = path.parent_path() / image.uri;
    texture.name = texture.file.string();
  } else if (!image.image.empty()) {
    texture.bytes = std::make_shared<const std::vector<unsigned char>>(image.image);
    texture.mime = image.mimeType;
    if (texture.mime.empty() && image.uri.rfind("data:", 0) == 0)  // data:image/png;base64,...
      texture.mime = image.uri.substr(5, image.uri.find(';') - 5);
    texture.name = file + " image " + std::to_string(source);
  } else {
    out.warnings.push_back("material \"" + gm.name + "\": its " + what + " texture's image is empty, not used");
  }
  return texture;
}

}  // namespace finray::fish
