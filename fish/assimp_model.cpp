// Fish from the model formats Assimp reads (fish/gltf_model.h: load_assimp_fish).
// Only this file includes Assimp.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>

#include "fish/gltf_model.h"

namespace finray::fish {
namespace {

constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                            aiProcess_SortByPType | aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;

// Points and lines are dropped; every polygon becomes triangles, every node
// transform is applied, normals are made where the file has none. Meshes of
// one material are not merged, so that each keeps its name (a fin, a level of
// detail).
const aiScene* read_scene(Assimp::Importer& importer, const std::string& file) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_PTV_KEEP_HIERARCHY, true);
  return importer.ReadFile(file, kSteps);
}

// Assimp does not return from some malformed files, and aborts the process
// on others (Debian builds it with its assertions on); fuzzing found both
// (tests/fuzz/model_fuzz.cpp). So it first reads the file in a child process:
// one that crashes, or has not finished after `limit` seconds, is killed and
// the file is an error.
void try_in_a_child(const std::string& file, double limit) {
  const pid_t pid = ::fork();
  if (pid < 0) return;  // no child: read in this process, unguarded
  if (pid == 0) {
    // A crash is a crash here, whatever handlers the process installed (a
    // fuzzer's, a sanitizer's): the parent tells it by the signal.
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    Assimp::Importer importer;
    read_scene(importer, file);
    ::_exit(0);
  }
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  auto wait = std::chrono::microseconds(200);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      char m[160];
      std::snprintf(m, sizeof m, ": Assimp had not finished reading it after %g s (a malformed file?)", limit);
      throw std::runtime_error(file + m);
    }
    std::this_thread::sleep_for(wait);
    wait = std::min(wait * 2, std::chrono::microseconds(20000));
  }
  if (WIFSIGNALED(status))
    throw std::runtime_error(file + ": Assimp crashed reading it (" + ::strsignal(WTERMSIG(status)) +
                             "): a malformed file, or one this Assimp cannot read");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(file + ": Assimp failed reading it (its reader exited with status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

Vec3f colour(const aiMaterial& m, const char* key, unsigned type, unsigned index, Vec3f fallback) {
  aiColor4D c;
  return m.Get(key, type, index, c) == AI_SUCCESS ? Vec3f{c.r, c.g, c.b} : fallback;
}

float number(const aiMaterial& m, const char* key, unsigned type, unsigned index, float fallback) {
  ai_real v;
  return m.Get(key, type, index, v) == AI_SUCCESS ? float(v) : fallback;
}

// The image a material names for a texture type: a file beside the model,
// or one embedded in it ("*N", or a name the file holds).
TextureImage texture(const aiScene& scene, const aiMaterial& m, std::initializer_list<aiTextureType> types,
                     const std::filesystem::path& dir, const std::string& file, std::vector<std::string>& warnings) {
  for (aiTextureType type : types) {
    aiString name;
    if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &name) != AI_SUCCESS) continue;
    TextureImage image;
    image.name = name.C_Str();
    if (const aiTexture* t = scene.GetEmbeddedTexture(name.C_Str())) {
      if (t->mHeight != 0) {  // raw texels: finray decodes files only
        warnings.push_back(file + ": embedded texture " + image.name + " is not an encoded image; it is not used");
        return {};
      }
      const auto* bytes = reinterpret_cast<const unsigned char*>(t->pcData);
      image.bytes = std::make_shared<const std::vector<unsigned char>>(bytes, bytes + t->mWidth);
      const std::string hint = t->achFormatHint;
      image.mime = hint == "jpg" || hint == "jpeg" ? "image/jpeg" : "image/" + hint;
      image.name = file + " " + image.name;
      return image;
    }
    std::string relative = name.C_Str();
    std::replace(relative.begin(), relative.end(), '\\', '/');  // files written on Windows
    image.file = dir / relative;
    return image;
  }
  return {};
}

}  // namespace

