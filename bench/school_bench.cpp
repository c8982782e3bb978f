// The school simulation's cost per step by fish count (issue target: 10,000
// fish in at most 10 ms a step). The fish start in a box at about 1.5 BL³
// each and form a school over the default warmup (6 s) and history (2 s),
// then swim one second more; the time is averaged over all those steps, most
// of them in the formed school, which is denser than the start.
#include <benchmark/benchmark.h>

#include <cmath>

#include "swim/school.h"

namespace {

using namespace finray;

// The fish of one length, or (`mixed`) of lengths from 0.8 to 1.2 m, as a
// school's length_spread or its kinds make them, each as slender.
void school_step(benchmark::State& state, bool mixed) {
  const auto n = std::size_t(state.range(0));
  swim::SchoolSpec spec;
  spec.bodies.assign(n, {1.0, 0.12});
  if (mixed)
    for (std::size_t i = 0; i < n; ++i) {
      const double scale = 0.8 + 0.4 * double(i % 7) / 6;
      spec.bodies[i] = {scale, 0.12 * scale};
    }
  const double side = std::cbrt(1.5 * double(n));
  spec.start.size = {side, 0.5 * side, side};
  const double end = 1.0;
  const double steps = std::ceil((spec.warmup + spec.history) / spec.step) + std::ceil(end / spec.step) + 1;
  for (auto _ : state) benchmark::DoNotOptimize(swim::simulate_school(spec, end));
  state.counters["fish"] = double(n);
  // Seconds a step (printed with an SI prefix: 9.5m is 9.5 ms).
  state.counters["s_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SchoolStep(benchmark::State& state) { school_step(state, false); }
void BM_SchoolStepMixedLengths(benchmark::State& state) { school_step(state, true); }

BENCHMARK(BM_SchoolStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SchoolStepMixedLengths)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
