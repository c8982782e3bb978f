#include "app/render_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "app/fish_rig.h"
#include "app/json_reader.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::filesystem::path frame_path(const std::filesystem::path& dir, int frame, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.%s", frame, extension);
  return dir / name;
}

void render_frames(const Scene& scene, const std::vector<int>& frames, int threads,
                   const std::function<void(const FrameReport&)>& on_frame) {
  const FishRig rig = make_fish_rig(scene.fish);
  render::Renderer renderer(threads);
  renderer.set_materials(rig.model.materials);
  const std::uint32_t fish = renderer.add_mesh(rig.model.mesh, /*deformable=*/true);
  std::filesystem::create_directories(scene.output_dir);

  FishPose pose;
  for (int frame : frames) {
    FrameReport report;
    report.frame = frame;
    auto t = std::chrono::steady_clock::now();
    pose_fish(rig, swim_phase(scene.fish, frame, scene.frame_rate), pose);
    report.deform_ms = ms_since(t);

    t = std::chrono::steady_clock::now();
    renderer.update_mesh(fish, pose.positions, pose.normals);
    renderer.commit();
    report.bvh_ms = ms_since(t);

    t = std::chrono::steady_clock::now();
    const render::Image image =
        renderer.render(scene.camera, scene.lights, scene.settings, std::uint32_t(frame), &report.stats);
    report.render_ms = ms_since(t);

    t = std::chrono::steady_clock::now();
    if (scene.format != OutputFormat::exr) {
      report.files.push_back(frame_path(scene.output_dir, frame, "png"));
      render::write_png(report.files.back(), image, scene.exposure);
    }
    if (scene.format != OutputFormat::png) {
      report.files.push_back(frame_path(scene.output_dir, frame, "exr"));
      render::write_exr(report.files.back(), image);
    }
    report.write_ms = ms_since(t);
    on_frame(report);
  }
}

}  // namespace finray::app

namespace finray::app {

std::vector<int> parse_frame_list(const std::string& spec, int frame_count) {
  auto fail = [&](const std::string& why) -> void {
    throw SceneError("--frames \"" + spec + "\": " + why);
  };
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) fail("\"" + s + "\" is not a frame number");
    if (s.size() > 9) fail("\"" + s + "\" is too large");
    return std::stoi(s);
  };
  std::vector<int> frames;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    std::string item = spec.substr(start, comma - start);
    start = comma + 1;
    int step = 1;
    if (const auto colon = item.find(':'); colon != std::string::npos) {
      step = number(item.substr(colon + 1));
      if (step < 1) fail("the step must be at least 1");
      item = item.substr(0, colon);
    }
    int a, b;
    if (const auto dash = item.find('-'); dash != std::string::npos) {
      a = number(item.substr(0, dash));
      b = number(item.substr(dash + 1));
      if (b < a) fail("range " + item + " runs backwards");
    } else {
      a = b = number(item);
    }
    if (b >= frame_count)
      fail("frame " + std::to_string(b) + " is past the shot's last frame " + std::to_string(frame_count - 1));
    for (int f = a; f <= b; f += step) frames.push_back(f);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

std::vector<int> frames_to_render(const std::string& spec, int frame_count) {
  if (!spec.empty()) return parse_frame_list(spec, frame_count);
  std::vector<int> all(std::size_t(std::max(0, frame_count)));
  for (int f = 0; f < frame_count; ++f) all[std::size_t(f)] = f;
  return all;
}

}  // namespace finray::app
