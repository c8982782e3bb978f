// Issue 4's measurements: gaits mode by mode, fins, speed changes, paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>

#include "app/commands/commands.h"
#include "app/shot/scene_fish.h"
#include "app/scene/json_reader.h"
#include "swim/measure.h"
#include "deform/body_wave.h"
#include "fish/fins.h"

namespace finray::app {
using namespace swim;  // the rig and its measures
namespace {

const char* kModes[] = {"anguilliform", "subcarangiform", "carangiform", "thunniform",
                        "ostraciiform", "balistiform",    "labriform",   "dorsoventral"};

Scene mode_scene(int m) {
  Scene s = load_scene(std::string(FINRAY_SOURCE_DIR) + "/scenes/modes/" + kModes[m] + ".json");
  s.fish.rings = 48;
  s.fish.ring_vertices = 16;
  return s;
}

// Mode m's scene, a fin swimmer above its transition speed, where the body
// has joined in.
Scene recruited_mode_scene(int m) {
  Scene scene = mode_scene(m);
  const swim::GaitPreset g = swim::gait_preset(swim::SwimMode(m));
  if (g.recruit_to > 0) {
    scene.fish.rig.swim.speed = g.recruit_to + 0.5;
    scene.fish.rig.swim.gait.wave.frequency = swim::frequency_for_speed(g, scene.fish.rig.swim.speed);
  }
  return scene;
}

// A rig swimming mode m, measured on its swimming spine: the tail amplitude
// within 5 % and the wavelength within 10 % of the preset's, and a cruising
// Strouhal number (0.2-0.4) where the tail propels. Ostraciiform (and
// balistiform once recruited) beat only the last tenth of the body: it
// pivots, and no wavelength can be fitted to so short a stretch.
void expect_measures_as_preset(const swim::Rig& rig, int m) {
  const swim::GaitPreset g = swim::gait_preset(swim::SwimMode(m));
  const GaitStats s = measure_gait(rig, state_at(rig, 0));
  std::printf("%-15s tail %.4f L (preset %.4f), wavelength %.3f L (preset %.3f), St %.3f\n", kModes[m],
              s.tail_amplitude, g.wave.tail_amplitude, s.wavelength, g.wave.wavelength, s.strouhal);
  EXPECT_NEAR(s.tail_amplitude, g.wave.tail_amplitude, 0.05 * g.wave.tail_amplitude) << kModes[m];
  const bool pivots = m == int(swim::SwimMode::ostraciiform) || m == int(swim::SwimMode::balistiform);
  if (!pivots) {
    EXPECT_NEAR(s.wavelength, g.wave.wavelength, 0.1 * g.wave.wavelength) << kModes[m];
  }
  if (g.fin_stroke == 0) {
    EXPECT_GE(s.strouhal, 0.2) << kModes[m];
    EXPECT_LE(s.strouhal, 0.4) << kModes[m];
  }
}

TEST(Gait, EveryModeMeasuresAsItsPreset) {
  for (int m = 0; m < 8; ++m) expect_measures_as_preset(make_scene_fish(recruited_mode_scene(m).fish).rig, m);
}

// Fins first, then the body carries them: fin roots stay on the body (to
// float rounding, far under 1e-6 of the body length) while the fins move.
TEST(Gait, FinRootsStayOnTheBodyInEveryMode) {
  for (int m = 0; m < 8; ++m) {
    const Scene scene = mode_scene(m);
    const swim::Rig rig = make_scene_fish(scene.fish).rig;
    swim::Rig still = rig;
    still.fins.clear();
    double moved = 0;
    for (int frame = 0; frame < 24; frame += 3) {
      const SwimState state = state_at(rig, frame);
      const FinStats f = measure_fins(rig, pose_at(rig, state), pose_at(still, state));
      EXPECT_LT(f.fin_root_max_displacement, 1e-6 * rig.model.length) << kModes[m] << " frame " << frame;
      moved = std::max(moved, f.fin_deformed_fraction);
    }
    // Eels and dolphins' presets leave the fins to the body; every other mode moves some.
    if (m == int(swim::SwimMode::anguilliform) || m == int(swim::SwimMode::dorsoventral)) continue;
    EXPECT_FALSE(rig.fins.empty()) << kModes[m];
    EXPECT_GT(moved, 0.2) << kModes[m] << ": its fins should move";
  }
}

// A fish built from a photograph (the barramundi's, written as a model file
// by fish-from-photo and named in fish.model, as a user would) swims every
// mode as its preset: the same measures as the procedural fish's, its length
// kept, its fin roots on the body and its fins moving.
TEST(Gait, APhotoFishSwimsEveryModeAsItsPreset) {
  const std::filesystem::path glb = std::filesystem::temp_directory_path() / "finray_gait_barramundi.glb";
  PhotoArgs args{.photo = {.image = std::string(FINRAY_SOURCE_DIR) + "/scenes/photo/barramundi_side.jpg"},
                 .out = glb.string()};
  args.photo.options.length = 0.6f;
  ASSERT_EQ(run_fish_from_photo(args), 0);
  for (int m = 0; m < 8; ++m) {
    Scene scene = recruited_mode_scene(m);
    scene.fish.model = glb;
    const swim::Rig rig = make_scene_fish(scene.fish).rig;
    expect_measures_as_preset(rig, m);
    swim::Rig still = rig;
    still.fins.clear();
    const auto edges = unique_edges(rig.model.mesh);
    double moved = 0;
    for (int frame = 0; frame < 24; frame += 6) {
      const SwimState state = state_at(rig, frame);
      const FishPose pose = pose_at(rig, state);
      const PoseStats p = measure_pose(rig, pose, edges);
      EXPECT_LT(std::abs(p.body_length / p.rest_body_length - 1), 0.005) << kModes[m] << " frame " << frame;
      const FinStats f = measure_fins(rig, pose, pose_at(still, state));
      EXPECT_LT(f.fin_root_max_displacement, 1e-6 * rig.model.length) << kModes[m] << " frame " << frame;
      moved = std::max(moved, f.fin_deformed_fraction);
    }
    // The caudal, the dorsal (its spiny and soft parts one fin, as the
    // photograph joins them), the anal, two pelvics and two pectorals, rigged
    // from the file's extras (those the mode moves are the rig's).
    EXPECT_EQ(rig.model.fins.size(), 7u) << kModes[m];
    if (m != int(swim::SwimMode::anguilliform) && m != int(swim::SwimMode::dorsoventral)) {
      EXPECT_GT(moved, 0.2) << kModes[m] << ": its fins should move";
    }
  }
  std::filesystem::remove(glb);
}

// A speed change mid-shot: the phase never decreases, and no frame jumps
// further than the steady swims on either side of the change move in a frame.
TEST(Gait, SpeedChangeBlendsWithoutJumps) {
  Scene scene = mode_scene(int(swim::SwimMode::carangiform));
  GaitChange burst;
  burst.time = 1.0, burst.blend = 0.5, burst.gait = scene.fish.rig.swim.gait, burst.speed = 3.0;
  burst.frequency = swim::frequency_for_speed(burst.gait, burst.speed);
  scene.fish.rig.swim.changes = {burst};
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  std::vector<double> jump;
  double last_phase = -1;
  FishPose prev = pose_at(rig, 0.0);
  for (int frame = 1; frame <= 72; ++frame) {
    const SwimState s = state_at(rig, frame);
    EXPECT_GT(s.phase, last_phase);
    last_phase = s.phase;
    const FishPose pose = pose_at(rig, s);
    double d = 0;
    for (std::size_t i = 0; i < pose.positions.size(); ++i)
      d = std::max(d, double(distance(pose.positions[i], prev.positions[i])));
    jump.push_back(d);
    prev = pose;
  }
  EXPECT_NEAR(state_at(rig, 72).frequency, burst.frequency, 1e-12);
  const double before = *std::max_element(jump.begin(), jump.begin() + 23);  // frames 1-23: 1 L/s
  const double after = *std::max_element(jump.begin() + 36, jump.end());     // from 1.5 s: 3 L/s
  EXPECT_GT(after, 1.5 * before);                                            // the faster swim moves more per frame...
  for (std::size_t k = 23; k < 36; ++k)
    EXPECT_LE(jump[k], 1.05 * after) << "frame " << k + 1;  // ...and the blend never more
}

// A fish on a closed circular path: its snout on the path, its body bent
// into the turn (the spine on the circle), its length kept.
TEST(Gait, FollowsACurvedPathBentIntoTheTurn) {
  Scene scene = mode_scene(int(swim::SwimMode::carangiform));
  FishDesc& d = scene.fish;
  d.rig.swim.gait.wave.tail_amplitude = 0;  // no body wave: the bend is the path's alone
  const double radius = 1.5;
  for (int k = 0; k < 12; ++k)
    d.rig.path.push_back(
        {radius * std::cos(2 * std::numbers::pi * k / 12), 0, radius * std::sin(2 * std::numbers::pi * k / 12)});
  d.rig.path_closed = true;
  d.rig.swim.travel = true;
  const swim::Rig rig = make_scene_fish(d).rig;
  const auto edges = unique_edges(rig.model.mesh);
  for (int frame : {0, 30, 100}) {
    const SwimState s = state_at(rig, frame);
    EXPECT_NEAR(s.distance, frame / 24.0 * d.rig.swim.speed * d.length, 1e-9);
    const FishPose pose = pose_at(rig, s);
    const PoseStats st = measure_pose(rig, pose, edges);
    EXPECT_LT(std::abs(st.body_length / st.rest_body_length - 1), 0.005) << frame;
    // The spine lies on the circle, front to back, within 1 % of the radius.
    for (double t : {0.1, 0.5, 0.9}) {
      const Vec3f p = deform::eval_sampled(pose.samples, t * pose.samples.last_station()).origin;
      EXPECT_NEAR(std::hypot(p.x, p.z), radius, 0.01 * radius) << "frame " << frame << " at " << t;
    }
    EXPECT_NEAR(distance(to_double(deform::eval_sampled(pose.samples, 0).origin), rig.path->position(s.distance)), 0,
                0.01 * d.length);
  }
}

// Feathering: broadside (untwisted) at mid-power stroke, edge-on at mid-recovery; a negative amplitude swaps them.
TEST(Gait, FeatheringTurnsThePectoralFinOnTheRecoveryStroke) {
  FishDesc d;
  d.rings = 48, d.ring_vertices = 16;
  d.rig.swim.gait.fins.feather_deg = 60;
  const swim::Rig rig = make_scene_fish(d).rig;
  ASSERT_FALSE(rig.fins.empty());
  const FinRig& fin = rig.fins.front();
  auto twist = [&](double feather, double psi) {
    swim::FinGait g;
    g.feather_deg = feather;
    const deform::ControlAxis a = move_fin(fin, g, psi, 0);
    const Vec3d e2 = a.sub_axes.back().e2, r2 = fin.rest_axis.sub_axes.back().e2;
    return std::acos(std::clamp(dot(e2, r2), -1.0, 1.0)) * 180 / std::numbers::pi;
  };
  EXPECT_NEAR(twist(60, 0), 0, 1e-4);                  // mid-power: broadside
  EXPECT_NEAR(twist(60, std::numbers::pi), 60, 1e-4);  // mid-recovery: turned
  EXPECT_NEAR(twist(-60, 0), 60, 1e-4);                // reversed: swims backward
  EXPECT_NEAR(twist(-60, std::numbers::pi), 0, 1e-4);
}

// The median fins' wave runs back along the base as the phase grows.
TEST(Gait, MedianFinWaveTravelsTowardTheTail) {
  FishDesc d;
  d.rings = 48, d.ring_vertices = 16;
  d.rig.swim.gait.fins.median_wave_deg = 30;
  d.rig.swim.gait.fins.median_wavelength = 0.5;
  const swim::Rig rig = make_scene_fish(d).rig;
  const FinRig* dorsal = nullptr;
  for (const FinRig& f : rig.fins)
    if (f.axis.kind == fish::FinKind::dorsal) dorsal = &f;
  ASSERT_NE(dorsal, nullptr);
  auto crest = [&](double psi) {  // where along the base the rays lean furthest
    const deform::ControlAxis a = move_fin(*dorsal, rig.spec.swim.gait.fins, psi, 0);
    std::size_t best = 0;
    double lean = -2;
    for (std::size_t i = 0; i < a.sub_axes.size(); ++i) {
      const double l = dot(a.sub_axes[i].e2, dorsal->rest_axis.sub_axes[i].e3);
      if (l > lean) lean = l, best = i;
    }
    return best;
  };
  EXPECT_LT(crest(0.0), crest(1.2));
}

// The caudal fin's trailing edge lags the tail: bent against the way the tail moves.
TEST(Gait, CaudalFinFlexesAgainstTheTailsMotion) {
  FishDesc d;
  d.rings = 48, d.ring_vertices = 16;
  d.rig.swim.gait.fins.caudal_flex_deg = 20;
  FishDesc stiff = d;
  stiff.rig.swim.gait.fins.caudal_flex_deg = 0;
  stiff.fin_source = FinSource::none;
  const swim::Rig rig = make_scene_fish(d).rig, rigid = make_scene_fish(stiff).rig;
  const double tail_phase = 2 * std::numbers::pi / d.rig.swim.gait.wave.wavelength;
  for (double phase : {0.3, 1.9, 4.0}) {
    // The tail tip's lateral velocity: h(1) = A sin(2π/λ - phase).
    const double velocity = -std::cos(tail_phase - phase);
    if (std::abs(velocity) < 0.3) continue;
    const FishPose a = pose_at_phase(rig, phase), b = pose_at_phase(rigid, phase);
    const std::vector<std::uint32_t> caudal = fish::part_vertices(rig.model.mesh, "caudal_fin");
    std::uint32_t trailing = caudal.front();
    for (std::uint32_t i : caudal)
      if (rig.model.mesh.positions[i].x > rig.model.mesh.positions[trailing].x) trailing = i;
    const double bend = a.positions[trailing].z - b.positions[trailing].z;
    EXPECT_LT(bend * velocity, 0) << "phase " << phase;
  }
}

TEST(Gait, FinRegionsSelectByPartBoxSphereAndHalfSpace) {
  FishDesc d;
  d.rings = 48, d.ring_vertices = 16;
  d.fin_source = FinSource::regions;
  d.rig.swim.gait.fins.row_deg = 20;
  fish::FinRegion left{.name = "left", .kind = fish::FinKind::pectoral, .part = "pectoral_fin_left"};
  fish::FinRegion box{.name = "box", .kind = fish::FinKind::pectoral, .part = "pectoral_fin_right"};
  box.box = std::pair{Vec3f{-1, -1, -1}, Vec3f{1, 1, 0}};
  fish::FinRegion half = box;
  half.name = "half", half.box.reset();
  half.half_space = std::pair{Vec3f{0, 0, 0}, Vec3f{0, 0, -1}};
  d.fin_regions = {left, box, half};
  const swim::Rig rig = make_scene_fish(d).rig;
  ASSERT_EQ(rig.fin_axes.size(), 3u);
  EXPECT_EQ(rig.fin_axes[0].side, 1.0f);
  EXPECT_EQ(rig.fin_axes[1].side, -1.0f);
  EXPECT_EQ(rig.fin_axes[1].vertices, rig.fin_axes[2].vertices);  // the right fin either way
  fish::FinRegion nothing{.name = "nothing"};
  nothing.sphere = std::pair{Vec3f{5, 5, 5}, 0.1f};
  d.fin_regions = {nothing};
  EXPECT_THROW(make_scene_fish(d), SceneError);
}

// Each shipped swim says on its "Measured by finray stats" line what stats
// measures of it; the line must stay true, and a scene with a body wave
// must carry the wavelength its gait asks within 10 %.
TEST(Gait, EveryShippedSceneSaysWhatItMeasures) {
  const std::filesystem::path scenes = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes";
  std::vector<std::filesystem::path> files;
  for (const auto& dir : {scenes, scenes / "modes"})
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".json") files.push_back(e.path());
  ASSERT_GE(files.size(), 16u);
  const std::regex wave(
      R"(// Measured by finray stats: wavelength ([0-9.]+) L \(the gait asks ([0-9.]+)\), tail amplitude ([0-9.]+) L, ([0-9.]+) beats)");
  const std::regex none(
      R"(// Measured by finray stats: no body wave \([a-z ]+\), tail amplitude ([0-9.]+) L, ([0-9.]+) beats)");
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    std::smatch m;
    const bool waves = std::regex_search(text, m, wave);
    ASSERT_TRUE(waves || std::regex_search(text, m, none)) << file << " has no \"Measured by finray stats\" line";
    const swim::Rig rig = make_scene_fish(load_scene(file).fish).rig;
    const swim::GaitStats g = swim::measure_gait(rig, swim::state_at(rig, 0));
    const std::size_t a = waves ? 3 : 1;
    EXPECT_NEAR(g.tail_amplitude, std::stod(m[a]), 0.0006) << file;
    EXPECT_NEAR(g.tail_beat_hz, std::stod(m[a + 1]), 0.006) << file;
    if (!waves) {
      EXPECT_EQ(g.wavelength, 0) << file;
      continue;
    }
    EXPECT_NEAR(g.wavelength, std::stod(m[1]), 0.006) << file;
    EXPECT_NEAR(rig.spec.swim.gait.wave.wavelength, std::stod(m[2]), 0.006) << file;
    EXPECT_LT(std::abs(g.wavelength / rig.spec.swim.gait.wave.wavelength - 1), 0.10) << file;
  }
}

}  // namespace
}  // namespace finray::app
