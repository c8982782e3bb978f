// finray report: one HTML page for a shot that opens from the file system,
// with no server and no network: its frames as a flipbook (and its video),
// the fish swimming in 3D (three.js), and plots of what `finray stats`
// measures and what the render recorded.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/shot/camera_path.h"
#include "app/commands/commands.h"
#include "app/jobs/frame_list.h"
#include "app/jobs/render_job.h"
#include "app/commands/shot_data.h"
#include "core/atomic_file.h"
#include "renderer/image_io.h"
#include "report_page.h"

namespace finray::app {
namespace {

namespace fs = std::filesystem;

// three.js r147, the last release whose loaders and controls come as plain
// scripts (later ones only as ES modules, which a page opened from the file
// system cannot import): scripts/install-deps fetches it from the npm
// registry into tools/node_modules/three. FINRAY_THREE names another copy.
fs::path three_dir() {
  if (const char* env = std::getenv("FINRAY_THREE")) return env;
  return FINRAY_THREE_DIR;
}
constexpr const char* kThreeFiles[][2] = {{"build/three.min.js", "three.min.js"},
                                          {"examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
                                          {"examples/js/controls/OrbitControls.js", "OrbitControls.js"}};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            (i + 1 < bytes.size() ? std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t(std::uint8_t(bytes[i + 2])) : 0);
    out += t[n >> 18 & 63], out += t[n >> 12 & 63];
    out += i + 1 < bytes.size() ? t[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? t[n & 63] : '=';
  }
  return out;
}

// JSON inside a <script> element: "</" would end it.
std::string script_json(const nlohmann::json& j) {
  std::string s = j.dump();
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 2)) s.replace(at, 2, "<\\/");
  return s;
}

std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

// The page's data: the shot, its frames (as paths relative to the page),
// the render's times where EXR frames recorded them, the stats, the gait's
// envelope and the published ranges it is compared with.
nlohmann::json report_data(const Scene& scene, const SceneFish& fish, const fs::path& page_dir) {
  const swim::Rig& rig = fish.rig;
  std::vector<int> all(std::size_t(scene.frame_count));
  for (int i = 0; i < scene.frame_count; ++i) all[std::size_t(i)] = i;
  nlohmann::json d;
  d["scene"] = scene.path.string();
  d["fish"] = fish_name(scene.fish);
  d["frame_rate"] = scene.frame_rate;
  d["frame_count"] = scene.frame_count;
  d["stats"] = shot_stats(scene.path.string(), rig, all);
  d["frames"] = nlohmann::json::array();
  d["frame_times"] = nlohmann::json::array();
  for (int frame : all)
    for (const fs::path& p : frame_outputs(scene, frame)) {
      if (!fs::exists(p)) continue;
      if (p.extension() == ".png")
        d["frames"].push_back({{"frame", frame}, {"src", fs::relative(p, page_dir).string()}});
      if (p.extension() != ".exr") continue;
      nlohmann::json t = {{"frame", frame}};
      for (const auto& [key, value] : render::read_attributes(p))
        for (const char* k : {"deform_ms", "bvh_ms", "render_ms", "denoise_ms"})
          if (key == std::string("finray:") + k) t[k] = std::atof(value.c_str());
      d["frame_times"].push_back(t);
    }
  for (const fs::path& v : {fs::path(scene.output_dir.string() + ".mp4"), scene.output_dir / "shot.mp4"})
    if (fs::exists(v)) d["video"] = fs::relative(v, page_dir).string();
  // The gait's own envelope A(s), and published measures to hold it against.
  const deform::BodyWave& wave = rig.spec.swim.gait.wave;
  for (int i = 0; i <= 20; ++i) d["envelope"]["preset"].push_back(deform::wave_envelope(wave, i / 20.0));
  d["envelope"]["published"] = {
      {{"s", 0.0}, {"lo", 0.004}, {"hi", 0.012}, {"source", "largemouth bass, 0.7-2.4 L/s (Jayne & Lauder 1995)"}},
      {{"s", 1.0}, {"lo", 0.053}, {"hi", 0.066}, {"source", "largemouth bass, 0.7-2.4 L/s (Jayne & Lauder 1995)"}},
      {{"s", 1.0}, {"lo", 0.0}, {"hi", 0.1}, {"source", "peak-to-peak tail amplitude up to 0.2 L (Bainbridge 1958)"}}};
  const render::Camera cam = frame_camera(scene, rig, swim::state_at(rig, 0), nullptr);
  d["camera"] = {{"position", {cam.position.x, cam.position.y, cam.position.z}},
                 {"look_at", {cam.look_at.x, cam.look_at.y, cam.look_at.z}},
                 {"up", {cam.up.x, cam.up.y, cam.up.z}},
                 {"fov", cam.fov_deg},
                 {"aspect", double(scene.settings.width) / scene.settings.height}};
  return d;
}

}  // namespace

int run_report(const ReportArgs& args) {
  const Scene scene = load_scene(args.scene);
  const fs::path dir = args.out.empty() ? scene.output_dir : fs::path(args.out);
  const fs::path files = dir / "report_files";
  fs::create_directories(files);
  const SceneFish fish = make_scene_fish(scene.fish);
  const nlohmann::json data = report_data(scene, fish, dir);

  // The swim cycle (or the shot, for a fish that does not beat) as glTF,
  // embedded in a script: a page from the file system cannot fetch a file.
  std::string what;
  const bool beats = fish.rig.spec.swim.gait.wave.frequency > 0;
  const fish::GltfAnimation anim =
      swim_animation(scene, fish, beats ? "" : "0-" + std::to_string(scene.frame_count - 1), 0, what);
  const fs::path glb = files / "fish.glb";
  fish::write_gltf(glb, anim);
  write_text_atomically(files / "fish.js", [&](std::ofstream& out) {
    out << "window.finrayFishGlb = \"" << base64(read_file(glb)) << "\";\n";
  });
  bool three = true;
  for (const auto& [from, to] : kThreeFiles) {
    const fs::path src = three_dir() / from;
    if (!fs::exists(src)) three = false;
    else fs::copy_file(src, files / to, fs::copy_options::overwrite_existing);
  }
  std::string page = kReportPage;
  auto put = [&](const std::string& key, const std::string& value) {
    for (std::size_t at = page.find(key); at != std::string::npos; at = page.find(key, at + value.size()))
      page.replace(at, key.size(), value);
  };
  put("{{TITLE}}", html_text(scene.path.filename().string() + ": " + fish_name(scene.fish)));
  put("{{THREE}}", three ? "true" : "false");
  put("{{DATA}}", script_json(data));
  const fs::path html = (dir / "report.html").lexically_normal();
  write_text_atomically(html, [&](std::ofstream& out) { out << page; });
  std::fprintf(stderr, "finray: wrote %s: %zu frames, %s in 3D%s\n", html.string().c_str(), data["frames"].size(),
               what.c_str(), three ? "" : " (three.js is not installed: run scripts/install-deps)");
  return 0;
}

}  // namespace finray::app
