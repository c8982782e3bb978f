// The scene's fish from a model file: textures kept per pixel, and a round
// trip through the exporter.
#include "app/shot/scene_fish.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/export/mesh_export.h"
#include "app/scene/scene_file.h"
#include "fish/gltf_writer.h"
#include "fish/species.h"

namespace finray::app {
namespace {

// The barramundi of scenes/models (a textured glTF fish), as a scene's fish.
FishDesc barramundi() {
  FishDesc d;
  d.model = std::string(FINRAY_SOURCE_DIR) + "/scenes/models/BarramundiFish/BarramundiFish.gltf";
  return d;
}

// A glTF fish keeps its base colour and normal textures for the renderer to
// sample per pixel (with their mip pyramids), instead of baking them into
// vertex colours; the normal map is read as data, not as sRGB colour.
TEST(SceneFish, GltfBaseColourTextureIsKeptPerPixel) {
  const FishDesc d = barramundi();
  const SceneFish fish = make_scene_fish(d);
  const swim::Rig& rig = fish.rig;
  bool textured = false;
  for (const Material& m : rig.model.materials)
    if (m.base_color_texture) {
      textured = true;
      EXPECT_EQ(m.base_color_texture->width(), 2048);
      EXPECT_GT(m.base_color_texture->level_count(), 10);
      ASSERT_TRUE(m.normal_texture);
      EXPECT_NEAR(m.normal_texture->sample({0.5f, 0.5f}, 20).z, 1.0f, 0.15f);  // mostly straight out: +z, blue
    }
  EXPECT_TRUE(textured);
  EXPECT_FALSE(rig.model.mesh.uvs.empty());
}

// Load -> export -> load on the real model: the textures, embedded in the
// .glb on the way out, come back as the same images.
TEST(SceneFish, GltfRoundTripKeepsTheTextures) {
  const FishDesc d = barramundi();
  const SceneFish fish = make_scene_fish(d);
  const swim::Rig& rig = fish.rig;
  fish::GltfAnimation a;
  a.mesh = rig.model.mesh;
  a.materials = rig.model.materials;
  a.textures = fish.texture_files;
  a.positions = {a.mesh.positions};
  a.normals = {a.mesh.normals};
  a.times = {0};
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("finray_roundtrip_" + std::to_string(::getpid()) + ".glb");
  EXPECT_TRUE(fish::write_gltf(out, a).empty());
  FishDesc again = d;
  again.model = out;
  const SceneFish loaded = make_scene_fish(again);
  const swim::Rig& back = loaded.rig;
  std::filesystem::remove(out);
  for (const std::string& w : loaded.warnings)  // only that the file's own swim is not what moves it
    EXPECT_TRUE(w.find("animation") != std::string::npos || w.find("morph targets") != std::string::npos) << w;
  ASSERT_EQ(back.model.materials.size(), rig.model.materials.size());
  for (std::size_t m = 0; m < rig.model.materials.size(); ++m) {
    const Material &x = rig.model.materials[m], &y = back.model.materials[m];
    ASSERT_EQ(bool(x.base_color_texture), bool(y.base_color_texture));
    ASSERT_EQ(bool(x.normal_texture), bool(y.normal_texture));
    if (x.base_color_texture) {
      EXPECT_EQ(y.base_color_texture->width(), x.base_color_texture->width());
      EXPECT_EQ(y.base_color_texture->sample({0.3f, 0.6f}, 0), x.base_color_texture->sample({0.3f, 0.6f}, 0));
      EXPECT_TRUE(loaded.texture_files[m].base_color.bytes);  // embedded now
    }
  }
  EXPECT_EQ(back.model.mesh.positions.size(), rig.model.mesh.positions.size());
}

// A body axis the scene does not size gets the control points its gait's
// wave needs (the default shot's wave of one body length needs 9 to be
// carried within 10 %, where five carry 1.86 and seven 1.14); one the scene
// sizes is kept, with the warning that says how many it needs.
TEST(SceneFish, BodyAxisGetsTheControlPointsItsWaveNeedsUnlessGiven) {
  const std::string tuna = std::string(FINRAY_SOURCE_DIR) + "/scenes/tuna_swim.json";
  const SceneFish chosen = make_scene_fish(load_scene(tuna).fish);
  EXPECT_EQ(chosen.rig.spec.control_points, 9);
  EXPECT_FALSE(wave_warning(chosen.rig));

  const Scene given =
      parse_scene(R"({"extends": ")" + tuna + R"(", "fish": {"axis": {"control_points": 5}}})", "x/shot.json");
  EXPECT_FALSE(given.fish.choose_control_points);
  const SceneFish kept = make_scene_fish(given.fish);
  EXPECT_EQ(kept.rig.spec.control_points, 5);
  const std::optional<std::string> warning = wave_warning(kept.rig);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("give fish.axis.control_points 9 or more"), std::string::npos) << *warning;
}

// A model file in centimetres (the procedural tuna written 100 times too
// large): read as glTF's metres it is 100 m long and says how to fix it;
// fish.scale 0.01 or fish.length bring it to size, axis and all.
TEST(SceneFish, AModelInOtherUnitsIsScaledAndOneTooLargeIsWarnedAbout) {
  const fish::FishModel tuna = fish::find_species("tuna")->make({1.0f, 40, 16});
  fish::GltfAnimation a;
  a.mesh = tuna.mesh;
  for (Vec3f& p : a.mesh.positions) p *= 100.0f;
  a.materials = tuna.materials;
  a.positions = {a.mesh.positions};
  a.normals = {a.mesh.normals};
  a.times = {0};
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("finray_centimetres_" + std::to_string(::getpid()) + ".glb");
  ASSERT_TRUE(fish::write_gltf(file, a).empty());
  FishDesc d;
  d.model = file;
  auto warned = [](const SceneFish& f, const std::string& text) {
    for (const std::string& w : f.warnings)
      if (w.find(text) != std::string::npos) return true;
    return false;
  };
  const SceneFish as_metres = make_scene_fish(d);
  EXPECT_NEAR(as_metres.rig.model.length, 100 * tuna.length, 5 * tuna.length);
  EXPECT_TRUE(warned(as_metres, "give fish.scale 0.01"));

  d.scale = 0.01f;
  const SceneFish scaled = make_scene_fish(d);
  EXPECT_NEAR(scaled.rig.model.length, tuna.length, 0.05f * tuna.length);
  EXPECT_NEAR(distance(scaled.rig.model.axis_start, scaled.rig.model.axis_end), scaled.rig.model.length,
              0.05f * tuna.length);
  EXPECT_FALSE(warned(scaled, "long from snout to tail"));

  d.scale = 1, d.length_given = true, d.length = 0.4f;
  const SceneFish sized = make_scene_fish(d);
  EXPECT_NEAR(sized.rig.model.length, 0.4f, 1e-4f);
  std::filesystem::remove(file);
}

// A model in another format than glTF comes in through Assimp: the
// procedural tuna written as OBJ (app/mesh_export) swims again, its parts,
// materials and size kept, its head found at the right end and its pectoral
// fins found; a file Assimp cannot read is an error naming it.
TEST(SceneFish, AnObjModelIsReadThroughAssimpAndRigged) {
  const fish::FishModel tuna = fish::find_species("tuna")->make({});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("finray_obj_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_obj(dir / "tuna.obj", {tuna.mesh}, tuna.materials);
  FishDesc d;
  d.model = dir / "tuna.obj";
  const SceneFish fish = make_scene_fish(d);
  const fish::FishModel& m = fish.rig.model;
  EXPECT_EQ(m.mesh.parts.size(), tuna.mesh.parts.size());
  EXPECT_EQ(triangle_count(m.mesh), triangle_count(tuna.mesh));
  EXPECT_NEAR(m.length, tuna.length, 0.02f * tuna.length);
  ASSERT_TRUE(fish.auto_rig);
  EXPECT_LT(fish.auto_rig->head.x, -0.95f);  // the tuna's head is toward -x
  EXPECT_TRUE(fish.auto_rig->head_found);
  int pectorals = 0;
  for (const fish::FinAxis& f : fish.rig.fin_axes) pectorals += f.kind == fish::FinKind::pectoral;
  EXPECT_EQ(pectorals, 2);
  const Material& body = m.materials[m.mesh.parts[0].material];
  EXPECT_GT(body.base_color.z, 0.01f);

  // An FBX holds its unit: Blender's FBX of a 1 m spindle (centimetres, 100
  // units long) is 1 m long.
  FishDesc fbx;
  fbx.model = std::string(FINRAY_SOURCE_DIR) + "/tests/fuzz/models/spindle.fbx";
  EXPECT_NEAR(make_scene_fish(fbx).rig.model.length, 1.0f, 1e-3f);

  std::ofstream(dir / "junk.fbx") << "not a model at all";
  d.model = dir / "junk.fbx";
  try {
    make_scene_fish(d);
    ADD_FAILURE() << "junk.fbx was read";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.fbx"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// A rig that cannot be made of what the fish section asks (a fin region
// that selects no vertex) is an error at the section, with the file, line
// and column every other scene error has.
TEST(SceneFish, ARigThatCannotBeMadeIsAnErrorAtItsSection) {
  const Scene scene = parse_scene(R"({
  "fish": {
    "species": "tuna",
    "fins": { "regions": [{ "name": "nowhere", "kind": "pectoral", "box": { "min": [5, 5, 5], "max": [6, 6, 6] } }] }
  }
})",
                                  "x/shot.json");
  try {
    make_scene_fish(scene.fish);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("x/shot.json:2:3: error: fin \"nowhere\" selects 0 vertices", 0), 0u)
        << e.what();
  }
}

// The photo fish's keys reach its options: a drop shadow said to be there,
// the pectorals left out; none said, the defaults.
TEST(SceneFish, PhotoKeysReachTheOptions) {
  const std::string image = std::string(FINRAY_SOURCE_DIR) + "/scenes/photo/barramundi_side.jpg";
  const Scene said = parse_scene(R"({"fish": {"photo": {"image": ")" + image +
                                     R"(", "length": 0.4, "drop_shadow": true, "pectorals": false, "flukes": true}}})",
                                 "x/shot.json");
  ASSERT_TRUE(said.fish.photo);
  EXPECT_TRUE(said.fish.photo->options.drop_shadow);
  EXPECT_FALSE(said.fish.photo->options.add_pectorals);
  EXPECT_TRUE(said.fish.photo->options.flukes);
  const Scene plain =
      parse_scene(R"({"fish": {"photo": {"image": ")" + image + R"(", "length": 0.4}}})", "x/shot.json");
  ASSERT_TRUE(plain.fish.photo);
  EXPECT_FALSE(plain.fish.photo->options.drop_shadow);
  EXPECT_TRUE(plain.fish.photo->options.add_pectorals);
  EXPECT_FALSE(plain.fish.photo->options.flukes);
}

}  // namespace
}  // namespace finray::app
