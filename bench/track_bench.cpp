// Loading and fitting a tracked swim: 100,000 frames of 10 fish at 100 fps,
// six DeepLabCut keypoints each (multi-animal layout, x, y and likelihood),
// read and every fish's body axis fitted at the shot's 24 fps: the target is
// at most 2 s (issue 34). Reading the file's bytes is the baseline measured
// beside it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/shot/scene_fish.h"
#include "app/scene/track_file.h"
#include "swim/track.h"

namespace {

using namespace finray;

constexpr int kFrames = 100000, kFish = 10, kParts = 6;
constexpr double kRate = 100;

// Each fish a carangiform wave along six parts, 200 px long, in its own lane of the tank.
std::filesystem::path track_file() {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "finray_track_bench.csv";
  if (std::filesystem::exists(path)) return path;
  std::ofstream out(path);
  out << "scorer";
  for (int i = 0; i < kFish * kParts * 3; ++i) out << ",bench";
  out << "\nindividuals";
  for (int f = 0; f < kFish; ++f)
    for (int i = 0; i < kParts * 3; ++i) out << ",fish" << f;
  out << "\nbodyparts";
  for (int f = 0; f < kFish; ++f)
    for (int p = 0; p < kParts; ++p) out << ",part" << p << ",part" << p << ",part" << p;
  out << "\ncoords";
  for (int i = 0; i < kFish * kParts; ++i) out << ",x,y,likelihood";
  out << '\n';
  char cell[64];
  for (int t = 0; t < kFrames; ++t) {
    out << t;
    for (int f = 0; f < kFish; ++f)
      for (int p = 0; p < kParts; ++p) {
        const double x = p / (kParts - 1.0), phase = 2 * M_PI * (3 * t / kRate - x) + f;
        std::snprintf(cell, sizeof cell, ",%.2f,%.2f,%.3f", 100 + 200 * x + 0.5 * t / kRate, 100 + 60 * f + 20 * x * x * std::sin(phase), 0.99);
        out << cell;
      }
    out << '\n';
  }
  return path;
}

app::TrackDesc desc() { return {.file = track_file(), .units = "px", .metres_per_pixel = 0.005, .plane = app::TrackPlane::top}; }

void BM_ReadBytes(benchmark::State& state) {
  const std::filesystem::path path = track_file();
  for (auto _ : state) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    std::string text(std::size_t(in.tellg()), '\0');
    in.seekg(0);
    in.read(text.data(), std::streamsize(text.size()));
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["MB"] = double(std::filesystem::file_size(path)) / 1e6;
}

void BM_ReadTrack(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(app::read_track(desc(), 1, {}, 24));
}

// The rig the track is fitted to: a tuna with nine control points.
swim::Rig tuna() {
  app::FishDesc fish;
  fish.rings = 48, fish.ring_vertices = 16;
  fish.rig.control_points = 9;
  return app::make_scene_fish(fish).rig;
}

void fit_all(const swim::Rig& rig, const app::TrackFile& file) {
  for (const swim::TrackedFish& f : file.fish)
    benchmark::DoNotOptimize(swim::make_replay(rig, f, int(f.times.back() * 24) + 1, 24, {}));
}

void BM_Fit(benchmark::State& state) {
  const swim::Rig rig = tuna();
  const app::TrackFile file = app::read_track(desc(), 1, {}, 24);
  for (auto _ : state) fit_all(rig, file);
}

void BM_ReadAndFit(benchmark::State& state) {
  const swim::Rig rig = tuna();
  for (auto _ : state) fit_all(rig, app::read_track(desc(), 1, {}, 24));
}

BENCHMARK(BM_ReadBytes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadTrack)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_Fit)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_ReadAndFit)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
