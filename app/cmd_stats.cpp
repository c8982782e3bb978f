// finray stats: how well the swimming body keeps its shape, frame by frame.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/commands.h"
#include "app/render_job.h"
#include "app/stats.h"

namespace finray::app {

int run_stats(const StatsArgs& args) {
  const Scene scene = load_scene(args.scene);
  const std::vector<int> frames = frames_to_render(args.frames, scene.frame_count);
  const FishRig rig = make_fish_rig(scene.fish);
  const auto edges = unique_edges(rig.model.mesh);
  const char* mode = scene.fish.preserve_length == LengthPreservation::none            ? "none"
                     : scene.fish.preserve_length == LengthPreservation::control_edges ? "control_edges"
                                                                                       : "arc_length";
  nlohmann::json out = {{"scene", args.scene}, {"preserve_length", mode}, {"frames", nlohmann::json::array()}};
  double worst_length = 0, worst_stretch = 0, worst_edge = 0;
  if (!args.json)
    std::printf("%6s %12s %12s %9s %14s %14s %9s\n", "frame", "rest_length", "body_length", "change", "edge_stretch",
                "control_edge", "excluded");
  for (int frame : frames) {
    const PoseStats s = measure_pose(rig, pose_fish(rig, swim_phase(scene.fish, frame, scene.frame_rate)), edges);
    const double change = s.body_length / s.rest_body_length - 1;
    worst_length = std::max(worst_length, std::abs(change));
    worst_stretch = std::max(worst_stretch, s.edge_stretch_rms);
    worst_edge = std::max(worst_edge, s.control_edge_error_max);
    if (args.json) {
      out["frames"].push_back({{"frame", frame},
                               {"rest_body_length", s.rest_body_length},
                               {"body_length", s.body_length},
                               {"edge_stretch_rms", s.edge_stretch_rms},
                               {"control_edge_error_max", s.control_edge_error_max},
                               {"excluded_vertices", s.excluded_vertices},
                               {"bound_vertices", s.bound_vertices}});
    } else {
      std::printf("%6d %12.6f %12.6f %+8.3f%% %14.3e %14.3e %9zu\n", frame, s.rest_body_length, s.body_length,
                  100 * change, s.edge_stretch_rms, s.control_edge_error_max, s.excluded_vertices);
    }
  }
  out["summary"] = {{"body_length_change_max", worst_length},
                    {"edge_stretch_rms_max", worst_stretch},
                    {"control_edge_error_max", worst_edge}};
  if (args.json)
    std::cout << out.dump(2) << "\n";
  else
    std::printf("max |body length change| %.3f%%, max edge stretch RMS %.3e, max control edge error %.3e\n",
                100 * worst_length, worst_stretch, worst_edge);
  return 0;
}

}  // namespace finray::app
