#include "fish/gltf_writer.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"

namespace finray::fish {
namespace {

// KHR_materials_volume's thickness for a refracting body (an eye's cornea):
// metres of the mesh's own space, for viewers that approximate the volume by
// a thickness.
constexpr float kRefractingThickness = 0.002f;

// Appends typed data to the one buffer, as a bufferView and an accessor over it.
class Packer {
 public:
  explicit Packer(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  int view(const void* data, std::size_t bytes, int target) {
    std::vector<unsigned char>& buf = model_.buffers[0].data;
    buf.resize((buf.size() + 3) / 4 * 4);  // every view 4-byte aligned
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    model_.bufferViews.push_back(v);
    return int(model_.bufferViews.size() - 1);
  }

  int vec3(const std::vector<Vec3f>& v, bool bounds) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(Vec3f), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = v.size();
    if (bounds) {  // POSITION and its morph targets must give them
      Vec3f lo = v.empty() ? Vec3f{} : v[0], hi = lo;
      for (const Vec3f& p : v) lo = min(lo, p), hi = max(hi, p);
      a.minValues = {lo.x, lo.y, lo.z};
      a.maxValues = {hi.x, hi.y, hi.z};
    }
    return add(a);
  }

  int vec2(const std::vector<Vec2f>& v) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(Vec2f), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC2;
    a.count = v.size();
    return add(a);
  }

  int indices(const std::vector<std::uint32_t>& v) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = v.size();
    return add(a);
  }

  // Animation data: no buffer target; `per` floats per element.
  int floats(const std::vector<float>& v, int per, bool bounds) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * 4, 0);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = per == 1 ? TINYGLTF_TYPE_SCALAR : TINYGLTF_TYPE_VEC3;
    a.count = v.size() / std::size_t(per);
    if (bounds) {  // an animation's input must give them
      a.minValues = {*std::min_element(v.begin(), v.end())};
      a.maxValues = {*std::max_element(v.begin(), v.end())};
    }
    return add(a);
  }

 private:
  int add(const tinygltf::Accessor& a) {
    model_.accessors.push_back(a);
    return int(model_.accessors.size() - 1);
  }
  tinygltf::Model& model_;
};

std::vector<unsigned char> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An image as an embedded glTF image and texture; -1 (with a warning) when glTF cannot hold it.
// An image several materials share (one pointer to its bytes) is embedded
// once: `embedded` maps the bytes to their texture.
int embed_texture(tinygltf::Model& model, Packer& pack, const TextureImage& source,
                  std::map<const void*, int>& embedded, std::vector<std::string>& warnings) {
  if (source.empty()) return -1;
  if (source.bytes)
    if (const auto it = embedded.find(source.bytes.get()); it != embedded.end()) return it->second;
  std::string mime = source.mime;
  if (!source.bytes) {
    std::string ext = source.file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    mime = ext == ".png" ? "image/png" : (ext == ".jpg" || ext == ".jpeg") ? "image/jpeg" : "";
  }
  if (mime != "image/png" && mime != "image/jpeg") {
    warnings.push_back("texture " + source.name + ": glTF holds PNG or JPEG images only, not written");
    return -1;
  }
  const std::vector<unsigned char> bytes = source.bytes ? *source.bytes : read_bytes(source.file);
  if (bytes.empty()) {
    warnings.push_back("texture " + source.name + " cannot be read, not written");
    return -1;
  }
  tinygltf::Image image;
  image.name = source.bytes ? source.name : source.file.filename().string();
  image.mimeType = mime;
  image.bufferView = pack.view(bytes.data(), bytes.size(), 0);
  model.images.push_back(image);
  if (model.samplers.empty()) {  // linear, repeating: the one every texture uses
    model.samplers.emplace_back();
    model.samplers[0].wrapS = model.samplers[0].wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  }
  tinygltf::Texture texture;
  texture.source = int(model.images.size() - 1);
  texture.sampler = 0;
  model.textures.push_back(texture);
  if (source.bytes) embedded[source.bytes.get()] = int(model.textures.size() - 1);
  return int(model.textures.size() - 1);
}

// The fins' parts, kinds, sides and vertices, and the fish-space directions, as the node's extras.
tinygltf::Value rig_extras(const GltfAnimation& anim) {
  using V = tinygltf::Value;
  V::Array fins;
  for (const FinAxis& f : anim.fins) {
    std::vector<std::uint32_t> v = f.vertices;
    std::sort(v.begin(), v.end());
    V::Array ranges;
    for (std::size_t i = 0; i < v.size();) {
      std::size_t j = i + 1;
      while (j < v.size() && v[j] == v[j - 1] + 1) ++j;
      ranges.push_back(V(V::Array{V(int(v[i])), V(int(j - i))}));
      i = j;
    }
    fins.push_back(V(V::Object{{"part", V(f.part)},
                               {"kind", V(std::string(name_of(f.kind)))},
                               {"side", V(double(f.side))},
                               {"vertices", V(std::move(ranges))}}));
  }
  return V(V::Object{{"finray", V(V::Object{{"head", V(V::Array{V(-1.0), V(0.0), V(0.0)})},
                                            {"up", V(V::Array{V(0.0), V(1.0), V(0.0)})},
                                            {"fins", V(std::move(fins))}})}});
}

