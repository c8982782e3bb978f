#include "app/scene_error.h"
#include "app/scene/scene_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/scene/json_reader.h"
#include "deform/body_wave.h"

namespace finray::app {
namespace {

TEST(SceneFile, DefaultSceneLoads) {
  const Scene s = load_scene(std::string(FINRAY_SOURCE_DIR) + "/scenes/tuna_swim.json");
  EXPECT_EQ(s.frame_count, 48);
  EXPECT_EQ(s.frame_rate, 24);
  EXPECT_EQ(s.fish.rig.control_points, 5);  // where the choice starts (SceneFish.BodyAxis...)
  EXPECT_TRUE(s.fish.choose_control_points);
  EXPECT_EQ(s.fish.rig.degree, 3);
  EXPECT_EQ(s.lights.suns.size(), 1u);
  EXPECT_EQ(s.output_dir.lexically_normal().filename(), "tuna_swim");
}

TEST(SceneFile, EmptyObjectTakesEveryDefault) {
  const Scene s = parse_scene("{}", "x/shot.json");
  EXPECT_EQ(s.fish.species, "tuna");
  EXPECT_TRUE(s.lights.suns.empty());
  EXPECT_EQ(s.output_dir, std::filesystem::path("x/out/shot"));
}

// Paths in a scene file are resolved against its folder and normalised:
// what a user reads back is "out/shot", not "scenes/../out/shot".
TEST(SceneFile, PathsAreResolvedAndNormalised) {
  const Scene s = parse_scene(R"({"output": {"dir": "../out/./shot"}})", "x/scenes/shot.json");
  EXPECT_EQ(s.output_dir, std::filesystem::path("x/out/shot"));
}

TEST(SceneFile, UnknownKeyNamesFileLineColumnAndSuggests) {
  const std::string text = "{\n  \"fish\": {\n    \"gait\": {\n      \"tail_amplitde\": 0.1\n    }\n  }\n}\n";
  EXPECT_EQ(error_of(text),
            "scenes/shot.json:4:7: error: unknown key \"tail_amplitde\" (did you mean \"tail_amplitude\"?)");
  EXPECT_EQ(error_of("{\"zzz\": 1}"), "scenes/shot.json:1:2: error: unknown key \"zzz\"");
}

// Every enum is read through its one table of names: a near miss is suggested,
// and each name reads back as its value.
TEST(SceneFile, MisspelledChoiceSuggestsTheNearestName) {
  EXPECT_EQ(error_of("{\"fish\": {\"gait\": {\"mode\": \"thuniform\"}}}"),
            "scenes/shot.json:1:20: error: \"mode\" must be one of \"anguilliform\", \"subcarangiform\", "
            "\"carangiform\", \"thunniform\", \"ostraciiform\", \"balistiform\", \"labriform\", \"dorsoventral\", "
            "not \"thuniform\" (did you mean \"thunniform\"?)");
  EXPECT_EQ(error_of("{\"output\": {\"format\": \"jpeg\"}}"),
            "scenes/shot.json:1:13: error: \"format\" must be one of \"png\", \"exr\", \"both\", not \"jpeg\"");
  for (const Named<swim::LengthPreservation>& n : kLengthPreservations) {
    const Scene s =
        parse_scene(std::string("{\"fish\": {\"axis\": {\"preserve_length\": \"") + n.name + "\"}}}", "x.json");
    EXPECT_EQ(s.fish.rig.preserve_length, n.value) << n.name;
    EXPECT_STREQ(name_in(kLengthPreservations, n.value), n.name);
  }
  EXPECT_EQ(parse_scene("{\"fish\": {\"fins\": {\"find\": \"auto\"}}}", "x.json").fish.fin_source,
            FinSource::automatic);
}

TEST(SceneFile, WrongTypesAndRangesNameTheKey) {
  EXPECT_EQ(error_of("{\"image\": {\"width\": \"wide\"}}"),
            "scenes/shot.json:1:12: error: \"width\" must be a whole number, not \"wide\"");
  EXPECT_EQ(error_of("{\"image\": {\"spp\": 0}}"),
            "scenes/shot.json:1:12: error: \"spp\" = 0 is out of range [1, 1048576]");
  EXPECT_NE(error_of("{\"camera\": {\"fov\": [1]}}").find("\"fov\" must be a number"), std::string::npos);
  EXPECT_NE(error_of("{\"camera\": {\"position\": [1, 2]}}").find("array of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("{\"output\": {\"format\": \"jpg\"}}").find("must be one of \"png\", \"exr\", \"both\""),
            std::string::npos);
  EXPECT_NE(error_of("{\"fish\": {\"axis\": {\"control_points\": 3}}}").find("at least 4 control points"),
            std::string::npos);
  EXPECT_NE(error_of("{\"frames\": 3}").find("1:2: error: \"frames\" must be an object"), std::string::npos);
  // One sample a pixel holds no estimate of its noise, which the denoiser needs.
  EXPECT_EQ(error_of("{\"image\": {\"spp\": 1, \"denoise\": true}}"),
            std::string("scenes/shot.json:1:22: error: ") + kDenoiseNeedsSamples);
  EXPECT_EQ(error_of("{\"image\": {\"spp\": 2, \"denoise\": true}}"), "");
}

TEST(SceneFile, ScaleIsForAModelAndNotBesideALength) {
  EXPECT_NE(error_of(R"({"fish": {"scale": 0.01}})").find("\"scale\" is for a model file"), std::string::npos);
  const std::string model = std::string(FINRAY_SOURCE_DIR) + "/tests/golden/denoise_input.exr";  // any file
  EXPECT_NE(error_of(R"({"fish": {"model": ")" + model + R"(", "scale": 0.01, "length": 1}})").find("not both"),
            std::string::npos);
}

TEST(SceneFile, SpeciesAreNamedOrListed) {
  for (const char* name : {"tuna", "squirrelfish", "eel", "horse_mackerel", "boxfish", "filefish", "porcupinefish",
                           "flounder", "dolphin", "fin_box"})
    EXPECT_EQ(parse_scene(std::string("{\"fish\": {\"species\": \"") + name + "\"}}", "scenes/shot.json").fish.species,
              name);
  const std::string e = error_of("{\"fish\": {\"species\": \"kraken\"}}");
  EXPECT_EQ(
      e.rfind("scenes/shot.json:1:11: error: no procedural species \"kraken\" (there are tuna, squirrelfish, eel", 0),
      0u)
      << e;
}

TEST(SceneFile, MalformedJsonGivesLineAndColumn) {
  const std::string e = error_of("{\n  \"frames\": { \"count\": 4,, }\n}");
  EXPECT_EQ(e.rfind("scenes/shot.json:2:", 0), 0u) << e;
  EXPECT_NE(e.find("syntax error"), std::string::npos) << e;
}

TEST(SceneFile, NumberTooLargeIsAnErrorAtItsPlace) {
  EXPECT_EQ(error_of("{\n  \"seed\": 1e999\n}"), "scenes/shot.json:2:11: error: number overflow parsing '1e999'");
}

// A file nested 100,000 levels deep (as a fuzzer or a broken generator
// writes) is an error at the level that is too deep, not a stack overflow.
TEST(SceneFile, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(error_of(deep),
            "scenes/shot.json:1:257: error: arrays and objects nested more than 256 levels deep: "
            "this is not a scene file");
  EXPECT_EQ(error_of("{\"fish\": " + deep + "}"),
            "scenes/shot.json:1:265: error: arrays and objects nested more than 256 levels deep: this is not a scene "
            "file");
  // Brackets inside strings and comments do not count.
  EXPECT_EQ(error_of("{\"zzz\": \"" + std::string(1000, '[') + "\" /* " + std::string(1000, '{') + " */}"),
            "scenes/shot.json:1:2: error: unknown key \"zzz\"");
}

TEST(SceneFile, NulByteIsAnError) {
  EXPECT_EQ(error_of(std::string("{\n  // x\0y\n}", 12)),
            "scenes/shot.json:2:7: error: a NUL byte: this is not a text file");
}

// JSON syntax errors say what is most likely missing, and where.
TEST(SceneFile, SyntaxErrorsSayWhatIsLikelyMissing) {
  auto error_of = [](const std::string& text) {
    try {
      parse_scene(text, "x/shot.json");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{\n  \"frames\": { \"count\": 2 },\n  \"image\": { \"width\": 64 }\n  \"seed\": 3\n}\n")
                .find("x/shot.json:4:8: error: syntax error while parsing object - unexpected string literal; expected "
                      "'}': missing a comma after line 3?"),
            std::string::npos);
  EXPECT_NE(error_of("{\n  \"camera\": { \"position\": [1, 2\n 3] }\n}").find("missing a comma after line 2?"),
            std::string::npos);
  EXPECT_NE(error_of("{\n  \"frames\": { \"count\": 2, },\n  \"seed\": 3\n}")
                .find("a comma after the last member (line 2), which JSON does not take?"),
            std::string::npos);
  EXPECT_NE(error_of("{ \"a\": [1, 2, ] }").find("a comma after the last element (line 1)"), std::string::npos);
  // Neither: no guess (nor a read past a text that ended).
  EXPECT_EQ(error_of("{ \"a\": }").find("comma"), std::string::npos);
  EXPECT_EQ(error_of("{ \"a\": [1, 2").find("comma"), std::string::npos);
}

TEST(SceneFile, CommentsAreAllowed) {
  EXPECT_NO_THROW(parse_scene("// shot\n{ /* size */ \"image\": {\"width\": 8} // w\n}", "c.json"));
}

// A missing scene file is named, with the nearest scene file beside it
// when the name looks mistyped.
TEST(SceneFile, MissingFileIsNamedWithTheNearestBesideIt) {
  auto error_of = [](const std::filesystem::path& p) {
    try {
      load_scene(p);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("no/such/scene.json"), "no/such/scene.json: error: no such file");
  const std::filesystem::path scenes = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes";
  EXPECT_EQ(error_of(scenes / "tuna_swimm.json"), (scenes / "tuna_swimm.json").string() +
                                                      ": error: no such file (did you mean " +
                                                      (scenes / "tuna_swim.json").string() + "?)");
}

TEST(SceneFile, ExtendsMergesAndKeepsEachValuesFile) {
  const auto dir = std::filesystem::temp_directory_path() / "finray_extends_test";
  std::filesystem::create_directories(dir / "sets");
  std::ofstream(dir / "sets" / "base.json") << "{\n  \"image\": { \"width\": 100, \"height\": 50 },\n"
                                               "  \"output\": { \"dir\": \"renders\" },\n  \"seed\": 7\n}\n";
  std::ofstream(dir / "shot.json") << "{ \"extends\": \"sets/base.json\", \"image\": { \"width\": 20 } }";
  const Scene s = load_scene(dir / "shot.json");
  EXPECT_EQ(s.settings.width, 20);   // the shot's own value
  EXPECT_EQ(s.settings.height, 50);  // merged from the base
  EXPECT_EQ(s.settings.seed, 7u);
  EXPECT_EQ(s.output_dir, dir / "sets" / "renders");  // relative to the file that says it

  // An error in the base names the base, at its own line.
  std::ofstream(dir / "sets" / "base.json") << "{\n  \"image\": { \"widht\": 100 }\n}\n";
  try {
    load_scene(dir / "shot.json");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "sets" / "base.json").string() + ":2:14: error: unknown key \"widht\" (did you mean \"width\"?)");
  }
  // A cycle is an error, not a hang.
  std::ofstream(dir / "sets" / "base.json") << "{ \"extends\": \"../shot.json\" }";
  EXPECT_THROW(load_scene(dir / "shot.json"), SceneError);
  std::filesystem::remove_all(dir);
}

TEST(SceneFile, GaitModeSetsDefaultsThatNearerKeysChange) {
  const auto dir = std::filesystem::temp_directory_path() / "finray_mode_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "base.json")
      << R"({ "fish": { "gait": { "tail_amplitude": 0.3, "frequency": 9, "envelope": [1, 0, 0] } } })";
  std::ofstream(dir / "eel.json")
      << R"({ "extends": "base.json", "fish": { "gait": { "mode": "anguilliform", "speed": 2 } } })";
  std::ofstream(dir / "eel2.json") << R"({ "extends": "eel.json", "fish": { "gait": { "tail_amplitude": 0.05 } } })";
  const Scene eel = load_scene(dir / "eel.json");
  const swim::GaitPreset g = swim::gait_preset(swim::SwimMode::anguilliform);
  EXPECT_EQ(eel.fish.rig.swim.gait.wave.tail_amplitude,
            g.wave.tail_amplitude);  // the base's 0.3 is superseded by the mode
  EXPECT_EQ(eel.fish.rig.swim.gait.wave.shape, deform::EnvelopeShape::exponential);
  EXPECT_NEAR(eel.fish.rig.swim.gait.wave.frequency, swim::frequency_for_speed(g, 2),
              1e-12);  // speed beats the base's frequency
  const Scene eel2 = load_scene(dir / "eel2.json");
  EXPECT_EQ(eel2.fish.rig.swim.gait.wave.tail_amplitude, 0.05);  // a nearer file changes the mode's value
  EXPECT_NE(error_of(R"({ "fish": { "gait": { "speed": 1, "frequency": 2 } } })").find("not both"), std::string::npos);
  EXPECT_NE(error_of(R"({ "fish": { "gait": { "mode": "eel" } } })").find("must be one of"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(JsonReader, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  EXPECT_EQ(edit_distance("fvo", "fov"), 1u);  // a swap of neighbours is one edit
  EXPECT_EQ(edit_distance("widht", "width"), 1u);
}

// Gait changes, paths and fin regions: what they mean, and their errors at the place they are.
TEST(SceneFile, GaitChangesPathsAndFinRegions) {
  const Scene s = parse_scene(R"({"fish": {"gait": {"mode": "carangiform", "speed": 1,
      "changes": [{"time": 1, "speed": 3}, {"time": 2, "mode": "anguilliform", "blend": 1}]},
      "path": {"points": [[0, 0, 0], [-1, 0, 0.5], [-2, 0, 0]]},
      "fins": {"find": "regions", "regions": [{"name": "l", "part": "pectoral_fin_left", "side": "left",
                                               "box": {"min": [-1, -1, 0], "max": [1, 1, 1]}}]}}})",
                              "scenes/shot.json");
  ASSERT_EQ(s.fish.rig.swim.changes.size(), 2u);
  EXPECT_EQ(s.fish.rig.swim.changes[0].speed, 3);
  EXPECT_EQ(s.fish.rig.swim.changes[1].speed, 3);  // kept from the change before
  EXPECT_EQ(s.fish.rig.swim.changes[1].gait.wave.shape, deform::EnvelopeShape::exponential);
  EXPECT_NEAR(s.fish.rig.swim.changes[0].frequency, swim::frequency_for_speed(s.fish.rig.swim.gait, 3), 1e-12);
  EXPECT_TRUE(s.fish.rig.swim.travel);  // a path is travelled
  EXPECT_EQ(s.fish.rig.path.size(), 3u);
  ASSERT_EQ(s.fish.fin_regions.size(), 1u);
  EXPECT_EQ(s.fish.fin_regions[0].side, 1.0f);
  EXPECT_TRUE(s.fish.fin_regions[0].box.has_value());

  EXPECT_NE(
      error_of(
          R"({"fish": {"gait": {"speed": 1, "changes": [{"time": 1, "speed": 2, "blend": 2}, {"time": 2, "speed": 1}]}}})")
          .find("1:82: error: this change starts before the one before it has finished blending"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"fish": {"gait": {"frequency": 1, "changes": [{"time": 1, "speed": 2}]}}})")
                .find("gait changes need the gait's \"speed\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"fish": {"gait": {"speed": 1}, "heading": 30, "path": {"points": [[0,0,0],[1,0,0]]}}})")
                .find("a fish on a path starts at its first point: drop \"heading\""),
            std::string::npos);
  EXPECT_NE(
      error_of(R"({"fish": {"gait": {"speed": 1}, "path": {"points": [[0,0,0],[0,0,0]]}}})").find("are the same point"),
      std::string::npos);
  EXPECT_NE(error_of(R"({"fish": {"fins": {"regions": [{"name": "x"}]}}})").find("a fin region needs a selector"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"fish": {"fins": {"regions": [{"name": "x", "vertices": [1, -2]}]}}})")
                .find("\"vertices\" must hold vertex indices, not -2"),
            std::string::npos);
}

