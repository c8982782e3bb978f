// Building a fish from a 2,048-pixel photograph (the barramundi's,
// scenes/photo): the target is at most 2 s (issue 33). Decoding the JPEG is
// the baseline measured beside it, the work any tool pays before its own.
#include <benchmark/benchmark.h>

#include "app/scene/photo_source.h"

namespace {

using namespace finray;

const std::filesystem::path kPhoto = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";

void BM_DecodePhoto(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(app::read_photo(kPhoto));
}

void BM_FishFromPhoto(benchmark::State& state) {
  const fish::PhotoImage photo = app::read_photo(kPhoto);
  for (auto _ : state) benchmark::DoNotOptimize(fish::make_photo_fish(photo, {.length = 0.6f}));
  state.counters["pixels"] = double(photo.width) * photo.height;
}

BENCHMARK(BM_DecodePhoto)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FishFromPhoto)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