// The animation's key poses, times and loop are consistent with its mesh; throws std::invalid_argument if not.
void check_animation(const GltfAnimation& anim) {
  const Mesh& mesh = anim.mesh;
  const std::size_t n = mesh.positions.size(), keys = anim.positions.size();
  if (keys == 0 || anim.normals.size() != keys || anim.times.size() != keys)
    throw std::invalid_argument("glTF export: " + std::to_string(keys) + " key poses, " +
                                std::to_string(anim.normals.size()) + " normal sets and " +
                                std::to_string(anim.times.size()) + " times");
  for (std::size_t k = 0; k < keys; ++k) {
    if (anim.positions[k].size() != n || anim.normals[k].size() != n)
      throw std::invalid_argument("glTF export: key " + std::to_string(k) + " has another vertex count");
    if (k > 0 && !(anim.times[k] > anim.times[k - 1]))
      throw std::invalid_argument("glTF export: key times must increase");
  }
  if (anim.loop_end > 0 && !(anim.loop_end > anim.times.back()))
    throw std::invalid_argument("glTF export: the loop must end after the last key");
  validate_mesh(mesh);
}

// The materials (their textures embedded), in the animation's order.
void add_materials(tinygltf::Model& model, Packer& pack, const GltfAnimation& anim,
                   std::vector<std::string>& warnings) {
  std::set<std::string> used;
  std::map<const void*, int> embedded;
  for (std::size_t m = 0; m < anim.materials.size(); ++m) {
    const Material& src = anim.materials[m];
    tinygltf::Material mat;
    mat.name = src.name;
    mat.pbrMetallicRoughness.baseColorFactor = {src.base_color.x, src.base_color.y, src.base_color.z, src.alpha};
    mat.pbrMetallicRoughness.metallicFactor = src.metallic;
    mat.pbrMetallicRoughness.roughnessFactor = src.roughness;
    mat.emissiveFactor = {src.emission.x, src.emission.y, src.emission.z};
    // Fins are single sheets, seen from both sides; a refracting body (a glTF volume) from outside.
    mat.doubleSided = !(src.refraction_ior > 0);
    mat.alphaMode = src.alpha_mode == AlphaMode::mask    ? "MASK"
                    : src.alpha_mode == AlphaMode::blend ? "BLEND"
                                                         : "OPAQUE";
    mat.alphaCutoff = src.alpha_cutoff;
    auto add = [&](const char* name, tinygltf::Value::Object object) {
      mat.extensions[name] = tinygltf::Value(std::move(object));
      used.insert(name);
    };
    auto colour = [](Vec3f c) {
      return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(double(c.x)), tinygltf::Value(double(c.y)),
                                                    tinygltf::Value(double(c.z))});
    };
    if (src.coat > 0)
      add("KHR_materials_clearcoat", {{"clearcoatFactor", tinygltf::Value(double(src.coat))},
                                      {"clearcoatRoughnessFactor", tinygltf::Value(double(src.coat_roughness))}});
    if (src.iridescence > 0)
      add("KHR_materials_iridescence",
          {{"iridescenceFactor", tinygltf::Value(double(src.iridescence))},
           {"iridescenceIor", tinygltf::Value(double(src.iridescence_ior))},
           {"iridescenceThicknessMinimum", tinygltf::Value(double(src.iridescence_thickness_min))},
           {"iridescenceThicknessMaximum", tinygltf::Value(double(src.iridescence_thickness_max))}});
    if (src.transmission > 0)
      add("KHR_materials_diffuse_transmission",
          {{"diffuseTransmissionFactor", tinygltf::Value(double(src.transmission))},
           {"diffuseTransmissionColorFactor", colour(src.transmission_color)}});
    if (src.refraction_ior > 0) {  // a refracting body: clear, with a volume and its index
      add("KHR_materials_transmission", {{"transmissionFactor", tinygltf::Value(1.0)}});
      add("KHR_materials_volume", {{"thicknessFactor", tinygltf::Value(double(kRefractingThickness))}});
      add("KHR_materials_ior", {{"ior", tinygltf::Value(double(src.refraction_ior))}});
    }
    if (m < anim.textures.size()) {
      const GltfFish::MaterialTextures& t = anim.textures[m];
      mat.pbrMetallicRoughness.baseColorTexture.index = embed_texture(model, pack, t.base_color, embedded, warnings);
      mat.pbrMetallicRoughness.metallicRoughnessTexture.index =
          embed_texture(model, pack, t.metallic_roughness, embedded, warnings);
      mat.normalTexture.index = embed_texture(model, pack, t.normal, embedded, warnings);
      mat.normalTexture.scale = t.normal_scale;
      mat.emissiveTexture.index = embed_texture(model, pack, t.emissive, embedded, warnings);
    }
    model.materials.push_back(mat);
  }
  model.extensionsUsed.insert(model.extensionsUsed.end(), used.begin(), used.end());
}

