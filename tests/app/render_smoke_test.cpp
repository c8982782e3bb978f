// Two tiny frames of the default scene through the real Embree and OpenImageIO.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "app/scene_error.h"
#include "app/shot/camera_path.h"
#include "app/shot/scene_fish.h"
#include "app/scene/json_reader.h"
#include "app/jobs/render_job.h"
#include "app/jobs/video.h"
#include "renderer/image_io.h"

namespace finray::app {
using namespace swim;  // the rig and its measures
namespace {

namespace fs = std::filesystem;

// A shipped scene (a path under scenes/) at a small size and sample count.
Scene small_scene(const std::string& file, int width, int height, int spp) {
  Scene scene = load_scene(std::string(FINRAY_SOURCE_DIR) + "/scenes/" + file);
  scene.settings.width = width;
  scene.settings.height = height;
  scene.settings.spp = spp;
  return scene;
}

TEST(RenderSmoke, TwoFramesOfTheDefaultSceneShowAMovingFish) {
  Scene scene = small_scene("tuna_swim.json", 96, 54, 2);
  scene.format = OutputFormat::both;
  scene.output_dir = fs::temp_directory_path() / "finray_smoke";
  fs::remove_all(scene.output_dir);
  std::vector<FrameReport> reports;
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  EXPECT_TRUE(render_frames(scene, rig, {0, 6}, {}, [&](const FrameReport& r) { reports.push_back(r); }));
  ASSERT_EQ(reports.size(), 2u);

  render::Image frames[2];
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(fs::exists(frame_path(scene.output_dir, k * 6, "png")));
    frames[k] = render::read_image(frame_path(scene.output_dir, k * 6, "exr"));
    ASSERT_EQ(frames[k].width, 96);
    ASSERT_EQ(frames[k].height, 54);
    float lo = 1e9f, hi = -1e9f;
    for (const Vec3f& p : frames[k].pixels) {
      ASSERT_TRUE(isfinite(p));
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
    }
    EXPECT_GT(hi - lo, 0.05f) << "frame " << k * 6 << " is flat: no fish?";
  }
  std::size_t changed = 0;
  for (std::size_t i = 0; i < frames[0].pixels.size(); ++i)
    changed += distance(frames[0].pixels[i], frames[1].pixels[i]) > 0.02f;
  EXPECT_GT(changed, frames[0].pixels.size() / 100) << "the fish did not move between frames";

  // And the video: real ffmpeg, two frames.
  const fs::path video = scene.output_dir / "clip.mp4";
  make_video(scene.output_dir, 0, 1, scene.frame_rate, video);
  EXPECT_GT(fs::file_size(video), 0u);
  fs::remove_all(scene.output_dir);
}

// A travelling fish with a following camera looks as if it swam in place
// (the light is distant and the water uniform); without the follow, it has
// left the middle of the picture.
TEST(RenderSmoke, TravellingFishAndFollowingCamera) {
  Scene scene = small_scene("tuna_swim.json", 64, 36, 4);
  scene.fish.rings = 48;
  scene.fish.ring_vertices = 16;
  auto render = [&](bool travel, bool follow) {
    Scene s = scene;
    s.fish.rig.swim.travel = travel;
    s.fish.rig.swim.speed = 1.0;
    s.camera_follows = follow;
    const swim::Rig rig = make_scene_fish(s.fish).rig;
    FrameRenderer r(s, rig, 0);
    FrameReport report;
    return r.render({.frame = 12, .settings = s.settings}, report).image;
  };
  FishDesc travelling;
  travelling.rig.swim = {.speed = 1.0, .travel = true};
  const swim::Rig swimmer = make_scene_fish(travelling).rig;
  EXPECT_NEAR(distance(follow_offset(swimmer, state_at(swimmer, 12)), Vec3f{-0.5f, 0, 0}), 0, 1e-6f);
  const render::Image still = render(false, false), followed = render(true, true), left = render(true, false);
  double follow_diff = 0, left_diff = 0;
  for (std::size_t i = 0; i < still.pixels.size(); ++i) {
    follow_diff += distance(still.pixels[i], followed.pixels[i]);
    left_diff += distance(still.pixels[i], left.pixels[i]);
  }
  follow_diff /= double(still.pixels.size());
  left_diff /= double(still.pixels.size());
  EXPECT_LT(follow_diff, 0.1 * left_diff);
  EXPECT_GT(left_diff, 0.01);
}

// The water scene, small, with motion blur, denoised, through the whole
// frame loop: its EXR holds every layer, named (the noisy beauty and its
// smooth light beside the denoised one), finite, and a header that says what
// rendered it.
TEST(RenderSmoke, WaterFrameHasEveryLayerFiniteAndNamed) {
  Scene scene = small_scene("water.json", 64, 36, 2);
  scene.shutter = 0.5f;
  scene.denoise = true;
  scene.format = OutputFormat::exr;
  scene.output_dir = std::filesystem::temp_directory_path() / "finray_smoke_water";
  std::filesystem::remove_all(scene.output_dir);
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  ASSERT_TRUE(render_frames(scene, rig, {3}, {}, [](const FrameReport&) {}));
  const render::ImageChannels c = render::read_channels(frame_path(scene.output_dir, 3, "exr"));
  ASSERT_EQ(c.width, 64);
  for (const char* name : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z", "Z", "id",
                           "sun", "noisy.R", "noisy.G", "noisy.B", "smooth.R", "smooth.G", "smooth.B"})
    ASSERT_GE(c.find(name), 0) << name;
  for (float v : c.values) ASSERT_TRUE(std::isfinite(v));
  std::string parts;
  bool has_rate = false;
  for (const auto& [key, value] : c.attributes) {
    if (key == "finray:parts") parts = value;
    has_rate = has_rate || key == "finray:msamples_per_s";
  }
  EXPECT_TRUE(has_rate);
  EXPECT_NE(parts.find("0=body"), std::string::npos) << parts;
  EXPECT_NE(parts.find("=floor"), std::string::npos) << parts;
  // The fish and the floor are both in view.
  std::set<int> ids;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) ids.insert(int(c.at(x, y, c.find("id"))));
  EXPECT_TRUE(ids.count(0)) << "no body in view";
  EXPECT_GE(ids.size(), 3u);
  std::filesystem::remove_all(scene.output_dir);
}

