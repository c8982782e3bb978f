// The school simulation's cost per step by fish count (issue target: 10,000
// fish in at most 10 ms a step). Each run starts the fish in a box at about
// 1.5 BL³ each, as a formed school is, and simulates 48 steps (one second).
#include <benchmark/benchmark.h>

#include <cmath>

#include "swim/school.h"

namespace {

using namespace finray;

void BM_SchoolStep(benchmark::State& state) {
  const auto n = std::size_t(state.range(0));
  swim::SchoolSpec spec;
  spec.bodies.assign(n, {1.0, 0.12});
  const double side = std::cbrt(1.5 * double(n));
  spec.start.size = {side, 0.5 * side, side};
  spec.warmup = 0, spec.history = 0;
  constexpr int kSteps = 48;
  const double end = (kSteps - 1) * spec.step;
  for (auto _ : state) benchmark::DoNotOptimize(swim::simulate_school(spec, end));
  state.counters["fish"] = double(n);
  // Seconds a step (printed with an SI prefix: 9.5m is 9.5 ms).
  state.counters["s_per_step"] =
      benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_SchoolStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
