// A shot denoised with its neighbouring frames' samples (image.denoise_neighbours),
// through the whole frame loop: a fish crossing a still sand floor leaves no
// ghost where it was, and a frame is the same whichever frames the process
// wrote.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "app/jobs/render_job.h"
#include "app/shot/scene_fish.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

namespace fs = std::filesystem;

// The default tuna swimming across the picture at 2.5 m/s (about 6 pixels a
// frame) over a sand floor, the camera still: 96 x 54 pixels, 4 samples.
Scene crossing_shot(const fs::path& dir, int neighbours, int spp = 4) {
  fs::create_directories(dir);
  std::ofstream(dir / "shot.json") << R"({
    "extends": ")" << FINRAY_SOURCE_DIR
                                   << R"(/scenes/tuna_swim.json",
    "frames": { "count": 8 },
    "image": { "width": 96, "height": 54, "denoise": true },
    "output": { "format": "exr", "labels": true },
    "floor": { "height": -0.25, "size": 4, "kind": "sand", "resolution": 128 },
    "fish": { "gait": { "speed": 2.5, "travel": true } }
  })";
  Scene scene = load_scene(dir / "shot.json");
  scene.settings.spp = spp;
  scene.denoise_neighbours = neighbours;
  scene.denoise = neighbours >= 0;
  scene.labels = scene.denoise;
  scene.output_dir = dir / "frames";
  return scene;
}

void render(const Scene& scene, const std::vector<int>& frames) {
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  ASSERT_TRUE(render_frames(scene, rig, frames, {.overwrite = true}, [](const FrameReport&) {}));
}

render::ImageChannels frame_channels(const Scene& scene, int frame) {
  return render::read_channels(frame_path(scene.output_dir, frame, "exr"));
}

std::vector<float> channel(const render::ImageChannels& c, const std::string& name) {
  const int k = c.find(name);
  if (k < 0) throw std::runtime_error("no channel " + name);
  std::vector<float> values;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) values.push_back(c.at(x, y, k));
  return values;
}

// The mean luminance error against `reference` over the pixels `where` holds.
template <class Where>
double mean_error(const render::Image& image, const render::Image& reference, Where where) {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    if (where(i)) sum += std::abs(luminance(image.pixels[i]) - luminance(reference.pixels[i])), n += 1;
  return n > 0 ? sum / n : 0;
}

TEST(DenoiseShot, AFishCrossingAStillFloorLeavesNoGhostAndAFrameIsTheSameWhoeverWroteIt) {
  const fs::path dir = fs::temp_directory_path() / "finray_denoise_shot";
  fs::remove_all(dir);
  const Scene pooled = crossing_shot(dir / "pooled", 2), alone = crossing_shot(dir / "alone", 0),
              reference = crossing_shot(dir / "reference", -1, 512);
  constexpr int kFrame = 3;
  render(pooled, {1, 2, kFrame, 4, 5});
  render(alone, {kFrame});
  render(reference, {kFrame});
  const render::Image truth = render::read_image(frame_path(reference.output_dir, kFrame, "exr"));
  const render::Image with_pool = render::read_image(frame_path(pooled.output_dir, kFrame, "exr"));
  const render::Image without = render::read_image(frame_path(alone.output_dir, kFrame, "exr"));

  // Where the fish is now, and the floor it covered or will cover within
  // the two frames each side (where a pool that took the wrong samples
  // would leave its ghost).
  const std::vector<float> fish = channel(frame_channels(pooled, kFrame), "instance");
  std::vector<bool> trail(fish.size());
  for (int g : {1, 2, 4, 5}) {
    const std::vector<float> then = channel(frame_channels(pooled, g), "instance");
    for (std::size_t i = 0; i < fish.size(); ++i) trail[i] = trail[i] || (fish[i] == 0 && then[i] != 0);
  }
  std::size_t trail_pixels = 0;
  for (bool t : trail) trail_pixels += t;
  ASSERT_GT(trail_pixels, 200u) << "the fish should sweep a wide trail";

  const auto on_trail = [&](std::size_t i) { return bool(trail[i]); };
  const auto on_fish = [&](std::size_t i) { return fish[i] != 0; };
  const auto on_floor = [&](std::size_t i) { return fish[i] == 0 && !trail[i]; };
  const auto everywhere = [](std::size_t) { return true; };
  const double trail_pooled = mean_error(with_pool, truth, on_trail),
               trail_alone = mean_error(without, truth, on_trail);
  // The trail is no worse pooled than alone: no fish left behind on the floor.
  EXPECT_LT(trail_pooled, 1.1 * trail_alone) << trail_pooled << " against " << trail_alone;
  EXPECT_LT(mean_error(with_pool, truth, on_fish), 1.1 * mean_error(without, truth, on_fish));
  // Above water the sharp light (the frame's own) and the filter's own
  // error dominate: the pool's smoother indirect light changes the floor's
  // error little (renderer/sample_pool.h; its noise falls in
  // SamplePool.FiveFramesOfAStillSceneHaveAFifthOfTheSquaredError).
  EXPECT_LT(mean_error(with_pool, truth, on_floor), 1.05 * mean_error(without, truth, on_floor));
  EXPECT_LT(mean_error(with_pool, truth, everywhere), 1.05 * mean_error(without, truth, everywhere));

  // The same frame written by a process that wrote only it: bit for bit.
  Scene only = pooled;
  only.output_dir = dir / "only";
  render(only, {kFrame});
  EXPECT_EQ(render::read_image(frame_path(only.output_dir, kFrame, "exr")).pixels, with_pool.pixels);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace finray::app
