// finray stats: how the swimming body keeps its shape, and what its gait
// measures, frame by frame.
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/commands/commands.h"
#include "app/shot/scene_school.h"
#include "swim/school_swim.h"
#include "app/jobs/frame_list.h"
#include "app/jobs/render_job.h"
#include "app/shot/scene_fish.h"
#include "app/commands/shot_data.h"
#include "swim/measure.h"
#include "swim/track.h"

namespace finray::app {

namespace {

// The Strouhal number is undefined for a fish that swims in place (no
// speed) or does not beat: null in JSON, "-" in the table.
nlohmann::json strouhal_json(const swim::GaitStats& g) {
  return g.strouhal > 0 ? nlohmann::json(g.strouhal) : nlohmann::json(nullptr);
}
std::string strouhal_text(double strouhal) {
  if (!(strouhal > 0)) return "-";
  char s[16];
  std::snprintf(s, sizeof s, "%.3f", strouhal);
  return s;
}

}  // namespace

nlohmann::json shot_stats(const std::string& scene_name, const swim::Rig& rig, const std::vector<int>& frames) {
  const auto edges = swim::unique_edges(rig.model.mesh);
  nlohmann::json out = {{"scene", scene_name},
                        {"preserve_length", name_in(kLengthPreservations, rig.spec.preserve_length)},
                        {"frames", nlohmann::json::array()}};
  double worst_length = 0, worst_stretch = 0, worst_edge = 0, worst_root = 0, worst_fraction = 0;
  double last_phase = -1e300, track_sum = 0, worst_track = 0;
  bool phase_monotonic = true;
  // The body alone carries the fins in this rig: the reference for the fins' own motion.
  swim::Rig still = rig;
  still.fins.clear();
  swim::FishPose pose, still_pose;
  swim::GaitStats first;
  for (int frame : frames) {
    const swim::SwimState state = swim::state_at(rig, frame);
    phase_monotonic = phase_monotonic && state.phase >= last_phase;
    last_phase = state.phase;
    swim::pose_into(rig, state, pose);
    const swim::PoseStats s = swim::measure_pose(rig, pose, edges);
    const swim::GaitStats g = swim::measure_gait(rig, state);
    if (frame == frames.front()) first = g;
    swim::FinStats f;
    if (!rig.fins.empty()) {
      swim::pose_into(still, state, still_pose);
      f = swim::measure_fins(rig, pose, still_pose);
    }
    worst_length = std::max(worst_length, std::abs(s.body_length / s.rest_body_length - 1));
    worst_stretch = std::max(worst_stretch, s.edge_stretch_rms);
    worst_edge = std::max(worst_edge, s.control_edge_error_max);
    worst_root = std::max(worst_root, f.fin_root_max_displacement);
    worst_fraction = std::max(worst_fraction, f.fin_deformed_fraction);
    nlohmann::json row = {{"frame", frame},
                          {"time", state.time},
                          {"phase", state.phase},
                          {"speed", state.speed},
                          {"rest_body_length", s.rest_body_length},
                          {"body_length", s.body_length},
                          {"edge_stretch_rms", s.edge_stretch_rms},
                          {"control_edge_error_max", s.control_edge_error_max},
                          {"excluded_vertices", s.excluded_vertices},
                          {"bound_vertices", s.bound_vertices},
                          {"tail_amplitude", g.tail_amplitude},
                          {"head_amplitude", g.head_amplitude},
                          {"wavelength", g.wavelength},
                          {"tail_beat_hz", g.tail_beat_hz},
                          {"strouhal", strouhal_json(g)},
                          {"fin_root_max_displacement", f.fin_root_max_displacement},
                          {"fin_deformed_fraction", f.fin_deformed_fraction}};
    // Offsets from the rest pose mean something only for a fish that stays put.
    if (!rig.path && !rig.replay) row["head_offset"] = s.head_offset, row["tail_offset"] = s.tail_offset;
    if (rig.replay) {
      const double e = swim::replay_error(rig, pose, state.time);
      row["track_error"] = e;
      track_sum += e * e, worst_track = std::max(worst_track, e);
    }
    out["frames"].push_back(row);
  }
  out["summary"] = {{"body_length_change_max", worst_length},       {"edge_stretch_rms_max", worst_stretch},
                    {"control_edge_error_max", worst_edge},         {"tail_amplitude", first.tail_amplitude},
                    {"head_amplitude", first.head_amplitude},       {"wavelength", first.wavelength},
                    {"tail_beat_hz", first.tail_beat_hz},           {"strouhal", strouhal_json(first)},
                    {"amplitude_profile", first.amplitude_profile}, {"fin_root_max_displacement", worst_root},
                    {"fin_deformed_fraction_max", worst_fraction},  {"phase_never_decreases", phase_monotonic},
                    {"wavelength_asked", rig.spec.swim.gait.wave.wavelength}};
  if (rig.replay) {
    out["summary"]["track_error_rms"] = std::sqrt(track_sum / double(frames.size()));
    out["summary"]["track_error_max"] = worst_track;
  }
  return out;
}

// The school's statistics per frame (docs/schools.md).
nlohmann::json school_json(const Scene& scene, const swim::Rig& rig, const std::vector<int>& frames) {
  const SceneSchool school = make_scene_school(scene, rig);
  nlohmann::json rows = nlohmann::json::array();
  double low = 1e300, high = 0, length = 0;
  for (const swim::SchoolBody& b : school.spec.bodies) length += b.length / double(school.spec.bodies.size());
  for (int frame : frames) {
    const double time = frame / scene.frame_rate;
    const std::size_t step = std::size_t(std::lround((time - school.tracks.time_of(0)) / school.tracks.step()));
    const swim::SchoolStats s =
        swim::school_stats(school.spec, school.tracks, std::min(step, school.tracks.steps() - 1));
    std::vector<std::vector<Vec3f>> bodies(school.kind.size());
    std::vector<double> frequency(school.kind.size());
    tbb::parallel_for(std::size_t(0), school.kind.size(), [&](std::size_t i) {  // each fish on its own
      const swim::Rig& kind = school.rigs[school.kind[i]];
      swim::FishPose pose;
      pose_school_fish(school, i, time, pose);
      bodies[i] = std::move(pose.positions);
      frequency[i] = swim::school_state(kind, school.tracks, school.swimmers[i], time).frequency;
    });
    for (const double f : frequency) low = std::min(low, f), high = std::max(high, f);
    rows.push_back({{"frame", frame},
                    {"polarisation", s.polarisation},
                    {"nearest_neighbour_mean_bl", s.nearest_mean_bl},
                    {"nearest_neighbour_min_bl", s.nearest_min_bl},
                    {"capsule_gap_min", s.capsule_gap_min},
                    // vertex to vertex, looked for within a tenth of a body length
                    {"body_gap_min", swim::closest_between_bodies(bodies, 0.1 * length)},
                    {"group_speed", s.group_speed},
                    {"mean_speed", s.mean_speed},
                    {"milling", s.milling}});
  }
  return {{"fish", school.kind.size()}, {"frames", rows}, {"tail_beat_hz", {low, high}}};
}

int run_stats(const StatsArgs& args) {
  const Scene scene = load_scene(args.scene);
  const std::vector<int> frames = frames_to_render(args.frames, scene.frame_count);
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  if (scene.school) {
    const nlohmann::json out = school_json(scene, rig, frames);
    if (args.json) {
      std::cout << out.dump(2) << "\n";
      return 0;
    }
    std::printf("%6s %12s %10s %10s %12s %12s %11s %8s\n", "frame", "polarisation", "nnd_bl", "nnd_min_bl",
                "capsule_gap", "body_gap", "group_m/s", "milling");
    for (const nlohmann::json& r : out["frames"])
      std::printf("%6d %12.3f %10.3f %10.3f %12.4f %12.4f %11.3f %8.3f\n", r["frame"].get<int>(),
                  r["polarisation"].get<double>(), r["nearest_neighbour_mean_bl"].get<double>(),
                  r["nearest_neighbour_min_bl"].get<double>(), r["capsule_gap_min"].get<double>(),
                  r["body_gap_min"].get<double>(), r["group_speed"].get<double>(), r["milling"].get<double>());
    std::printf("%zu fish; tail beats from %.3f to %.3f Hz\n", out["fish"].get<std::size_t>(),
                out["tail_beat_hz"][0].get<double>(), out["tail_beat_hz"][1].get<double>());
    return 0;
  }
  if (const std::optional<std::string> w = wave_warning(rig))
    std::fprintf(stderr, "%s: warning: %s\n", args.scene.c_str(), w->c_str());
  const nlohmann::json out = shot_stats(args.scene, rig, frames);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("%6s %9s %12s %9s %12s %12s %9s %9s %9s %7s %6s %11s %8s\n", "frame", "phase", "body_length", "change",
              "edge_stretch", "control_edge", "tail_amp", "head_amp", "wavelen", "beat_hz", "St", "fin_root",
              "fin_frac");
  for (const nlohmann::json& r : out["frames"]) {
    const double st = r["strouhal"].is_null() ? 0.0 : r["strouhal"].get<double>();
    std::printf("%6d %9.4f %12.6f %+8.3f%% %12.3e %12.3e %9.4f %9.4f %9.3f %7.3f %6s %11.2e %8.3f\n",
                r["frame"].get<int>(), r["phase"].get<double>(), r["body_length"].get<double>(),
                100 * (r["body_length"].get<double>() / r["rest_body_length"].get<double>() - 1),
                r["edge_stretch_rms"].get<double>(), r["control_edge_error_max"].get<double>(),
                r["tail_amplitude"].get<double>(), r["head_amplitude"].get<double>(), r["wavelength"].get<double>(),
                r["tail_beat_hz"].get<double>(), strouhal_text(st).c_str(),
                r["fin_root_max_displacement"].get<double>(), r["fin_deformed_fraction"].get<double>());
  }
  const nlohmann::json& m = out["summary"];
  const std::vector<double> profile = m["amplitude_profile"];
  const double st = m["strouhal"].is_null() ? 0.0 : m["strouhal"].get<double>();
  std::printf(
      "max |body length change| %.3f%%, max edge stretch RMS %.3e, max control edge error %.3e\n"
      "first frame's gait: tail amplitude %.4f L, head amplitude %.4f L, wavelength %.3f L (the gait asks %.3f), tail beat "
      "%.3f Hz, Strouhal %s; amplitude at 0, 1/4, 1/2, 3/4, 1 of the body %.4f %.4f %.4f %.4f %.4f L\n"
      "fin roots moved at most %.2e m; at most %.1f%% of a fin's vertices deformed\n",
      100 * m["body_length_change_max"].get<double>(), m["edge_stretch_rms_max"].get<double>(),
      m["control_edge_error_max"].get<double>(), m["tail_amplitude"].get<double>(), m["head_amplitude"].get<double>(),
      m["wavelength"].get<double>(), m["wavelength_asked"].get<double>(), m["tail_beat_hz"].get<double>(), strouhal_text(st).c_str(), profile[0], profile[1],
      profile[2], profile[3], profile[4], m["fin_root_max_displacement"].get<double>(),
      100 * m["fin_deformed_fraction_max"].get<double>());
  if (rig.replay)
    std::printf("the body from its track: %.3f%% of its length RMS over the frames, %.3f%% at most\n",
                100 * m["track_error_rms"].get<double>(), 100 * m["track_error_max"].get<double>());
  return 0;
}

}  // namespace finray::app
