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
#include <unistd.h>

#include "app/shot/camera_path.h"
#include "app/commands/commands.h"
#include "app/jobs/thread_limit.h"
#include "app/jobs/frame_list.h"
#include "app/shot/scene_fish.h"
#include "app/scene/json_reader.h"
#include "app/export/mesh_export.h"
#include "app/jobs/render_job.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double median_seconds(int repeats, F&& work) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work(r);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return median(t);
}

}  // namespace

int run_bench_deform(const BenchDeformArgs& args) {
  if (args.vertices < 1000) throw SceneError("--vertices must be at least 1000");
  if (args.repeats < 1) throw SceneError("--repeats must be at least 1");
  const ThreadLimit limit(args.threads);

  // The body has rings x rings/2 vertices; the fins add a few percent.
  FishDesc desc;
  desc.rings = std::max(8, int(std::lround(std::sqrt(2.0 * args.vertices))));
  desc.ring_vertices = std::max(8, desc.rings / 2);
  swim::Rig rig = make_scene_fish(desc).rig;
  const Mesh& mesh = rig.model.mesh;
  const double n = double(mesh.positions.size());
  if (!args.write_mesh.empty()) write_ply(args.write_mesh, mesh);

  const double bind_s =
      median_seconds(args.repeats, [&](int) { rig.binding = deform::bind_to_axis(rig.rest_samples, mesh.positions); });
  swim::FishPose pose;
  swim::pose_into(rig, swim::steady_state(desc.rig.swim, 0),
                  pose);  // warm: allocate the output once, as a render loop does
  const double deform_s = median_seconds(
      args.repeats, [&](int r) { swim::pose_into(rig, swim::steady_state(desc.rig.swim, 0.4 * (r + 1)), pose); });

  // Positions alone, on the last pose's axis: the kernel without the normals' share.
  const double positions_s = median_seconds(
      args.repeats, [&](int) { deform::deform_positions(pose.samples, rig.binding, mesh.positions, pose.positions); });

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

// finray bench render: the scene's frames through the real frame loop, timed
// part by part, then the last frame's BVH rebuilt from scratch for comparison.
namespace finray::app {

namespace {

// bench render's table for a person, from its JSON.
void print_bench_render(const nlohmann::json& out) {
  const nlohmann::json& per_frame = out["frames"];
  std::printf("%s: %dx%d, %d spp, max depth %d, %d threads\n", out["scene"].get<std::string>().c_str(),
              out["width"].get<int>(), out["height"].get<int>(), out["spp"].get<int>(), out["max_depth"].get<int>(),
              out["threads"].get<int>());
  std::printf("  frame   deform ms   bvh ms   render ms   write ms   Msamples/s\n");
  for (const auto& f : per_frame)
    std::printf("  %5d   %9.1f   %6.1f   %9.1f   %8.1f   %10.2f\n", f["frame"].get<int>(), f["deform_ms"].get<double>(),
                f["bvh_ms"].get<double>(), f["render_ms"].get<double>(), f["write_ms"].get<double>(),
                f["msamples_per_s"].get<double>());
  std::printf("  throughput %.2f Msamples/s, %.2f Mrays/s\n", out["msamples_per_s"].get<double>(),
              out["mrays_per_s"].get<double>());
  std::printf("  BVH: refit %.1f ms, rebuild %.1f ms; tracing %.2f Msamples/s refitted, %.2f rebuilt\n",
              out["bvh_refit_ms"].get<double>(), out["bvh_rebuild_ms"].get<double>(),
              out["msamples_per_s_refit"].get<double>(), out["msamples_per_s_rebuilt"].get<double>());
}

// The frames rendered and written as render would write them, each timed.
struct TimedFrames {
  nlohmann::json per_frame = nlohmann::json::array();
  double paths = 0, rays = 0, render_s = 0;
  std::vector<double> bvh_ms;
};
TimedFrames time_frames(const Scene& scene, FrameRenderer& renderer, const std::vector<int>& frames) {
  const auto tmp = std::filesystem::temp_directory_path() / ("finray_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  TimedFrames out;
  for (int frame : frames) {
    FrameReport report;
    report.frame = frame;
    const render::RenderedFrame rendered =
        renderer.render({.frame = frame, .settings = scene.settings, .extras = {.layers = true}}, report);
    const auto t = std::chrono::steady_clock::now();
    render::write_png(tmp / "frame.png", rendered.image, scene.exposure, scene.png_bits);
    render::write_exr_layers(tmp / "frame.exr", rendered.image, rendered.layers,
                             exr_attributes(scene, renderer.renderer(), report));
    report.write_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    out.paths += double(report.stats.camera_paths), out.rays += double(report.stats.rays);
    out.render_s += report.render_ms / 1e3;
    out.bvh_ms.push_back(report.bvh_ms);
    out.per_frame.push_back({{"frame", frame},
                             {"deform_ms", report.deform_ms},
                             {"bvh_ms", report.bvh_ms},
                             {"render_ms", report.render_ms},
                             {"write_ms", report.write_ms},
                             {"msamples_per_s", double(report.stats.camera_paths) / report.render_ms / 1e3}});
  }
  std::filesystem::remove_all(tmp);
  return out;
}

// The shot as a peer renderer needs it: size, camera, the first sun, the sky
// (and its mean radiance, for a peer without one), the water.
nlohmann::json peer_description(const std::string& name, const Scene& scene) {
  const int threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const render::Camera& c = scene.camera;
  const render::Sun sun = scene.lights.suns.empty() ? render::Sun{.irradiance = {}} : scene.lights.suns[0];
  const render::Sky& k = scene.lights.sky;
  const Vec3f ambient = k.horizon + ((k.zenith + k.nadir) * 0.5f - k.horizon) / 3.0f;
  auto triple = [](Vec3f v) { return nlohmann::json{v.x, v.y, v.z}; };
  nlohmann::json out = {
      {"scene", name},
      {"width", scene.settings.width},
      {"height", scene.settings.height},
      {"spp", scene.settings.spp},
      {"max_depth", scene.settings.max_depth},
      {"threads", threads},
      {"camera",
       {{"position", triple(c.position)}, {"lookat", triple(c.look_at)}, {"up", triple(c.up)}, {"fov", c.fov_deg}}},
      // For a peer without a sky: the first sun, and the sky's mean radiance
      // over the sphere (its quadratic in y averages to horizon + (mid - horizon) / 3).
      {"sun",
       {{"direction", triple(sun.direction)},
        {"irradiance", triple(sun.irradiance)},
        {"angular_diameter", sun.angular_diameter_deg}}},
      {"ambient", triple(ambient)}};
  out["sky"] = {{"zenith", triple(k.zenith)}, {"horizon", triple(k.horizon)}, {"nadir", triple(k.nadir)}};
  if (scene.water) {  // for a peer rendering the same water: its coefficients, and its surface (null: none)
    const render::Medium& m = *scene.water;
    out["water"] = {{"absorption", triple(m.absorption)},
                    {"scattering", triple(m.scattering)},
                    {"anisotropy", m.anisotropy},
                    {"surface", std::isfinite(m.region.hi.y) ? nlohmann::json(m.region.hi.y) : nlohmann::json()}};
  }
  return out;
}

}  // namespace

int run_bench_render(const BenchRenderArgs& args) {
  Scene scene = load_scene(args.scene);
  if (!args.size.empty()) override_size(scene, args.size);
  if (args.spp > 0) scene.settings.spp = args.spp;
  const std::vector<int> frames = frames_to_render(args.frames, scene.frame_count);
  const ThreadLimit limit(args.threads);
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  FrameRenderer renderer(scene, rig, args.threads);
  const TimedFrames timed = time_frames(scene, renderer, frames);
  // The last frame again through BVHs built at it (a refitted BVH can trace slower).
  FrameReport rebuilt;
  renderer.render_rebuilt({.frame = frames.back(), .settings = scene.settings, .extras = {.layers = true}}, rebuilt);

  nlohmann::json out = peer_description(args.scene, scene);
  out["msamples_per_s"] = timed.paths / timed.render_s / 1e6;
  out["mrays_per_s"] = timed.rays / timed.render_s / 1e6;
  out["frames"] = timed.per_frame;
  out["bvh_refit_ms"] = median(timed.bvh_ms);
  out["bvh_rebuild_ms"] = rebuilt.bvh_ms;
  out["msamples_per_s_refit"] = timed.per_frame.back()["msamples_per_s"].get<double>();
  out["msamples_per_s_rebuilt"] = double(rebuilt.stats.camera_paths) / rebuilt.render_ms / 1e3;
  if (args.json) std::cout << out.dump(2) << "\n";
  else print_bench_render(out);
  return 0;
}

}  // namespace finray::app
