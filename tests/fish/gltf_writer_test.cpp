// glTF export (fish/gltf_writer.h): what it writes loads back as it was, its
// morph targets and weights reproduce every key pose, it carries textures,
// and the Khronos validator finds no errors in it.
#include "fish/gltf_writer.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "app/commands/commands.h"
#include "fish/base64.h"
#include "fish/species.h"
#include "renderer/image_io.h"

namespace finray::fish {
namespace {

namespace fs = std::filesystem;

using test_support::TempDir;

// A small tuna (with its side-view uvs), and three key poses: a sideways wave of growing amplitude.
GltfAnimation small_swim() {
  GltfAnimation a;
  a.name = "tuna";
  FishModel tuna = make_tuna({1.0f, 24, 16});
  a.mesh = tuna.mesh;
  a.materials = tuna.materials;
  for (int k = 0; k < 3; ++k) {
    std::vector<Vec3f> p = a.mesh.positions;
    for (Vec3f& q : p) q.z += 0.05f * float(k) * std::sin(6 * q.x);
    a.positions.push_back(p);
    a.normals.push_back(a.mesh.normals);
    a.times.push_back(0.25f * float(k));
  }
  a.loop_end = 0.75f;
  return a;
}

// An 8x8 checker PNG in `dir`, as a texture for the fish.
TextureImage write_checker(const fs::path& dir) {
  render::Image checker = render::make_image(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) checker.at(x, y) = Vec3f(float((x + y) % 2));
  render::write_png(dir / "skin.png", checker);
  return {.file = dir / "skin.png", .name = "skin.png"};
}

tinygltf::Model parse(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = file.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
                                             : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
  EXPECT_TRUE(ok) << err;
  return model;
}

std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors.at(std::size_t(accessor));
  const tinygltf::BufferView& v = m.bufferViews.at(std::size_t(a.bufferView));
  const int per = a.type == TINYGLTF_TYPE_VEC3 ? 3 : (a.type == TINYGLTF_TYPE_VEC2 ? 2 : 1);
  std::vector<float> out(a.count * std::size_t(per));
  std::memcpy(out.data(), m.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset, out.size() * 4);
  return out;
}

TEST(GltfWriter, LoadsBackAsItWas) {
  TempDir dir("gltf_writer");
  const GltfAnimation a = small_swim();
  for (const char* name : {"fish.glb", "fish.gltf"}) {
    const fs::path file = dir.path / name;
    EXPECT_TRUE(write_gltf(file, a).empty());
    // The head and up given: the loader's principal axis of the tuna (tilted a
    // little by its fins) would turn it.
    const GltfFish back = load_gltf_fish(file, {.head = Vec3f{-1, 0, 0}, .up = Vec3f{0, 1, 0}});
    const Mesh& m = back.model.mesh;
    // One vertex array, shared by the primitives of every material, read back once.
    ASSERT_EQ(m.positions.size(), a.mesh.positions.size()) << name;
    ASSERT_EQ(m.indices.size(), a.mesh.indices.size()) << name;
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    ASSERT_EQ(m.colors.size(), m.positions.size());
    ASSERT_EQ(m.uvs2.size(), m.positions.size());  // the fins' own coordinates, TEXCOORD_1
    // The tuna is already in fish space (head toward -x, up +y); the loader
    // then only moves it to put its axis' middle on the origin.
    const Vec3f shift = m.positions[0] - a.mesh.positions[0];
    EXPECT_LT(length(shift), 0.02f);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      ASSERT_LT(distance(m.positions[i] - shift, a.mesh.positions[i]), 1e-5f) << name << " vertex " << i;
      ASSERT_LT(distance(m.normals[i], a.mesh.normals[i]), 1e-5f) << name << " vertex " << i;
      ASSERT_EQ(m.uvs[i].x, a.mesh.uvs[i].x);
      ASSERT_EQ(m.uvs[i].y, a.mesh.uvs[i].y);
      ASSERT_EQ(m.uvs2[i].x, a.mesh.uvs2[i].x);
      ASSERT_EQ(m.uvs2[i].y, a.mesh.uvs2[i].y);
      ASSERT_LT(distance(m.colors[i], a.mesh.colors[i]), 1e-6f);
    }
    ASSERT_EQ(back.model.materials.size(), a.materials.size());
    for (std::size_t k = 0; k < a.materials.size(); ++k) {
      const Material &x = back.model.materials[k], &y = a.materials[k];
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.base_color, y.base_color);
      EXPECT_FLOAT_EQ(x.roughness, y.roughness);
      EXPECT_FLOAT_EQ(x.metallic, y.metallic);
      EXPECT_EQ(x.alpha_mode, y.alpha_mode);
      EXPECT_FLOAT_EQ(x.coat, y.coat);  // KHR_materials_clearcoat
      EXPECT_FLOAT_EQ(x.coat_roughness, y.coat > 0 ? y.coat_roughness : x.coat_roughness);
      EXPECT_FLOAT_EQ(x.iridescence, y.iridescence);  // KHR_materials_iridescence
      if (y.iridescence > 0) {
        EXPECT_FLOAT_EQ(x.iridescence_ior, y.iridescence_ior);
        EXPECT_FLOAT_EQ(x.iridescence_thickness_min, y.iridescence_thickness_min);
        EXPECT_FLOAT_EQ(x.iridescence_thickness_max, y.iridescence_thickness_max);
      }
      EXPECT_FLOAT_EQ(x.transmission, y.transmission);  // KHR_materials_diffuse_transmission
      if (y.transmission > 0) {
        EXPECT_EQ(x.transmission_color, y.transmission_color);
      }
      EXPECT_FLOAT_EQ(x.refraction_ior, y.refraction_ior);  // KHR_materials_transmission, _volume and _ior
    }
    // The tuna has all three: a silvered skin, translucent fins and corneas.
    auto has = [&](auto member) {
      return std::any_of(a.materials.begin(), a.materials.end(), [&](const Material& mm) { return mm.*member > 0; });
    };
    EXPECT_TRUE(has(&Material::iridescence) && has(&Material::transmission) && has(&Material::refraction_ior));
    // The file's own animation is not what moves the fish in finray, and says so.
    ASSERT_EQ(back.warnings.size(), 2u);
    EXPECT_NE(back.warnings[0].find("1 animation(s) ignored"), std::string::npos) << back.warnings[0];
    EXPECT_NE(back.warnings[1].find("morph targets ignored"), std::string::npos) << back.warnings[1];
    // Each triangle keeps its material (the file groups them by material).
    auto by_triangle = [](const Mesh& mesh, const std::vector<Material>& materials) {
      std::map<std::array<std::uint32_t, 3>, std::string> out;
      for (std::size_t t = 0; t < triangle_count(mesh); ++t)
        out[{mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]}] =
            materials[mesh.parts[mesh.triangle_part[t]].material].name;
      return out;
    };
    EXPECT_EQ(by_triangle(m, back.model.materials), by_triangle(a.mesh, a.materials)) << name;
  }
}