// The mesh with one morph target per key pose (differences from rest), one
// primitive per material, and the node and scene that hold it.
void add_mesh(tinygltf::Model& model, Packer& pack, const GltfAnimation& anim) {
  const Mesh& mesh = anim.mesh;
  const std::size_t n = mesh.positions.size(), keys = anim.positions.size();
  // The vertex data, shared by every primitive; the targets hold differences from rest.
  const int position = pack.vec3(mesh.positions, true), normal = pack.vec3(mesh.normals, false);
  const int uv = mesh.uvs.empty() ? -1 : pack.vec2(mesh.uvs);
  const int uv2 = mesh.uvs2.empty() ? -1 : pack.vec2(mesh.uvs2);
  const int color = mesh.colors.empty() ? -1 : pack.vec3(mesh.colors, false);
  std::vector<std::pair<int, int>> targets;
  std::vector<Vec3f> dp(n), dn(n);
  for (std::size_t k = 0; k < keys; ++k) {
    for (std::size_t i = 0; i < n; ++i)
      dp[i] = anim.positions[k][i] - mesh.positions[i], dn[i] = anim.normals[k][i] - mesh.normals[i];
    targets.push_back({pack.vec3(dp, true), pack.vec3(dn, false)});
  }
  // One primitive per material, over the triangles of the parts that use it.
  tinygltf::Mesh gm;
  gm.name = anim.name;
  gm.weights.assign(keys, 0.0);
  std::vector<std::vector<std::uint32_t>> by_material(std::max<std::size_t>(anim.materials.size(), 1));
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const std::uint32_t m = mesh.parts[mesh.triangle_part[t]].material;
    if (m >= by_material.size()) throw std::invalid_argument("glTF export: a part's material is out of range");
    by_material[m].insert(by_material[m].end(), &mesh.indices[3 * t], &mesh.indices[3 * t] + 3);
  }
  for (std::size_t m = 0; m < by_material.size(); ++m) {
    if (by_material[m].empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = anim.materials.empty() ? -1 : int(m);
    prim.indices = pack.indices(by_material[m]);
    prim.attributes["POSITION"] = position;
    prim.attributes["NORMAL"] = normal;
    if (uv >= 0) prim.attributes["TEXCOORD_0"] = uv;
    if (uv2 >= 0) prim.attributes["TEXCOORD_1"] = uv2;
    if (color >= 0) prim.attributes["COLOR_0"] = color;
    for (const auto& [p, q] : targets) prim.targets.push_back({{"POSITION", p}, {"NORMAL", q}});
    gm.primitives.push_back(prim);
  }
  model.meshes.push_back(gm);
  tinygltf::Node node;
  node.name = anim.name;
  node.mesh = 0;
  if (!anim.fins.empty()) node.extras = rig_extras(anim);
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
}

// The morph weights over time: key k is 1 at its time and 0 at every other key's.
void add_animation(tinygltf::Model& model, Packer& pack, const GltfAnimation& anim) {
  const std::size_t keys = anim.positions.size();
  std::vector<float> times = anim.times, weights;
  if (anim.loop_end > 0) times.push_back(anim.loop_end);
  for (std::size_t s = 0; s < times.size(); ++s)
    for (std::size_t k = 0; k < keys; ++k) weights.push_back(k == s % keys ? 1.0f : 0.0f);
  tinygltf::Animation animation;
  animation.name = anim.loop_end > 0 ? "swim cycle" : "swim";
  tinygltf::AnimationSampler sampler;
  sampler.input = pack.floats(times, 1, true);
  sampler.output = pack.floats(weights, 1, false);
  sampler.interpolation = "LINEAR";
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  animation.channels.push_back(channel);
  model.animations.push_back(animation);
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4);
}

// The model to `path` (.glb binary, else .gltf text), through a temporary file.
void write_model(const std::filesystem::path& path, tinygltf::Model& model) {
  const bool binary = path.extension() == ".glb";
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary))
    throw std::runtime_error(path.string() + ": the glTF writer failed");
  const std::filesystem::path tmp = temporary_path_for(path);
  try {
    std::ofstream file(tmp, std::ios::binary);
    const std::string bytes = out.str();
    file.write(bytes.data(), std::streamsize(bytes.size()));
    file.close();
    if (!file) throw std::runtime_error(path.string() + ": cannot write");
    commit_temporary(tmp, path);
  } catch (...) {
    discard_temporary(tmp);
    throw;
  }
}

}  // namespace

std::vector<std::string> write_gltf(const std::filesystem::path& path, const GltfAnimation& anim) {
  check_animation(anim);
  std::vector<std::string> warnings;
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "finray";
  Packer pack(model);
  add_materials(model, pack, anim, warnings);
  add_mesh(model, pack, anim);
  add_animation(model, pack, anim);
  write_model(path, model);
  return warnings;
}

}  // namespace finray::fish
