// Throughput of binding and deforming the procedural tuna, by mesh size.
#include <benchmark/benchmark.h>

#include <numbers>

#include "deform/bind.h"
#include "deform/body_wave.h"
#include "deform/distance.h"
#include "deform/sampled_axis.h"
#include "fish/species.h"

namespace {

using namespace finray;

struct Rig {
  fish::FishModel model;
  deform::ControlAxis axis;
  deform::SampledAxis samples;
};

Rig make_rig(int rings) {
  Rig r{fish::make_tuna({1.0f, rings, rings / 2}), {}};
  const auto basis = deform::make_bspline_basis(5, 3);
  std::vector<Vec3d> pts;
  for (double g : deform::greville_abscissae(basis))
    pts.push_back(lerp(to_double(r.model.axis_start), to_double(r.model.axis_end), g));
  r.axis = deform::make_control_axis(pts);
  r.samples = deform::sample_axis(r.axis);
  return r;
}

void BM_Bind(benchmark::State& state) {
  const Rig r = make_rig(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(deform::bind_to_axis(r.samples, r.model.mesh.positions));
  state.SetItemsProcessed(state.iterations() * std::int64_t(r.model.mesh.positions.size()));
  state.counters["vertices"] = double(r.model.mesh.positions.size());
}

void BM_Deform(benchmark::State& state) {
  const Rig r = make_rig(int(state.range(0)));
  const deform::Binding b = deform::bind_to_axis(r.samples, r.model.mesh.positions);
  const Mesh& m = r.model.mesh;
  std::vector<Vec3f> p(m.positions.size()), n(m.positions.size());
  double phase = 0;
  for (auto _ : state) {
    phase += 0.1;
    auto targets = deform::body_wave_targets(r.axis, {}, phase, 1.0);
    targets = deform::preserve_distances(r.axis.points, targets, 0);
    const auto moved = deform::remake_control_axis(r.axis, targets);
    const auto moved_samples = deform::sample_axis_like(r.samples, moved);
    deform::deform_mesh(r.samples, moved_samples, b, m.positions, m.normals, p, n);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(r.model.mesh.positions.size()));
  state.counters["vertices"] = double(r.model.mesh.positions.size());
}

// The swimming axis' control points as a posed fish gets them (swim::axis_on_path):
// the default rig's 5 points, the tail reaching its amplitude at the rest spine's length,
// the rest axis measured once as a rig does.
void BM_SwimAxis(benchmark::State& state) {
  const Rig r = make_rig(40);
  const deform::SwimRest rest = deform::measure_swim_rest(r.axis, deform::axis_length(r.axis));
  const deform::BodyWave wave{.tail_amplitude = 0.15, .wavelength = 1.1};
  double phase = 0;
  for (auto _ : state) {
    phase += 0.1;
    benchmark::DoNotOptimize(
        deform::swim_axis_points(r.axis, rest, wave, phase, 1.0, deform::AxisWalk::reach_tail).data());
  }
}

BENCHMARK(BM_SwimAxis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bind)->Arg(40)->Arg(160)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Deform)->Arg(40)->Arg(160)->Arg(640)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