GltfFish load_assimp_fish(const std::filesystem::path& path, const GltfOptions& options) {
  const std::string file = path.string();
  try_in_a_child(file, options.read_time_limit);
  Assimp::Importer importer;
  const aiScene* scene = read_scene(importer, file);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::runtime_error(
        file + ": " + (importer.GetErrorString()[0] ? importer.GetErrorString() : "not a model file Assimp reads"));
  GltfFish out;
  Mesh& mesh = out.model.mesh;
  const std::filesystem::path dir = path.parent_path();
  std::vector<int> material_of(scene->mNumMaterials, -1);  // Assimp's material -> ours, made when first used
  bool matched = options.mesh.empty();
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh& am = *scene->mMeshes[mi];
    if (!(am.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am.mNumVertices == 0) continue;
    const std::string name = am.mName.length > 0 ? am.mName.C_Str() : "mesh " + std::to_string(mi);
    if (!options.mesh.empty() && name != options.mesh) continue;
    matched = true;
    if (am.mMaterialIndex >= scene->mNumMaterials)
      throw std::runtime_error(file + ": mesh \"" + name + "\" has no material " + std::to_string(am.mMaterialIndex));
    int& ours = material_of[am.mMaterialIndex];
    if (ours < 0) {
      const aiMaterial& m = *scene->mMaterials[am.mMaterialIndex];
      Material mat;
      aiString mat_name;
      if (m.Get(AI_MATKEY_NAME, mat_name) == AI_SUCCESS) mat.name = mat_name.C_Str();
      mat.base_color = colour(m, AI_MATKEY_BASE_COLOR, colour(m, AI_MATKEY_COLOR_DIFFUSE, mat.base_color));
      mat.roughness = std::clamp(number(m, AI_MATKEY_ROUGHNESS_FACTOR, mat.roughness), 0.0f, 1.0f);
      mat.metallic = std::clamp(number(m, AI_MATKEY_METALLIC_FACTOR, mat.metallic), 0.0f, 1.0f);
      mat.emission = colour(m, AI_MATKEY_COLOR_EMISSIVE, {});
      mat.alpha = std::clamp(number(m, AI_MATKEY_OPACITY, 1), 0.0f, 1.0f);
      if (mat.alpha < 1) mat.alpha_mode = AlphaMode::blend;
      GltfFish::MaterialTextures t;
      t.base_color = texture(*scene, m, {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}, dir, file, out.warnings);
      t.normal = texture(*scene, m, {aiTextureType_NORMALS, aiTextureType_NORMAL_CAMERA}, dir, file, out.warnings);
      t.emissive = texture(*scene, m, {aiTextureType_EMISSIVE, aiTextureType_EMISSION_COLOR}, dir, file, out.warnings);
      ours = int(out.model.materials.size());
      out.model.materials.push_back(std::move(mat));
      out.textures.push_back(std::move(t));
    }
    const auto first = std::uint32_t(mesh.positions.size());
    const auto part = std::uint32_t(mesh.parts.size());
    mesh.parts.push_back({name, std::uint32_t(ours)});
    const bool uvs = am.HasTextureCoords(0), colours = am.HasVertexColors(0);
    // Once any part has uvs or colours, every vertex has one: the parts
    // before this one, and a part without them, are filled in.
    if (uvs && mesh.uvs.empty()) mesh.uvs.resize(first);
    if (colours && mesh.colors.empty()) mesh.colors.resize(first, Vec3f{1, 1, 1});
    for (unsigned v = 0; v < am.mNumVertices; ++v) {
      const aiVector3D& p = am.mVertices[v];
      mesh.positions.push_back({p.x, p.y, p.z});
      const aiVector3D n = am.HasNormals() ? am.mNormals[v] : aiVector3D(0, 1, 0);
      mesh.normals.push_back({n.x, n.y, n.z});
      if (uvs) mesh.uvs.push_back({am.mTextureCoords[0][v].x, 1 - am.mTextureCoords[0][v].y});
      if (colours) mesh.colors.push_back({am.mColors[0][v].r, am.mColors[0][v].g, am.mColors[0][v].b});
    }
    if (!mesh.uvs.empty()) mesh.uvs.resize(mesh.positions.size());
    if (!mesh.colors.empty()) mesh.colors.resize(mesh.positions.size(), Vec3f{1, 1, 1});
    for (unsigned f = 0; f < am.mNumFaces; ++f) {
      const aiFace& face = am.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) mesh.indices.push_back(first + face.mIndices[k]);
      mesh.triangle_part.push_back(part);
    }
  }
  if (!matched) throw std::runtime_error(file + ": no mesh named \"" + options.mesh + "\"");
  if (mesh.indices.empty()) throw std::runtime_error(file + ": no triangles to swim with");
  // FBX keeps its unit as centimetres per file unit (UnitScaleFactor: 1 for
  // centimetres, 100 for metres), which Assimp reports but does not apply:
  // Blender's FBX of a 1 m fish reads as 100 units. Into metres.
  if (float cm = 0; scene->mMetaData && scene->mMetaData->Get("UnitScaleFactor", cm) && cm > 0 && cm != 100)
    for (Vec3f& p : mesh.positions) p = p * (cm / 100);
  validate_mesh(mesh);
  place_in_fish_space(out, options, file);
  return out;
}

}  // namespace finray::fish
