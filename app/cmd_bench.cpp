// finray bench deform: bind and per-frame deform throughput on a procedural
// fish of a given size, the median of repeated runs.
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/fish_rig.h"
#include "app/json_reader.h"
#include "app/ply.h"

namespace finray::app {
namespace {

template <class F>
double median_seconds(int repeats, F&& work) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work(r);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int run_bench_deform(const BenchDeformArgs& args) {
  if (args.vertices < 1000) throw SceneError("--vertices must be at least 1000");
  if (args.repeats < 1) throw SceneError("--repeats must be at least 1");
  std::unique_ptr<tbb::global_control> limit;
  if (args.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);

  // The body has rings x rings/2 vertices; the fins add a few percent.
  FishDesc desc;
  desc.rings = std::max(8, int(std::lround(std::sqrt(2.0 * args.vertices))));
  desc.ring_vertices = std::max(8, desc.rings / 2);
  FishRig rig = make_fish_rig(desc);
  const Mesh& mesh = rig.model.mesh;
  const double n = double(mesh.positions.size());
  if (!args.write_mesh.empty()) write_ply(args.write_mesh, mesh);

  const double bind_s = median_seconds(args.repeats, [&](int) {
    rig.binding = deform::bind_to_axis(rig.rest_samples, mesh.positions);
  });
  FishPose pose;
  pose_fish(rig, steady_state(desc, 0), pose);  // warm: allocate the output once, as a render loop does
  const double deform_s = median_seconds(args.repeats, [&](int r) { pose_fish(rig, steady_state(desc, 0.4 * (r + 1)), pose); });

  // Positions alone, on the last pose's axis: the kernel without the normals' share.
  const double positions_s = median_seconds(args.repeats, [&](int) {
    deform::deform_positions(pose.samples, rig.binding, mesh.positions, pose.positions);
  });

  const int threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const nlohmann::json out = {{"vertices", mesh.positions.size()},
                              {"threads", threads},
                              {"repeats", args.repeats},
                              {"bind_ms", bind_s * 1e3},
                              {"deform_ms", deform_s * 1e3},
                              {"bind_mverts_per_s", n / bind_s / 1e6},
                              {"deform_mverts_per_s", n / deform_s / 1e6},
                              {"deform_positions_mverts_per_s", n / positions_s / 1e6},
                              {"binding_bytes_per_vertex", sizeof(deform::BoundVertex)}};
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("%zu vertices, %d threads, median of %d runs\n", mesh.positions.size(), threads, args.repeats);
    std::printf("  bind    %8.2f ms  %8.1f Mvertices/s\n", bind_s * 1e3, n / bind_s / 1e6);
    std::printf("  deform  %8.2f ms  %8.1f Mvertices/s  (the whole frame: gait, axis, positions and normals)\n",
                deform_s * 1e3, n / deform_s / 1e6);
    std::printf("  deform  %8.2f ms  %8.1f Mvertices/s  (positions only)\n", positions_s * 1e3, n / positions_s / 1e6);
  }
  return 0;
}

}  // namespace finray::app