TEST(CameraKeys, TheCameraPassesThroughItsKeysSmoothly) {
  const Scene s = parse_scene(R"({"camera": {"keys": [
      {"time": 0, "position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40},
      {"time": 1, "position": [2, 0, 3], "look_at": [1, 0, 0], "fov": 20},
      {"time": 2, "position": [2, 2, 3], "look_at": [1, 1, 0], "fov": 20}]}})",
                              "x/keys.json");
  ASSERT_EQ(s.camera_keys.size(), 3u);
  for (const CameraKey& k : s.camera_keys) {
    const render::Camera c = camera_at(s, k.time);
    EXPECT_LT(distance(c.position, k.position), 1e-6f);
    EXPECT_LT(distance(c.look_at, k.look_at), 1e-6f);
    EXPECT_FLOAT_EQ(c.fov_deg, k.fov_deg);
  }
  EXPECT_LT(distance(camera_at(s, -1).position, s.camera_keys[0].position), 1e-6f);  // held before the first
  EXPECT_LT(distance(camera_at(s, 9).position, s.camera_keys[2].position), 1e-6f);   // and after the last
  EXPECT_FLOAT_EQ(camera_at(s, 0.5).fov_deg, 30);
  // Continuous through a key: no jump in position or in velocity.
  const float h = 1e-3f;
  const Vec3f before = camera_at(s, 1 - h).position, at = camera_at(s, 1).position,
              after = camera_at(s, 1 + h).position;
  EXPECT_LT(distance(before, at), 0.01f);
  EXPECT_LT(length((after - at) - (at - before)), 1e-4f);
  EXPECT_NE(error_of(R"({"camera": {"keys": [{"time": 1}, {"time": 0.5}]}})").find("increasing time"),
            std::string::npos);
}

// A small school of coarse tuna, both ways of drawing it.
Scene small_school(int pose_variants) {
  Scene scene = small_scene("schools/cruise.json", 80, 45, 2);
  scene.school->count = 12;
  scene.school->pose_variants = pose_variants;
  scene.school->spec.warmup = 1;
  scene.fish.rings = 24, scene.fish.ring_vertices = 12;
  return scene;
}

render::Image school_frame(const Scene& scene, int threads, int frame) {
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  FrameRenderer renderer(scene, rig, threads);
  FrameReport report;
  FrameRequest request;
  request.frame = frame;
  request.settings = scene.settings;
  return renderer.render(request, report).image;
}

