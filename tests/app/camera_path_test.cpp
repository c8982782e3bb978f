// The camera that frames the fish (camera.frame): wherever the scene's camera
// was and whatever the fish's size, the fish ends up in the middle of the
// image, filling 90 % of it across or up, and the framing warnings stay quiet.
#include "app/shot/camera_path.h"

#include <gtest/gtest.h>

#include <string>

#include "app/shot/scene_fish.h"

namespace finray::app {
namespace {

// The fish's extent in the image at frame 0, as fractions of its half-height
// (x scaled by the aspect ratio): the largest |x| and |y| of its vertices.
Vec2f extent_in_image(const Scene& scene, const swim::Rig& rig) {
  const render::Camera c = frame_camera(scene, rig, swim::state_at(rig, 0), nullptr);
  const Vec3f forward = normalize(c.look_at - c.position), right = normalize(cross(forward, c.up));
  const Vec3f up = cross(right, forward);
  const float half = std::tan(0.5f * radians(c.fov_deg)), aspect = float(scene.settings.width) / scene.settings.height;
  Vec2f most;
  for (const Vec3f& p : swim::rest_pose(rig).positions) {
    const Vec3f d = p - c.position;
    const float z = dot(d, forward);
    most.x = std::max(most.x, std::abs(dot(d, right)) / (half * z * aspect));
    most.y = std::max(most.y, std::abs(dot(d, up)) / (half * z));
  }
  return most;
}

TEST(CameraPath, FramingFindsAFishOfAnySizeAnywhere) {
  for (const char* fish :
       {R"({"length": 0.05, "position": [3, -2, 7]})", R"({"length": 4, "position": [-40, 0, 0]})"}) {
    const Scene scene = parse_scene(R"({"image": {"width": 160, "height": 90},
                                        "camera": {"position": [0, 1, 5], "look_at": [0, 0, 0], "frame": true},
                                        "fish": )" +
                                        std::string(fish) + "}",
                                    "x/shot.json");
    const SceneFish f = make_scene_fish(scene.fish);
    EXPECT_FALSE(framing_warning(scene, f.rig)) << fish;
    const Vec2f e = extent_in_image(scene, f.rig);
    EXPECT_NEAR(std::max(e.x, e.y), 0.9f, 1e-3f) << fish;  // all in view, filling 90 % of it one way
  }
}

// A camera inside the fish (a model of 21 m and a camera set for a fish of
// one) is said to be; one just outside its skin is not.
TEST(CameraPath, ACameraInsideTheFishIsWarnedAbout) {
  auto warning = [](const char* camera) {
    const Scene scene = parse_scene(std::string(R"({"image": {"width": 160, "height": 90}, "camera": )") + camera +
                                        R"(, "fish": {"length": 21}})",
                                    "x/shot.json");
    return framing_warning(scene, make_scene_fish(scene.fish).rig).value_or("");
  };
  EXPECT_NE(warning(R"({"position": [1, 0.2, 0], "look_at": [5, 0, 0]})").find("is inside the fish"), std::string::npos);
  EXPECT_NE(warning(R"({"position": [-3, 0, 0.5], "look_at": [0, 0, 0]})").find("is inside the fish"), std::string::npos);
  EXPECT_EQ(warning(R"({"position": [0, 0, 6], "look_at": [0, 0, 0]})"), "");
  EXPECT_EQ(warning(R"({"position": [0, 4.5, 0.1], "look_at": [0, 0, 0]})"), "");
}

TEST(CameraPath, FramingAndKeysExcludeEachOther) {
  try {
    parse_scene(R"({"camera": {"frame": true, "keys": [{"time": 0, "position": [0, 0, 3]}]}})", "x/shot.json");
    ADD_FAILURE() << "frame and keys were both taken";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace finray::app
