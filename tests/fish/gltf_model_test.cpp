#include "fish/gltf_model.h"
#include "temp_dir.h"

#include "fish/base64.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace finray::fish {
namespace {

namespace fs = std::filesystem;

using test_support::TempDir;

// A spindle along the file's z axis, wide near z = -0.3 (its "head") and
// narrow near z = +0.3 (its "tail"), as one indexed primitive with an
// embedded buffer and no normals; the node moves it by (1, 2, 3).
fs::path write_spindle(const fs::path& dir) {
  std::vector<float> pos;
  std::vector<std::uint32_t> idx;
  const int rings = 20, around = 12;
  for (int i = 0; i <= rings; ++i) {
    const float s = float(i) / rings, z = -0.5f + s;
    const float r = 0.02f + 0.12f * std::sin(3.14159f * s) * (1.2f - s);  // fat front, thin back
    for (int j = 0; j < around; ++j) {
      const float a = 2 * 3.14159f * float(j) / around;
      pos.insert(pos.end(), {0.6f * r * std::cos(a), r * std::sin(a), z});
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const std::uint32_t a = std::uint32_t(i * around + j), b = std::uint32_t(i * around + (j + 1) % around);
      idx.insert(idx.end(), {a, b, b + around, a, b + around, a + around});
    }
  std::string bin(pos.size() * 4 + idx.size() * 4, '\0');
  std::memcpy(bin.data(), pos.data(), pos.size() * 4);
  std::memcpy(bin.data() + pos.size() * 4, idx.data(), idx.size() * 4);
  const std::size_t n = pos.size() / 3;
  const std::string json =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
    "nodes":[{"name":"spindle","mesh":0,"translation":[1,2,3]}],
    "meshes":[{"name":"body","primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],
    "materials":[{"name":"grey","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.4,0.3,0.8],"metallicFactor":0,"roughnessFactor":0.7},
                 "alphaMode":"MASK","alphaCutoff":0.3,"emissiveFactor":[0.1,0.2,0.3]}],
    "buffers":[{"byteLength":)" +
      std::to_string(bin.size()) + R"(,"uri":"data:application/octet-stream;base64,)" + base64(bin) + R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" +
      std::to_string(pos.size() * 4) + R"(},
                   {"buffer":0,"byteOffset":)" +
      std::to_string(pos.size() * 4) + R"(,"byteLength":)" + std::to_string(idx.size() * 4) + R"(}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":)" +
      std::to_string(n) +
      R"(,"type":"VEC3","min":[-1,-1,-1],"max":[1,1,1]},
                 {"bufferView":1,"componentType":5125,"count":)" +
      std::to_string(idx.size()) + R"(,"type":"SCALAR"}]})";
  const fs::path file = dir / "spindle.gltf";
  std::ofstream(file) << json;
  return file;
}

TEST(Gltf, LoadsAndRigsASpindle) {
  TempDir dir("gltf");
  const GltfFish f = load_gltf_fish(write_spindle(dir.path));
  const Mesh& m = f.model.mesh;
  EXPECT_EQ(m.positions.size(), 21u * 12u);
  EXPECT_EQ(triangle_count(m), 20u * 12u * 2u);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].name, "body");
  ASSERT_EQ(f.model.materials.size(), 1u);
  EXPECT_FLOAT_EQ(f.model.materials[0].base_color.y, 0.4f);
  EXPECT_FLOAT_EQ(f.model.materials[0].roughness, 0.7f);
  EXPECT_EQ(f.model.materials[0].alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(f.model.materials[0].alpha, 0.8f);
  EXPECT_FLOAT_EQ(f.model.materials[0].alpha_cutoff, 0.3f);
  EXPECT_FLOAT_EQ(f.model.materials[0].emission.z, 0.3f);
  EXPECT_NEAR(f.model.length, 1.0f, 1e-4f);
  for (const Vec3f& n : m.normals) EXPECT_NEAR(length(n), 1.0f, 1e-4f);  // computed
  // Fish space: centred (the node's translation is gone), along x, the wide end (head) toward -x.
  const Bounds3f b = compute_bounds(m.positions);
  EXPECT_NEAR(b.lo.x, -0.5f, 1e-4f);
  EXPECT_NEAR(b.hi.x, 0.5f, 1e-4f);
  float front = 0, back = 0;
  for (const Vec3f& p : m.positions) (p.x < 0 ? front : back) = std::max(p.x < 0 ? front : back, std::abs(p.z));
  EXPECT_GT(front, back);
  EXPECT_LT(f.model.axis_start.x, b.lo.x);
  EXPECT_NEAR(f.model.axis_end.x, b.hi.x, 1e-4f);
  // The head can also be given: the narrow end, this time.
  const GltfFish g = load_gltf_fish(dir.path / "spindle.gltf", {.head = Vec3f{0, 0, 1}});
  float gfront = 0;
  for (const Vec3f& p : g.model.mesh.positions)
    if (p.x < 0) gfront = std::max(gfront, std::abs(p.z));
  EXPECT_LT(gfront, front);
  // The auto rig's report, in the file's coordinates: the head toward -z (found), up +y, 1 long.
  EXPECT_NEAR(f.auto_rig.head.z, -1, 1e-4f);
  EXPECT_TRUE(f.auto_rig.head_found);
  EXPECT_NEAR(f.auto_rig.up.y, 1, 1e-4f);
  EXPECT_NEAR(f.auto_rig.extent.x, 1, 1e-4f);
  EXPECT_GT(f.auto_rig.extent.y, 0.1f);
  EXPECT_NEAR(g.auto_rig.head.z, 1, 1e-4f);
  EXPECT_FALSE(g.auto_rig.head_found);
}

std::string error_of(const fs::path& file, const GltfOptions& o = {}) {
  try {
    load_gltf_fish(file, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Gltf, BadFilesAreClearErrors) {
  TempDir dir("gltf");
  EXPECT_NE(error_of(dir.path / "none.gltf").find("cannot open"), std::string::npos);
  std::ofstream(dir.path / "junk.gltf") << "{ this is not json";
  EXPECT_NE(error_of(dir.path / "junk.gltf").find("not a readable glTF"), std::string::npos);
  std::ofstream(dir.path / "draco.gltf")
      << R"({"asset":{"version":"2.0"},"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"]})";
  const std::string draco = error_of(dir.path / "draco.gltf");
  EXPECT_NE(draco.find("Draco"), std::string::npos) << draco;
  std::ofstream(dir.path / "empty.gltf") << R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[]}]})";
  EXPECT_NE(error_of(dir.path / "empty.gltf").find("no triangles"), std::string::npos);
  EXPECT_NE(error_of(write_spindle(dir.path), {.mesh = "fin"}).find("no mesh or node named \"fin\""),
            std::string::npos);
  for (const char* f : {"none.gltf", "junk.gltf", "draco.gltf"})
    EXPECT_EQ(error_of(dir.path / f).rfind((dir.path / f).string(), 0), 0u) << "the message starts with the file";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The spindle with one piece of its JSON replaced.
fs::path spindle_with(const fs::path& dir, const std::string& name, const std::string& from, const std::string& to) {
  std::string json = slurp(write_spindle(dir));
  const std::size_t at = json.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  json.replace(at, from.size(), to);
  const fs::path file = dir / name;
  std::ofstream(file) << json;
  return file;
}

// Files from older exporters: a specular-glossiness material (required, as
// they often mark it) is read as metallic-roughness, with a warning.
TEST(Gltf, OlderExportersAreTolerated) {
  TempDir dir("gltf");
  const fs::path file = spindle_with(
      dir.path, "specgloss.gltf", R"("materials":[{"name":"grey",)",
      R"("extensionsUsed":["KHR_materials_pbrSpecularGlossiness"],"extensionsRequired":["KHR_materials_pbrSpecularGlossiness"],
         "materials":[{"name":"grey","extensions":{"KHR_materials_pbrSpecularGlossiness":
           {"diffuseFactor":[0.2,0.4,0.6,1.0],"glossinessFactor":0.75}},)");
  const GltfFish f = load_gltf_fish(file);
  const Material& m = f.model.materials.at(0);
  EXPECT_FLOAT_EQ(m.base_color.x, 0.2f);
  EXPECT_FLOAT_EQ(m.base_color.z, 0.6f);
  EXPECT_FLOAT_EQ(m.roughness, 0.25f);
  EXPECT_FLOAT_EQ(m.metallic, 0);
  bool said = false;
  for (const std::string& w : f.warnings) said = said || w.find("specular-glossiness") != std::string::npos;
  EXPECT_TRUE(said);
}

// Broken files from the wild: each a clear error naming the file and what is
// wrong with it, never a crash or a wrong mesh.
TEST(Gltf, MalformedFilesAreErrorsNotCrashes) {
  TempDir dir("gltf");
  const std::pair<fs::path, std::string> cases[] = {
      {spindle_with(dir.path, "accessor.gltf", R"("POSITION":0)", R"("POSITION":7)"), "no accessor 7"},
      {spindle_with(dir.path, "view.gltf", R"({"bufferView":0,)", R"({"bufferView":9,)"), "has no buffer view"},
      // Fewer positions than the indices refer to.
      {spindle_with(dir.path, "range.gltf", R"("componentType":5126,"count":252)",
                    R"("componentType":5126,"count":200)"),
       "out of range"},
      // More positions than the buffer holds.
      {spindle_with(dir.path, "past.gltf", R"("componentType":5126,"count":252)",
                    R"("componentType":5126,"count":999)"),
       "runs past the end"},
      {spindle_with(dir.path, "node.gltf", R"("scenes":[{"nodes":[0]}])", R"("scenes":[{"nodes":[4]}])"), "no node 4"},
      {spindle_with(dir.path, "type.gltf", R"("componentType":5125)", R"("componentType":5126)"), "indices"},
  };
  for (const auto& [file, message] : cases) {
    const std::string e = error_of(file);
    EXPECT_NE(e.find(message), std::string::npos) << file << ": " << e;
    EXPECT_EQ(e.rfind(file.string(), 0), 0u) << "the message starts with the file: " << e;
  }
}

// A .glb cut short anywhere, or with its bytes flipped, is an error or a
// readable file, never a crash.
TEST(Gltf, TruncatedAndCorruptedGlbNeverCrash) {
  TempDir dir("gltf");
  // A .glb: the spindle's JSON and its buffer in the binary container.
  const GltfFish spindle = load_gltf_fish(write_spindle(dir.path));
  std::string json = slurp(write_spindle(dir.path));
  // Re-pack the spindle as .glb by hand: header, JSON chunk (padded with spaces).
  while (json.size() % 4) json += ' ';
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb =
      "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + json.size())) + u32(std::uint32_t(json.size())) + "JSON" + json;
  std::ofstream(dir.path / "whole.glb", std::ios::binary) << glb;
  EXPECT_EQ(load_gltf_fish(dir.path / "whole.glb").model.mesh.positions.size(), spindle.model.mesh.positions.size());
  int errors = 0;
  for (std::size_t cut = 0; cut < glb.size(); cut += std::max<std::size_t>(1, glb.size() / 97)) {
    std::ofstream(dir.path / "cut.glb", std::ios::binary) << glb.substr(0, cut);
    errors += !error_of(dir.path / "cut.glb").empty();
  }
  EXPECT_GT(errors, 90);
  for (std::size_t at : {4u, 9u, 13u, 17u, 30u}) {  // the version, the lengths, the chunk type, the JSON
    std::string bad = glb;
    bad[at] = char(bad[at] ^ 0x5a);
    std::ofstream(dir.path / "flip.glb", std::ios::binary) << bad;
    EXPECT_NO_FATAL_FAILURE(error_of(dir.path / "flip.glb"));
  }
  EXPECT_NE(error_of(dir.path / "cut.glb").find("cut.glb"), std::string::npos);
}

// JSON nested 100,000 levels deep, in a .gltf or a .glb's JSON chunk, is an
// error naming the file (the parser would overflow the stack); brackets in a
// string do not count.
TEST(Gltf, DeeplyNestedJsonIsAnErrorNotACrash) {
  TempDir dir("gltf");
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string json = R"({"asset":{"version":"2.0"},"extras":)" + deep + "}";
  std::ofstream(dir.path / "deep.gltf", std::ios::binary) << json;
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::ofstream(dir.path / "deep.glb", std::ios::binary)
      << "glTF" + u32(2) + u32(std::uint32_t(20 + json.size())) + u32(std::uint32_t(json.size())) + "JSON" + json;
  for (const char* name : {"deep.gltf", "deep.glb"}) {
    const std::string e = error_of(dir.path / name);
    EXPECT_EQ(e.rfind((dir.path / name).string(), 0), 0u) << e;
    EXPECT_NE(e.find("more than 256 levels deep"), std::string::npos) << e;
  }
  std::ofstream(dir.path / "string.gltf", std::ios::binary)
      << R"({"asset":{"version":"2.0","generator":")" + std::string(1000, '[') + "\"}}";
  EXPECT_EQ(error_of(dir.path / "string.gltf").find("levels deep"), std::string::npos);
}

// The real model from outside the project (scenes/models/BarramundiFish, CC0).
TEST(Gltf, BarramundiFish) {
  const fs::path file = fs::path(FINRAY_SOURCE_DIR) / "scenes/models/BarramundiFish/BarramundiFish.gltf";
  const GltfFish f = load_gltf_fish(file);
  EXPECT_EQ(f.model.mesh.positions.size(), 2188u);
  EXPECT_EQ(triangle_count(f.model.mesh), 3864u);
  EXPECT_NEAR(f.model.length, 0.64f, 0.02f);
  ASSERT_EQ(f.textures.size(), 1u);
  EXPECT_EQ(f.textures[0].base_color.file.filename(), "BarramundiFish_baseColor.jpg");
  EXPECT_EQ(f.textures[0].normal.file.filename(), "BarramundiFish_normal.png");
  EXPECT_EQ(f.model.mesh.uvs.size(), 2188u);
  // The head is toward -x: the snout end is the wider 15-30 % band.
  auto band_width = [&](float from, float to) {
    float w = 0;
    for (const Vec3f& p : f.model.mesh.positions)
      if (p.x / f.model.length > from && p.x / f.model.length < to) w = std::max(w, std::abs(p.z));
    return w;
  };
  EXPECT_GT(band_width(-0.35f, -0.2f), band_width(0.2f, 0.35f));
}

}  // namespace
}  // namespace finray::fish