TEST(SceneFile, CameraWaterLightsAndOutputKeys) {
  const Scene s = parse_scene(R"({
    "image": { "filter": "box", "light_sampling": "lights", "clamp_indirect": 2 },
    "output": { "format": "both", "png_bits": 16 },
    "camera": { "position": [0, 0, 3], "aperture_radius": 0.02, "focus_distance": 2.5, "shutter": 0.5 },
    "water": { "preset": "coastal_1", "scattering": [0.1, 0.2, 0.3], "surface": 1.5 },
    "sun": { "caustics": { "wave_height": 0.03 } },
    "floor": { "height": -1, "kind": "rock", "resolution": 16 }
  })",
                              "x/shot.json");
  EXPECT_EQ(s.settings.filter, render::PixelFilter::box);
  EXPECT_EQ(s.settings.light_sampling, render::LightSampling::lights_only);
  EXPECT_EQ(s.settings.clamp_indirect, 2.0f);
  EXPECT_EQ(s.png_bits, 16);
  EXPECT_EQ(s.camera.aperture_radius, 0.02f);
  EXPECT_EQ(s.shutter, 0.5f);
  ASSERT_TRUE(s.water);
  EXPECT_EQ(s.water->absorption, water_preset("coastal_1")->absorption);
  EXPECT_EQ(s.water->scattering, (Vec3f{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(s.water->region.hi.y, 1.5f);
  ASSERT_TRUE(s.lights.suns[0].caustics);
  EXPECT_EQ(s.lights.suns[0].caustics->surface_height, 1.5f);  // the water's surface
  EXPECT_EQ(s.lights.suns[0].caustics->wave_height, 0.03f);
  ASSERT_TRUE(s.floor);
  EXPECT_EQ(s.floor->kind, FloorKind::rock);
  const Scene ortho = parse_scene(R"({"camera": {"projection": "orthographic", "height": 2}})", "x/o.json");
  EXPECT_EQ(ortho.camera.projection, render::Projection::orthographic);
  EXPECT_EQ(ortho.camera.ortho_height, 2.0f);
}

TEST(SceneFile, BadWaterCameraAndEnvironmentAreNamed) {
  EXPECT_NE(error_of(R"({"water": {"preset": "murky"}})").find("preset"), std::string::npos);
  EXPECT_NE(error_of(R"({"water": {"absorption": [0.1, -1, 0]}})").find("must not be negative"), std::string::npos);
  EXPECT_NE(error_of(R"({"water": {"surface": 1, "box": {"min": [0,0,0], "max": [1,1,1]}}})").find("not both"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"water": {"box": {"min": [0,0,0], "max": [1,0,1]}}})").find("above its"), std::string::npos);
  EXPECT_NE(error_of(R"({"camera": {"projection": "orthographic", "fov": 30}})").find("orthographic camera has no"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"output": {"png_bits": 12}})").find("8 or 16"), std::string::npos);
  const std::string missing = error_of(R"({"environment": {"map": "nowhere.exr"}})");
  EXPECT_NE(missing.find("shot.json:1:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.exr"), std::string::npos) << missing;
  EXPECT_NE(error_of(R"({"environment": {}})").find("needs a \"map\""), std::string::npos);
}

}  // namespace
}  // namespace finray::app