TEST(GltfWriter, MorphTargetsAndWeightsReproduceEveryKey) {
  TempDir dir("gltf_writer");
  const GltfAnimation a = small_swim();
  write_gltf(dir.path / "fish.glb", a);
  const tinygltf::Model m = parse(dir.path / "fish.glb");
  ASSERT_EQ(m.meshes.size(), 1u);
  const std::vector<float> rest = floats(m, m.meshes[0].primitives[0].attributes.at("POSITION"));
  for (const tinygltf::Primitive& prim : m.meshes[0].primitives) {
    ASSERT_EQ(prim.targets.size(), a.positions.size());
    for (std::size_t k = 0; k < prim.targets.size(); ++k) {
      const std::vector<float> delta = floats(m, prim.targets[k].at("POSITION"));
      for (std::size_t i = 0; i < a.mesh.positions.size(); ++i)
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(rest[3 * i + std::size_t(c)] + delta[3 * i + std::size_t(c)], a.positions[k][i][c], 1e-6f);
    }
  }
  // The weights: one-hot at each key's time, and back to key 0 where the loop ends.
  ASSERT_EQ(m.animations.size(), 1u);
  const tinygltf::AnimationSampler& s = m.animations[0].samplers[0];
  EXPECT_EQ(s.interpolation, "LINEAR");
  EXPECT_EQ(m.animations[0].channels[0].target_path, "weights");
  const std::vector<float> times = floats(m, s.input), weights = floats(m, s.output);
  ASSERT_EQ(times, (std::vector<float>{0, 0.25f, 0.5f, 0.75f}));
  ASSERT_EQ(weights.size(), times.size() * 3);
  for (std::size_t t = 0; t < times.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(weights[3 * t + k], k == t % 3 ? 1.0f : 0.0f);
}

TEST(GltfWriter, EmbedsTexturesGltfCanHold) {
  TempDir dir("gltf_writer");
  GltfAnimation a = small_swim();
  a.textures.resize(a.materials.size());
  a.textures[0].base_color = write_checker(dir.path);
  render::write_exr(dir.path / "normal.exr", render::make_image(8, 8));
  a.textures[0].normal = {.file = dir.path / "normal.exr", .name = "normal.exr"};
  const std::vector<std::string> warnings = write_gltf(dir.path / "fish.glb", a);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("normal.exr"), std::string::npos) << warnings[0];
  const tinygltf::Model m = parse(dir.path / "fish.glb");
  ASSERT_EQ(m.images.size(), 1u);
  EXPECT_EQ(m.images[0].mimeType, "image/png");
  EXPECT_EQ(m.images[0].width, 8);  // decoded by the loader: the bytes are the PNG
  EXPECT_EQ(m.materials[0].pbrMetallicRoughness.baseColorTexture.index, 0);
  EXPECT_EQ(m.materials[0].normalTexture.index, -1);
  EXPECT_TRUE(m.materials[0].extensions.count("KHR_materials_clearcoat"));  // the tuna's wet coat
}

