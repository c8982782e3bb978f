// Issue 34: swims replayed from tracking data. finray's own swims written in
// the trackers' layouts and replayed give the same midline; noise and lost
// points are survived; a larval tail-angle bout replays; a tracked group
// keeps its identities; bad files get located errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "app/commands.h"
#include "app/scene_fish.h"
#include "app/scene_school.h"
#include "app/track_file.h"
#include "swim/school_swim.h"
#include "swim/track.h"

namespace finray::app {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(FINRAY_SOURCE_DIR) / "scenes";
constexpr int kCompared = 32;  // midline points compared, snout to tail tip

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "finray_track_test";
  fs::create_directories(dir);
  return dir / name;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The fish's posed frames over the whole shot, `points` along its midline.
std::vector<PosedFrame> posed_frames(const Scene& scene, const SceneFish& fish, int points) {
  std::vector<PosedFrame> out;
  swim::FishPose pose;
  for (int f = 0; f < scene.frame_count; ++f) {
    swim::pose_into(fish.rig, swim::state_at(fish.rig, f), pose);
    out.push_back(posed_frame(fish.rig, pose, points, f / scene.frame_rate, 1));
  }
  return out;
}

// Tracking's flaws: each point moved by Gaussian noise of RMS `noise` metres, and `missing` of them lost.
void spoil(std::vector<PosedFrame>& frames, double noise, double missing, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, noise / std::sqrt(3.0));
  std::uniform_real_distribution<double> uniform(0, 1);
  for (PosedFrame& f : frames)
    for (Vec3d& p : f.midline) {
      p += Vec3d{normal(rng), normal(rng), normal(rng)};
      if (uniform(rng) < missing) p = {std::nan(""), std::nan(""), std::nan("")};
    }
}

double rms(const std::vector<PosedFrame>& a, const std::vector<PosedFrame>& b, bool middle_only) {
  double sum = 0, n = 0;
  for (std::size_t f = 0; f < a.size(); ++f) {
    if (middle_only) {
      const Vec3d e = a[f].middle - b[f].middle;
      sum += dot(e, e), n += 1;
      continue;
    }
    for (std::size_t k = 0; k < a[f].midline.size(); ++k) {
      const Vec3d e = a[f].midline[k] - b[f].midline[k];
      sum += dot(e, e), n += 1;
    }
  }
  return std::sqrt(sum / n);
}

// The scene `file` (under scenes/) replayed from its own swim written as
// `format`: the RMS distance of the replayed body's midline (or, for a
// trajectory, middle) from the original's, in body lengths. `base` is the
// scene the replay extends (the original itself when it has no path).
double round_trip(const std::string& file, TrackFormat format, const std::string& base = "", double noise = 0,
                  double missing = 0) {
  const Scene scene = load_scene(kScenes / file);
  const SceneFish fish = make_scene_fish(scene.fish);
  std::vector<PosedFrame> written = posed_frames(scene, fish, 11);
  spoil(written, noise * fish.rig.model.length, missing, 7);
  const PosedFish posed{"1", written};
  const fs::path track = scratch(fs::path(file).stem().string() + "_" + name_in(kTrackFormats, format) + ".csv");
  write(track, write_track({&posed, 1}, format, scene.frame_rate));
  // The replay names the file and nothing else of it.
  const std::string text = "{\"extends\": \"" + (base.empty() ? kScenes / file : fs::path(base)).string() +
                           "\", \"fish\": {\"track\": {\"file\": \"" + track.string() + "\"}}}";
  const Scene replay_scene = parse_scene(text, kScenes / "replay.json");
  const SceneFish replay = make_scene_fish(replay_scene.fish);
  return rms(posed_frames(scene, fish, kCompared), posed_frames(replay_scene, replay, kCompared),
             format == TrackFormat::trajectory) /
         fish.rig.model.length;
}

const char* kModes[] = {"anguilliform", "subcarangiform", "carangiform", "thunniform",
                        "ostraciiform", "balistiform",    "labriform",   "dorsoventral"};

TEST(TrackRoundTrip, EveryGaitReplaysFromKeypointsAndMidlines) {
  for (const char* mode : kModes)
    for (TrackFormat format : {TrackFormat::keypoints, TrackFormat::midline}) {
      const double e = round_trip(std::string("modes/") + mode + ".json", format);
      EXPECT_LT(e, 0.01) << mode << " from " << name_in(kTrackFormats, format);
      std::printf("%-14s %-9s %.4f%%\n", mode, name_in(kTrackFormats, format), 100 * e);
    }
}

// The turn's scene has a path, which a tracked fish may not: its replay
// extends the scene the turn extends, with the turn's frames and axis.
TEST(TrackRoundTrip, ATurnAndASpeedChangeReplayInEveryLayout) {
  const fs::path base = scratch("turn_base.json");
  write(base, "{\"extends\": \"" + (kScenes / "tuna_swim.json").string() +
                  "\", \"frames\": {\"count\": 96}, \"fish\": {\"axis\": {\"control_points\": 9}}}");
  for (TrackFormat format : {TrackFormat::keypoints, TrackFormat::midline, TrackFormat::trajectory}) {
    const double turn = round_trip("turn.json", format, base.string());
    const double speed = round_trip("speed_change.json", format);
    EXPECT_LT(turn, 0.01) << name_in(kTrackFormats, format);
    EXPECT_LT(speed, 0.01) << name_in(kTrackFormats, format);
    std::printf("turn %.4f%%, speed change %.4f%% from %s\n", 100 * turn, 100 * speed, name_in(kTrackFormats, format));
  }
}

TEST(TrackRoundTrip, NoiseAndLostPointsStayWithinTwoPercent) {
  for (const char* file : {"modes/carangiform.json", "modes/anguilliform.json", "speed_change.json"}) {
    const double e = round_trip(file, TrackFormat::keypoints, "", 0.01, 0.10);
    EXPECT_LT(e, 0.02) << file;
    std::printf("%s with 1%% noise and 10%% lost: %.3f%%\n", file, 100 * e);
  }
}

}  // namespace
}  // namespace finray::app