TEST(RenderSmoke, ASchoolRendersTheSameWhateverTheThreadCountAndItsFishMove) {
  for (int variants : {0, 4}) {
    const Scene scene = small_school(variants);
    const render::Image one = school_frame(scene, 1, 3), two = school_frame(scene, 2, 3);
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_EQ(0, std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(Vec3f)))
        << variants << " pose variants";
    const render::Image later = school_frame(scene, 2, 9);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < one.pixels.size(); ++i) changed += distance(one.pixels[i], later.pixels[i]) > 0.02f;
    EXPECT_GT(changed, one.pixels.size() / 200) << "the school did not move";
  }
}

// An obstacle with a fish is drawn as that fish swimming its path: a kind
// of its own, after the school's fish, in the frame where the path crosses.
TEST(RenderSmoke, AnObstaclesFishIsDrawnAlongItsPath) {
  Scene scene = small_school(0);
  const render::Image without = school_frame(scene, 2, 3);
  swim::SchoolObstacle ob;
  ob.path = {{0, -0.3, 3}, {0, -0.3, -3}};  // across the middle of the picture, below the school
  ob.speed = 1, ob.radius = 0.2, ob.predator = true;
  scene.school->spec.obstacles.push_back(ob);
  scene.school->obstacle_fish.emplace_back(scene.fish);
  scene.school->obstacle_fish.back()->length = 0.8;
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  const SceneSchool school = make_scene_school(scene, rig);
  ASSERT_EQ(school.kind.size(), 13u);
  EXPECT_EQ(school.schooling(), 12u);
  EXPECT_EQ(school.kind.back(), school.rigs.size() - 1);
  EXPECT_LT(
      distance(to_double(school.tracks.at_time(12, 3 / scene.frame_rate).position), ob.position(3 / scene.frame_rate)),
      1e-5);
  const render::Image with = school_frame(scene, 2, 3);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < with.pixels.size(); ++i) changed += distance(with.pixels[i], without.pixels[i]) > 0.05f;
  EXPECT_GT(changed, with.pixels.size() / 100) << "the predator is not in the frame";
  EXPECT_NE(error_of(R"({"school": {"obstacles": [{"position": [0, 0, 0], "fish": {"species": "tuna"}}]}})")
                .find("needs the obstacle to have a \"path\""),
            std::string::npos);
}

TEST(RenderSmoke, ASchoolPlacesItsFishItself) {
  const std::string base = R"({"school": {"count": 3}, "fish": )";
  EXPECT_NE(error_of(base + R"({"position": [1, 0, 0]}})").find("the school places its fish"), std::string::npos);
  EXPECT_NE(error_of(base + R"({"gait": {"mode": "carangiform", "travel": true}}})").find("drop \"travel\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"school": {"behaviour": {"repulsion": 2, "orientation": 1}}})").find("orientation zone"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"school": {"kinds": [{"share": 1}]}})").find("needs a \"fish\""), std::string::npos);
  EXPECT_NE(error_of(R"({"school": {"obstacles": [{"radius": 1}]}})").find("\"position\" or a \"path\""),
            std::string::npos);
  EXPECT_NE(error_of(R"({"school": {"start": {"shape": "rings"}}})").find("did you mean"), std::string::npos);
}

// What a look close-up's EXR shows of its parts: each part's mean luminance,
// by the id layer and the part names the header lists; and the body's,
// behind the part `near` (within the box its pixels span).
struct PartLight {
  std::map<std::string, double> mean;
  std::map<std::string, int> pixels;
  double body_behind = 0;
};
PartLight part_light(const std::filesystem::path& exr, const std::string& near) {
  const render::ImageChannels c = render::read_channels(exr);
  std::map<int, std::string> names;
  for (const auto& [key, value] : c.attributes) {
    if (key != "finray:parts") continue;
    std::stringstream list(value);
    for (std::string entry; std::getline(list, entry, ';');)
      names[std::stoi(entry.substr(0, entry.find('=')))] = entry.substr(entry.find('=') + 1);
  }
  PartLight out;
  const int r = c.find("R"), g = c.find("G"), b = c.find("B"), id = c.find("id"), alpha = c.find("A");
  int x0 = c.width, x1 = -1, y0 = c.height, y1 = -1;
  auto each_pixel = [&](auto&& f) {
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x)
        if (c.at(x, y, alpha) >= 0.999f && names.count(int(c.at(x, y, id))))  // whole pixels of a part only
          f(x, y, names[int(c.at(x, y, id))], luminance({c.at(x, y, r), c.at(x, y, g), c.at(x, y, b)}));
  };
  each_pixel([&](int x, int y, const std::string& part, float l) {
    out.mean[part] += l;
    ++out.pixels[part];
    if (part == near) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  });
  for (auto& [part, sum] : out.mean) sum /= out.pixels[part];
  int behind = 0;
  each_pixel([&](int x, int y, const std::string& part, float l) {
    if (part == "body" && x >= x0 && x <= x1 && y >= y0 && y <= y1) out.body_behind += l, ++behind;
  });
  if (behind > 0) out.body_behind /= behind;
  return out;
}

