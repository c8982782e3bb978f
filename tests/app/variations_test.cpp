// A dataset's variations: every shot drawn within its ranges, from the seed
// and its number alone, and the section's mistakes told where they are.
#include <gtest/gtest.h>

#include <set>

#include "app/scene/scene_file.h"
#include "app/scene/variations.h"

namespace finray::app {
namespace {

const std::string kBase = R"({ "extends": ")" FINRAY_SOURCE_DIR R"(/scenes/schools/cruise.json",
  "variations": { "count": 5, "seed": 9,
    "fish": ["tuna", "horse_mackerel", { "species": "eel", "length": 0.5 }],
    "length": [0.2, 0.4], "gait": ["carangiform", "thunniform"], "speed": [0.5, 2],
    "school_size": [1, 30], "colour_spread": [0, 0.2], "water": ["jerlov_I", "coastal_9", "none"],
    "turbidity": [0.5, 2], "sun_elevation": [30, 80], "sun_azimuth": [-90, 90],
    "camera_distance": [1, 4], "camera_elevation": [-20, 20], "camera_azimuth": [-45, 45],
    "floor": ["sand", "rock", "none"] } })";

bool within(const nlohmann::json& v, double lo, double hi) { return v.get<double>() >= lo && v.get<double>() <= hi; }

// 200 shots: each value within its range or from its list, each shot a scene
// that reads, and shot k the same whatever else is drawn.
TEST(Variations, EveryShotDrawsWithinItsRangesAndReads) {
  const JsonDocument doc = parse_json(kBase, "/tmp/variations.json");
  const Scene base = read_scene(doc);
  ASSERT_TRUE(base.variations);
  EXPECT_EQ(base.variations->count, 5);
  std::set<std::string> fish, water, floors;
  std::set<int> sizes;
  for (int k = 0; k < 200; ++k) {
    nlohmann::json d;
    const Scene shot = read_scene(shot_document(doc, *base.variations, k, d));
    EXPECT_EQ(d["shot"], k);
    EXPECT_TRUE(within(d["length"], 0.2, 0.4)) << d;
    EXPECT_TRUE(within(d["speed"], 0.5, 2)) << d;
    EXPECT_TRUE(d["water"] == "none" || within(d["turbidity"], 0.5, 2)) << d;
    EXPECT_TRUE(within(d["camera"]["distance"], 1, 4)) << d;
    EXPECT_TRUE(within(d["sun"]["elevation"], 30, 80)) << d;
    const int size = d["school_size"];
    EXPECT_TRUE(size >= 1 && size <= 30) << d;
    EXPECT_EQ(shot.school->count, size);
    EXPECT_EQ(shot.water.has_value(), d["water"] != "none");
    EXPECT_EQ(shot.floor.has_value(), d["floor"] != "none");
    EXPECT_TRUE(shot.camera_on_school);
    EXPECT_NEAR(length(shot.camera.position - shot.camera.look_at), d["camera"]["distance"].get<double>(), 1e-4);
    fish.insert(d["fish"].dump()), water.insert(d["water"]), floors.insert(d["floor"]), sizes.insert(size);
    if (d["fish"].is_object()) {
      EXPECT_EQ(shot.fish.species, "eel");
    }
    nlohmann::json again;
    shot_document(doc, *base.variations, k, again);
    EXPECT_EQ(again, d);
  }
  EXPECT_EQ(fish.size(), 3u);  // every choice is drawn
  EXPECT_EQ(water.size(), 3u);
  EXPECT_EQ(floors.size(), 3u);
  EXPECT_GT(sizes.size(), 20u);
}

void expect_error(const std::string& variations, const std::string& message) {
  const std::string text =
      "{ \"extends\": \"" FINRAY_SOURCE_DIR "/scenes/tuna_swim.json\",\n  \"variations\": " + variations + " }";
  try {
    parse_scene(text, "/tmp/bad.json");
    ADD_FAILURE() << "accepted " << variations;
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/bad.json:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(Variations, MistakesAreToldWhereTheyAre) {
  expect_error(R"({ "length": [0.5, 0.3] })", "\"length\" runs the wrong way round: give [0.3, 0.5]");
  expect_error(R"({ "fish": ["tuna", "tunna"] })", "no species \"tunna\" (did you mean \"tuna\"?)");
  expect_error(R"({ "fish": [3] })", "\"fish\" must hold names or objects, not 3");
  expect_error(R"({ "fish": [{ "species": "tuna", "lenght": 1 }] })", "unknown key \"lenght\"");
  expect_error(R"({ "count": 0 })", "\"count\" = 0 is out of range");
  expect_error(R"({ "water": ["jerlov_2"] })", "\"jerlov_2\" is not one of");
  expect_error(R"({ "gait": ["thuniform"] })", "(did you mean \"thunniform\"?)");
  expect_error(R"({ "school_size": [1, 5] })", "\"school_size\" varies a school: the scene has none");
  expect_error(R"({ "camera_elevation": [-95, 0] })", "\"camera_elevation\" must lie within -89 to 89");
  expect_error(R"({ "speed": 1 })", "\"speed\" must be a range [low, high] of 2 numbers, not 1");
  expect_error(R"({ "lenght": [1, 2] })", "unknown key \"lenght\"");
}

}  // namespace
}  // namespace finray::app
