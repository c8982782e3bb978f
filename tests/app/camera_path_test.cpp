// The camera that frames the fish (camera.frame): wherever the scene's camera
// was and whatever the fish's size, the fish ends up in the middle of the
// image, filling 90 % of it across or up, and the framing warnings stay quiet.
#include "app/camera_path.h"

#include <gtest/gtest.h>

#include <string>

#include "app/scene_fish.h"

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
