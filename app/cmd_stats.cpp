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
  nlohmann::json out = {{"scene", args.scene}, {"preserve_length", name_of(scene.fish.preserve_length)}, {"frames", nlohmann::json::array()}};
  double worst_length = 0, worst_stretch = 0, worst_edge = 0, worst_root = 0;
  double tail_lo = 1e9, tail_hi = -1e9, head_lo = 1e9, head_hi = -1e9;
  // The body alone carries the fins in this rig: the reference for the fins' own motion.
  FishRig still = rig;
  still.fins.clear();
  if (!args.json)
    std::printf("%6s %12s %12s %9s %14s %14s %9s %11s %11s\n", "frame", "rest_length", "body_length", "change",
                "edge_stretch", "control_edge", "excluded", "tail_offset", "fin_root");
  FishPose pose, still_pose;
  for (int frame : frames) {
    const double phase = swim_phase(scene.fish, frame, scene.frame_rate);
    pose_fish(rig, phase, pose);
    const PoseStats s = measure_pose(rig, pose, edges);
    FinStats f;
    if (!rig.fins.empty()) {
      pose_fish(still, phase, still_pose);
      f = measure_fins(rig, pose, still_pose);
    }
    const double change = s.body_length / s.rest_body_length - 1;
    worst_length = std::max(worst_length, std::abs(change));
    worst_stretch = std::max(worst_stretch, s.edge_stretch_rms);
    worst_edge = std::max(worst_edge, s.control_edge_error_max);
    worst_root = std::max(worst_root, f.fin_root_max_displacement);
    tail_lo = std::min(tail_lo, s.tail_offset), tail_hi = std::max(tail_hi, s.tail_offset);
    head_lo = std::min(head_lo, s.head_offset), head_hi = std::max(head_hi, s.head_offset);
    if (args.json) {
      out["frames"].push_back({{"frame", frame},
                               {"rest_body_length", s.rest_body_length},
                               {"body_length", s.body_length},
                               {"edge_stretch_rms", s.edge_stretch_rms},
                               {"control_edge_error_max", s.control_edge_error_max},
                               {"excluded_vertices", s.excluded_vertices},
                               {"bound_vertices", s.bound_vertices},
                               {"head_offset", s.head_offset},
                               {"tail_offset", s.tail_offset},
                               {"fin_root_max_displacement", f.fin_root_max_displacement},
                               {"fin_deformed_fraction", f.fin_deformed_fraction}});
    } else {
      std::printf("%6d %12.6f %12.6f %+8.3f%% %14.3e %14.3e %9zu %+11.4f %11.2e\n", frame, s.rest_body_length,
                  s.body_length, 100 * change, s.edge_stretch_rms, s.control_edge_error_max, s.excluded_vertices,
                  s.tail_offset, f.fin_root_max_displacement);
    }
  }
  // Amplitudes over the frames measured: a whole cycle when they span one.
  const double tail_amplitude = 0.5 * (tail_hi - tail_lo), head_amplitude = 0.5 * (head_hi - head_lo);
  const double f = scene.fish.wave.frequency;
  out["summary"] = {{"body_length_change_max", worst_length},
                    {"edge_stretch_rms_max", worst_stretch},
                    {"control_edge_error_max", worst_edge},
                    {"tail_amplitude", tail_amplitude},
                    {"head_amplitude", head_amplitude},
                    {"tail_beat_hz", f},
                    {"fin_root_max_displacement", worst_root}};
  // St = f A_pp / U of the tail, when the scene gives the speed and the tail beats.
  if (scene.fish.speed > 0 && tail_amplitude > 0)
    out["summary"]["strouhal"] = f * 2 * tail_amplitude / scene.fish.speed;
  if (args.json)
    std::cout << out.dump(2) << "\n";
  else
    std::printf("max |body length change| %.3f%%, max edge stretch RMS %.3e, max control edge error %.3e\n"
                "tail amplitude %.4f L, head amplitude %.4f L, tail beat %.3f Hz, fin roots moved at most %.2e m\n",
                100 * worst_length, worst_stretch, worst_edge, tail_amplitude, head_amplitude, f, worst_root);
  return 0;
}

}  // namespace finray::app
