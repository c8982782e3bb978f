// Issue 34: swims replayed from tracking data. finray's own swims written in
// the trackers' layouts and replayed give the same midline; noise and lost
// points are survived; a larval tail-angle bout replays; a tracked group
// keeps its identities; bad files get located errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "app/commands/commands.h"
#include "app/shot/scene_fish.h"
#include "app/shot/scene_school.h"
#include "app/export/track_export.h"
#include "app/scene/track_file.h"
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
  const std::vector<MeshKeypoint> keypoints = mesh_keypoints(fish.rig);
  for (int f = 0; f < scene.frame_count; ++f) {
    swim::pose_into(fish.rig, swim::state_at(fish.rig, f), pose);
    out.push_back(posed_frame(fish.rig, keypoints, pose, points, f / scene.frame_rate, 1));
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
  // Named apart for each test that writes it: ctest runs the tests at once.
  const fs::path track = scratch(fs::path(file).stem().string() + "_" + name_in(kTrackFormats, format) +
                                 (noise > 0 ? "_noisy" : "") + ".csv");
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

// A larval zebrafish's bout, as a tail-angle tracker writes it (Marques et
// al. 2018's segment angles, cumulative from the heading): a 4 mm larva at
// rest, then a 0.2 s bout of 25 Hz tail beats growing toward the tip,
// tracked at 500 fps and rendered at 100.
std::string bout_csv(int segments) {
  std::string text = "time";
  for (int j = 0; j < segments; ++j) text += ",angle" + std::to_string(j);
  text += "\n";
  for (int i = 0; i < 200; ++i) {
    const double t = i / 500.0, envelope = t > 0.05 && t < 0.25 ? 0.9 * std::sin(std::numbers::pi * (t - 0.05) / 0.2) : 0;
    char cell[32];
    std::snprintf(cell, sizeof cell, "%.4f", t);
    text += cell;
    for (int j = 0; j < segments; ++j) {
      const double x = (j + 1.0) / segments;
      std::snprintf(cell, sizeof cell, ",%.5f", envelope * std::pow(x, 1.5) * std::sin(2 * std::numbers::pi * (25 * t - 0.8 * x)));
      text += cell;
    }
    text += "\n";
  }
  return text;
}

TEST(TrackTailAngles, ALarvalBoutReplays) {
  const fs::path csv = scratch("bout.csv");
  write(csv, bout_csv(8));
  const Scene scene = parse_scene("{\"frames\": {\"count\": 40, \"rate\": 100}, \"fish\": {\"species\": \"horse_mackerel\", "
                                  "\"length\": 0.004, \"rings\": 48, \"ring_vertices\": 16, \"axis\": {\"control_points\": 13}, "
                                  "\"track\": {\"file\": \"" + csv.string() + "\", \"head\": 0.3}}}",
                                  kScenes / "bout.json");
  const SceneFish fish = make_scene_fish(scene.fish);
  ASSERT_TRUE(fish.rig.replay);
  swim::FishPose pose;
  double worst = 0, widest = 0;
  for (int f = 0; f < scene.frame_count; ++f) {
    swim::pose_into(fish.rig, swim::state_at(fish.rig, f), pose);
    worst = std::max(worst, swim::replay_error(fish.rig, pose, f / scene.frame_rate));
    const PosedFrame posed = posed_frame(fish.rig, {}, pose, 11, f / scene.frame_rate, 1);
    widest = std::max(widest, std::abs(posed.midline.back().z - posed.midline.front().z) / 0.004);
  }
  EXPECT_LT(worst, 0.02) << "the body from the tracked midline, in body lengths";
  // The tracked tail reaches 14.6 % of the body out between frames; sampled at 100 fps, about 10 %.
  EXPECT_GT(widest, 0.08) << "the tail swings out";
  std::printf("bout: the body at most %.2f%% of its length from the tail's midline; the tail out by %.0f%%\n",
              100 * worst, 100 * widest);
}

// Three fish in one file, by id: two side by side 0.12 m apart (two body
// widths), the third crossing behind them after they have passed.
TEST(TrackGroup, TrackedFishKeepTheirIdentitiesAndNeverMeet) {
  std::string text = "id,frame,x,y\n";
  for (int i = 0; i < 120; ++i) {
    const double t = i / 60.0;
    char row[128];
    std::snprintf(row, sizeof row, "A,%d,%.4f,0\nB,%d,%.4f,0.12\nC,%d,0.9,%.4f\n", i, -0.3 * t, i, -0.3 * t - 0.05, i,
                  -0.4 + 0.35 * t);
    text += row;
  }
  const fs::path csv = scratch("group.csv");
  write(csv, text);
  const Scene scene = parse_scene("{\"frames\": {\"count\": 48, \"rate\": 24}, \"fish\": {\"species\": \"horse_mackerel\", "
                                  "\"length\": 0.3, \"rings\": 48, \"ring_vertices\": 16}, \"school\": {\"length_spread\": 0, "
                                  "\"track\": {\"file\": \"" + csv.string() + "\", \"units\": \"m\", \"fps\": 60, \"origin\": [0, 0, 0]}}}",
                                  kScenes / "group.json");
  const SceneFish fish = make_scene_fish(scene.fish);
  const SceneSchool school = make_scene_school(scene, fish.rig);
  ASSERT_EQ(school.swimmers.size(), 3u);
  swim::FishPose pose;
  double drift = 0, nearest = 1e9;
  for (int f = 0; f < scene.frame_count; ++f) {
    const double t = f / scene.frame_rate;
    const Vec3d tracked[3] = {{-0.3 * t, 0, 0}, {-0.3 * t - 0.05, 0, 0.12}, {0.9, 0, -0.4 + 0.35 * t}};
    std::vector<std::vector<Vec3f>> bodies;
    for (std::size_t i = 0; i < 3; ++i) {
      pose_school_fish(school, i, t, pose);
      const PosedFrame posed = posed_frame(school.rigs[0], {}, pose, 11, t, school.swimmers[i].scale);
      drift = std::max(drift, distance(posed.middle, tracked[i]) / 0.3);
      bodies.push_back(pose.positions);
    }
    nearest = std::min(nearest, swim::closest_between_bodies(bodies, 0.3));
  }
  EXPECT_LT(drift, 0.01) << "each fish's middle on its own track, in body lengths";
  EXPECT_GT(nearest, 0.02) << "metres between the nearest two bodies";
  std::printf("group: middles within %.2f%% of their tracks; bodies never nearer than %.3f m\n", 100 * drift, nearest);
}

// What a tracking file can get wrong, each said where it is.
TrackFile parse(const std::string& text, const TrackDesc& desc = {}) { return parse_track(text, "t.csv", desc, 1, {}, 24); }

std::string refusal(const std::string& text, const TrackDesc& desc = {}) {
  try {
    parse(text, desc);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TrackFile, BadFilesAreRefusedWhereTheyGoWrong) {
  EXPECT_EQ(refusal("time,x,y\n0,1,2\n0.1,abc,2\n"), "t.csv:3:5: error: \"abc\" in column \"x\" is not a number");
  EXPECT_EQ(refusal("time,x,y\n0,1,2\n0.2,1,2\n0.1,1,2\n"), "t.csv:4:1: error: time runs backwards: 0.1 s after 0.2 s");
  EXPECT_EQ(refusal("time,x\n0,1\n"),
            "t.csv:1:1: error: no y column in the header: name it with \"columns\": {\"y\": ...}");
  EXPECT_EQ(refusal("time,xpos,ypos\n0,1,2\n", {.columns = {{"x", "xpos"}, {"y", "y_pos"}}}),
            "t.csv:1:1: error: no column \"y_pos\" (given for \"y\") in the header (did you mean \"ypos\"?)");
  EXPECT_EQ(refusal("time,x,y\n0,1,2\n0.1,1\n"), "t.csv:3:5: error: the row has 2 cells where the header has 3");
  EXPECT_EQ(refusal("time,x,y\n"), "t.csv:1:1: error: the file has a header but no frames");
  EXPECT_EQ(refusal("time,x,y\n0,inf,1\n"), "t.csv:2:3: error: \"inf\" in column \"x\" is not finite");
  EXPECT_EQ(refusal("scorer,a,a\nbodyparts,snout,snout\ncoords,x,q\n0,1,2\n"),
            "t.csv:3:10: error: coordinate \"q\": a keypoint's are x, y, z and likelihood");
  EXPECT_EQ(refusal("scorer,a,a\nbodyparts,snout,snout\ncoords,x,y\n0,1,2\n", {.points = {"nose"}}),
            "t.csv:3:1: error: no body part \"nose\" in the file");
  EXPECT_EQ(refusal("time,\"x,y\n0,1,2\n"), "t.csv:1:6: error: a quoted cell is never closed");
}

TEST(TrackFile, WhatIsAssumedIsSaid) {
  // NaN is a lost point, bridged; no units: metres; no plane: from above; frames without a rate: the shot's.
  const TrackFile f = parse("frame,x,y\n0,1,2\n1,nan,nan\n2,3,4\n");
  ASSERT_EQ(f.fish.size(), 1u);
  ASSERT_EQ(f.warnings.size(), 3u);
  EXPECT_NE(f.warnings[0].find("frame rate is not given: taken as the shot's, 24 fps"), std::string::npos) << f.warnings[0];
  EXPECT_NE(f.warnings[1].find("units are not given: taken as metres"), std::string::npos) << f.warnings[1];
  EXPECT_NE(f.warnings[2].find("seen from above"), std::string::npos) << f.warnings[2];
  EXPECT_DOUBLE_EQ(f.fish[0].times[2], 2 / 24.0);
  EXPECT_TRUE(std::isnan(f.fish[0].positions[1].x));
  // A midline without units is made the fish's length; its middle put at the fish's place.
  const TrackFile m = parse("time,x0,y0,x1,y1,x2,y2\n0,0,0,50,0,100,0\n");
  EXPECT_NE(m.warnings[0].find("scaled so that its fish is 1 m long (its midline is 100 units"), std::string::npos)
      << m.warnings[0];
  EXPECT_NEAR(m.fish[0].positions[0].x, -0.5, 1e-12);
  EXPECT_NEAR(m.fish[0].positions[2].x, 0.5, 1e-12);
  // DeepLabCut's unlikely points are lost points.
  const TrackFile k = parse("scorer,s,s,s,s,s,s\nbodyparts,a,a,a,b,b,b\ncoords,x,y,likelihood,x,y,likelihood\n"
                            "0,1,1,0.99,2,1,0.1\n",
                            {.units = "m", .plane = TrackPlane::top});
  ASSERT_EQ(k.fish[0].points, 2);
  EXPECT_TRUE(std::isfinite(k.fish[0].positions[0].x));
  EXPECT_TRUE(std::isnan(k.fish[0].positions[1].x));
}

TEST(TrackFile, SleapAndWideTrajectoriesAreRead) {
  const TrackFile s = parse("track,frame_idx,instance.score,nose.x,nose.y,nose.score,tail.x,tail.y,tail.score\n"
                            "fish1,0,0.9,10,20,0.9,30,20,0.9\nfish2,0,0.9,10,60,0.9,30,60,0.9\nfish1,1,0.9,11,20,0.9,31,20,0.9\n",
                            {.units = "mm", .fps = 50, .plane = TrackPlane::top});
  ASSERT_EQ(s.format, TrackFormat::sleap);
  ASSERT_EQ(s.fish.size(), 2u);
  EXPECT_EQ(s.fish[0].id, "fish1");
  EXPECT_EQ(s.fish[0].frames(), 2u);
  EXPECT_DOUBLE_EQ(s.fish[0].times[1], 1 / 50.0);
  EXPECT_NEAR(s.fish[0].positions[1].x - s.fish[0].positions[0].x, 0.02, 1e-12) << "20 mm nose to tail";
  const TrackFile w = parse("x1,y1,x2,y2\n0,0,5,5\n1,0,6,5\n", {.units = "m", .fps = 10, .plane = TrackPlane::side});
  ASSERT_EQ(w.fish.size(), 2u);
  EXPECT_EQ(w.fish[1].id, "2");
  EXPECT_NEAR(w.fish[1].positions[0].y - w.fish[0].positions[0].y, -5, 1e-12) << "image y down is world -y";
}

}  // namespace
}  // namespace finray::app