// A fin is a thin membrane: with the sun behind it, it carries at least a
// fifth of the light it carries lit from the camera's side, while the flank
// behind it, grazed by that sun, stays dark.
TEST(Look, APectoralFinAgainstTheSunGlowsAndTheFlankStaysDark) {
  Scene scene = small_scene("look/fin_against_sun.json", 160, 90, 64);
  scene.format = OutputFormat::exr;
  scene.output_dir = std::filesystem::temp_directory_path() / "finray_look_fin";
  std::filesystem::remove_all(scene.output_dir);
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  auto render = [&](Vec3f toward_sun) {
    scene.lights.suns.at(0).direction = toward_sun;
    std::filesystem::remove_all(scene.output_dir);
    EXPECT_TRUE(render_frames(scene, rig, {0}, {}, [](const FrameReport&) {}));
    return part_light(frame_path(scene.output_dir, 0, "exr"), "pectoral_fin_left");
  };
  const PartLight against = render(scene.lights.suns.at(0).direction);
  const PartLight front = render({-0.4f, 0.2f, 1.0f});  // from the camera's side, onto the fin's outer face
  const std::string fin = "pectoral_fin_left";
  ASSERT_GT(against.pixels.at(fin), 100);
  ASSERT_GT(front.mean.at(fin), 0.0);
  EXPECT_GE(against.mean.at(fin), 0.2 * front.mean.at(fin))
      << "against the sun " << against.mean.at(fin) << ", lit from the front " << front.mean.at(fin);
  EXPECT_LT(against.body_behind, 0.25 * against.mean.at(fin))
      << "the flank " << against.body_behind << ", the fin " << against.mean.at(fin);
  std::printf("fin against the sun %.4f, lit from the front %.4f (ratio %.2f); the flank behind it %.4f\n",
              against.mean.at(fin), front.mean.at(fin), against.mean.at(fin) / front.mean.at(fin), against.body_behind);
  std::filesystem::remove_all(scene.output_dir);
}

// A frame depends on the shot and its number alone, never on the frame the
// process started at (issue: a BVH refitted from another frame's build sent
// a few rays to other triangles). At the scenes' own size and samples, the
// frames of a process that started at 0 against one that started at them:
// the bending tuna at 10, 11 (built at 0) and 30 (built at 24), and the
// school at 20 (each of its 200 fish refitted on its own). Both differed
// before: the tuna's frames 10 and 11 and the school's frame 20.
TEST(RenderSmoke, AFrameIsTheSameWhicheverFrameTheProcessStartedAt) {
  const fs::path dir = fs::temp_directory_path() / "finray_start";
  fs::remove_all(dir);
  auto frames_of = [&](const char* scene_file, const std::vector<int>& frames, const char* name) {
    Scene scene = load_scene(std::string(FINRAY_SOURCE_DIR) + scene_file);
    scene.output_dir = dir / name;
    const swim::Rig rig = make_scene_fish(scene.fish).rig;
    EXPECT_TRUE(render_frames(scene, rig, frames, {}, [](const FrameReport&) {}));
    return scene.output_dir;
  };
  auto same = [](const fs::path& a, const fs::path& b, int frame) {
    const render::Image x = render::read_image(frame_path(a, frame, "png")),
                        y = render::read_image(frame_path(b, frame, "png"));
    return x.pixels == y.pixels;
  };
  const fs::path tuna_0 = frames_of("/scenes/tuna_swim.json", {0, 10, 11, 30}, "tuna_0");
  const fs::path tuna_10 = frames_of("/scenes/tuna_swim.json", {10, 11}, "tuna_10");
  const fs::path tuna_30 = frames_of("/scenes/tuna_swim.json", {30}, "tuna_30");
  EXPECT_TRUE(same(tuna_0, tuna_10, 10));
  EXPECT_TRUE(same(tuna_0, tuna_10, 11));
  EXPECT_TRUE(same(tuna_0, tuna_30, 30));
  const fs::path school_0 = frames_of("/scenes/schools/cruise.json", {0, 20}, "school_0");
  const fs::path school_20 = frames_of("/scenes/schools/cruise.json", {20}, "school_20");
  EXPECT_TRUE(same(school_0, school_20, 20));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace finray::app
