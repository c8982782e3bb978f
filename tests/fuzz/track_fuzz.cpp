// Fuzz target for the tracking-file reader (app::parse_track) and what a
// replay does with what it read (swim::midline_stations, swim::resample):
// any text must end in fish or a SceneError naming the place (or an
// std::invalid_argument from the replay's checks), never a crash, a hang or
// another exception. Each input is read as the header finds it, then as
// each layout named, so that every reader sees every input.
// Built like scene_fuzz.cpp (replay_main.cpp, or libFuzzer by run_libfuzzer's target "track").
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "app/scene/track_file.h"
#include "swim/tracked_fish.h"

namespace {

void replay(const finray::swim::TrackedFish& fish) {
  if (fish.frames() > 100000 || fish.points > 64) return;  // the reader's work, not the replay's, is fuzzed here
  std::vector<double> times;
  for (int i = 0; i < 16; ++i) times.push_back(fish.times.front() + (fish.times.back() - fish.times.front()) * i / 15.0);
  finray::swim::TrackReport report;
  if (fish.points > 1 && fish.stations.empty()) finray::swim::midline_stations(fish);
  if (fish.times.back() > fish.times.front()) finray::swim::resample(fish, times, {}, report);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (finray::app::TrackFormat format : {finray::app::TrackFormat::automatic, finray::app::TrackFormat::keypoints,
                                          finray::app::TrackFormat::midline, finray::app::TrackFormat::tail_angles}) {
    try {
      const finray::app::TrackFile file = finray::app::parse_track(text, "fuzz/track.csv", {.format = format}, 1, {}, 24);
      for (const finray::swim::TrackedFish& fish : file.fish) replay(fish);
    } catch (const finray::app::SceneError&) {
      // The expected outcome for most inputs: a message naming the place.
    } catch (const std::invalid_argument&) {
      // Read, but not a track a fish can swim (a point never seen, one frame).
    }
  }
  return 0;
}
