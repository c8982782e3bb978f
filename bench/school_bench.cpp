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

void BM_SchoolStep(benchmark::State& state) {
  const auto n = std::size_t(state.range(0));
  swim::SchoolSpec spec;
  spec.bodies.assign(n, {1.0, 0.12});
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

BENCHMARK(BM_SchoolStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