TEST(GltfWriter, BadInputIsAnErrorAndWritesNothing) {
  TempDir dir("gltf_writer");
  GltfAnimation a = small_swim();
  a.times[2] = a.times[1];
  EXPECT_THROW(write_gltf(dir.path / "a.glb", a), std::invalid_argument);
  a = small_swim();
  a.normals.pop_back();
  EXPECT_THROW(write_gltf(dir.path / "a.glb", a), std::invalid_argument);
  a = small_swim();
  a.positions[1].pop_back();
  EXPECT_THROW(write_gltf(dir.path / "a.glb", a), std::invalid_argument);
  EXPECT_THROW(write_gltf(dir.path / "no_such_folder" / "a.glb", small_swim()), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir.path)) << "nothing, not even a temporary, is left";
}

// A model whose textures are embedded (a .glb's buffer views, a .gltf's data
// URIs) hands their bytes to the caller, and they decode to the image written.
TEST(GltfWriter, EmbeddedTexturesLoadBackAndWriteAgain) {
  TempDir dir("gltf_writer");
  GltfAnimation a = small_swim();
  a.textures.resize(a.materials.size());
  a.textures[0].base_color = write_checker(dir.path);
  write_gltf(dir.path / "fish.glb", a);

  // The same model with the image as a data URI instead of a buffer view.
  tinygltf::Model m = parse(dir.path / "fish.glb");
  {
    const std::string png = [&] {
      std::ifstream in(dir.path / "skin.png", std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    }();
    m.images[0].bufferView = -1;
    m.images[0].uri = "data:image/png;base64," + base64(png);
    m.images[0].mimeType.clear();
    tinygltf::TinyGLTF writer;
    ASSERT_TRUE(writer.WriteGltfSceneToFile(&m, (dir.path / "uri.gltf").string(), false, true, true, false));
  }
  for (const char* name : {"fish.glb", "uri.gltf"}) {
    const GltfFish back = load_gltf_fish(dir.path / name);
    const TextureImage& t = back.textures.at(0).base_color;
    ASSERT_TRUE(t.bytes) << name;
    EXPECT_TRUE(t.file.empty());
    EXPECT_EQ(t.mime, "image/png") << name;
    // The same pixels as the file (write_png tonemapped the checker on the way in).
    const render::Image decoded = render::read_image(*t.bytes, t.mime, t.name),
                        file = render::read_image(dir.path / "skin.png");
    ASSERT_EQ(decoded.width, 8);
    EXPECT_GT(file.at(1, 0).x, 0.5f);
    EXPECT_LT(file.at(0, 0).x, 0.01f);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) ASSERT_EQ(decoded.at(x, y), file.at(x, y)) << name;
    // And written again from the bytes.
    GltfAnimation again = a;
    again.textures = back.textures;
    write_gltf(dir.path / "again.glb", again);
    EXPECT_EQ(parse(dir.path / "again.glb").images.size(), 1u);
  }
  EXPECT_THROW(render::read_image(std::vector<unsigned char>{1, 2, 3}, "image/png", "junk"), std::runtime_error);
}

// The Khronos validator (tools/node_modules, fetched by scripts/install-deps).
TEST(GltfWriter, KhronosValidatorFindsNoErrors) {
  const fs::path source = FINRAY_SOURCE_DIR;
  const fs::path modules = source / "tools/node_modules";
  if (!fs::exists(modules / "gltf-validator/package.json") || std::system("node --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "node or tools/node_modules/gltf-validator is not here (scripts/install-deps fetches it)";
  TempDir dir("gltf_writer");
  GltfAnimation a = small_swim();
  a.textures.resize(a.materials.size());
  a.textures[0].base_color = write_checker(dir.path);
  // And a fish built from a photograph, as fish-from-photo writes it (its texture and the rig's extras).
  app::PhotoArgs photo{.photo = {.image = source / "scenes/photo/barramundi_side.jpg"}, .out = (dir.path / "photo.glb").string()};
  photo.photo.options.length = 0.6f;
  for (const char* name : {"fish.glb", "fish.gltf", "photo.glb"}) {
    const fs::path file = dir.path / name, report = dir.path / "report.txt";
    if (file.filename() == "photo.glb") {
      ASSERT_EQ(app::run_fish_from_photo(photo), 0);
    } else {
      write_gltf(file, a);
    }
    const std::string command = "NODE_PATH='" + modules.string() + "' node '" +
                                (source / "tests/fish/validate_gltf.js").string() + "' '" + file.string() + "' > '" +
                                report.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream in(report);
    std::stringstream text;
    text << in.rdbuf();
    std::printf("%s", text.str().c_str());
    EXPECT_EQ(status, 0) << text.str();
    EXPECT_NE(text.str().find(": 0 errors, 0 warnings"), std::string::npos) << text.str();
  }
}

}  // namespace
}  // namespace finray::fish
