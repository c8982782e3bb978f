// finray validate and finray info: the scene and its rig, without rendering.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/shot/camera_path.h"
#include "app/commands/commands.h"
#include "app/shot/scene_fish.h"
#include "app/scene/scene_file.h"

namespace finray::app {

int run_validate(const std::string& path) {
  const Scene scene = load_scene(path);
  const SceneFish fish = make_scene_fish(scene.fish);  // binds the mesh: catches what only the rig can see
  for (const std::string& w : fish.warnings) std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w.c_str());
  if (const std::optional<std::string> w = wave_warning(fish.rig))
    std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w->c_str());
  if (const std::optional<std::string> w = scene.figure ? std::nullopt : framing_warning(scene, fish.rig))
    std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w->c_str());
  const std::string name = fish_name(scene.fish);
  const char* article = name.find_first_of("aeiouAEIOU") == 0 ? "an" : "a";
  std::printf("%s: ok: %d frames at %g fps, %dx%d, %d spp, %s %s of %zu vertices\n", path.c_str(), scene.frame_count,
              scene.frame_rate, scene.settings.width, scene.settings.height, scene.settings.spp,
              article, name.c_str(), fish.rig.model.mesh.positions.size());
  return 0;
}

namespace {

// What `info --json` prints: the mesh, its parts and fins, the binding, the axis and the memory a frame takes.
nlohmann::json describe(const std::string& path, const Scene& scene, const SceneFish& fish) {
  const swim::Rig& rig = fish.rig;
  const Mesh& mesh = rig.model.mesh;
  const std::size_t n = mesh.positions.size();
  std::vector<std::size_t> part_triangles(mesh.parts.size(), 0);
  for (std::uint32_t p : mesh.triangle_part) ++part_triangles[p];
  // Per frame: deformed positions and normals (24 bytes a vertex), and the
  // float RGB image; the binding (16 bytes a vertex) and rest mesh are held once.
  const std::size_t frame_bytes =
      n * 2 * sizeof(Vec3f) + std::size_t(scene.settings.width) * std::size_t(scene.settings.height) * sizeof(Vec3f);
  const bool excluded = rig.binding.policy == deform::OutsidePolicy::exclude;
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t p = 0; p < mesh.parts.size(); ++p)
    parts.push_back({{"name", mesh.parts[p].name}, {"triangles", part_triangles[p]}});
  nlohmann::json fins = nlohmann::json::array();
  for (const fish::FinAxis& f : rig.fin_axes) {
    bool moves = false;
    for (const swim::FinRig& r : rig.fins) moves = moves || r.axis.part == f.part;
    fins.push_back({{"name", f.part},
                    {"kind", fish::name_of(f.kind)},
                    {"side", f.side},
                    {"vertices", f.vertices.size()},
                    {"root", {f.root.x, f.root.y, f.root.z}},
                    {"tip", {f.tip.x, f.tip.y, f.tip.z}},
                    {"moves", moves}});
  }
  nlohmann::json out = {
      {"scene", path},
      {"fish", fish_name(scene.fish)},
      {"vertices", n},
      {"triangles", triangle_count(mesh)},
      {"parts", parts},
      {"fins", fins},
      {"outside_vertices", rig.binding.outside.size()},
      {"excluded_vertices", excluded ? rig.binding.outside.size() : 0},
      {"axis_control_points", rig.rest_axis.points.size()},
      {"axis_degree", rig.rest_axis.basis.degree},
      {"axis_length_m", deform::axis_length(rig.rest_axis)},
      {"body_length_m", rig.model.length},
      {"warnings", fish.warnings},
      {"binding_bytes", n * sizeof(deform::BoundVertex)},
      {"frame_bytes", frame_bytes},
  };
  if (fish.auto_rig) {
    const fish::GltfFish::AutoRig& a = *fish.auto_rig;
    out["auto_rig"] = {{"head", {a.head.x, a.head.y, a.head.z}},
                       {"head_found", a.head_found},
                       {"up", {a.up.x, a.up.y, a.up.z}},
                       {"up_found", a.up_found},
                       {"extent", {a.extent.x, a.extent.y, a.extent.z}}};
  }
  return out;
}

// The same for a person: `out` is describe()'s.
void print_description(const std::string& path, const Scene& scene, const SceneFish& fish, const nlohmann::json& out) {
  const swim::Rig& rig = fish.rig;
  const Mesh& mesh = rig.model.mesh;
  const std::size_t n = mesh.positions.size();
  const bool excluded = rig.binding.policy == deform::OutsidePolicy::exclude;
  const nlohmann::json& fins = out["fins"];
  const std::size_t frame_bytes = out["frame_bytes"].get<std::size_t>();
  std::printf("%s: a %.2f m %s, %zu vertices, %zu triangles\n", path.c_str(), rig.model.length,
              fish_name(scene.fish).c_str(), n, triangle_count(mesh));
  if (fish.auto_rig) {
    const fish::GltfFish::AutoRig& a = *fish.auto_rig;
    std::printf(
        "  auto rig (file coordinates): head toward (%+.3f, %+.3f, %+.3f) (%s), up (%+.3f, %+.3f, %+.3f) (%s); "
        "%.3f long, %.3f high, %.3f wide\n",
        a.head.x, a.head.y, a.head.z, a.head_found ? "found: the wider end" : "given: fish.head", a.up.x, a.up.y,
        a.up.z, a.up_found ? "found" : "given: fish.up", a.extent.x, a.extent.y, a.extent.z);
  }
  std::printf("  body axis: %zu control points, degree %d, %.3f m from in front of the snout to the caudal tip\n",
              rig.rest_axis.points.size(), rig.rest_axis.basis.degree, deform::axis_length(rig.rest_axis));
  std::printf("  bound: %zu vertices, %zu beyond the axis ends (%s)\n", n, rig.binding.outside.size(),
              excluded ? "excluded, left unmoved" : "carried rigidly by the end frames");
  std::printf("  parts:");
  for (std::size_t p = 0; p < out["parts"].size(); ++p)
    std::printf("%s %s (%zu)", p ? "," : "", out["parts"][p]["name"].get<std::string>().c_str(),
                out["parts"][p]["triangles"].get<std::size_t>());
  std::printf("\n  fins (%s):", fin_source(scene.fish) == FinSource::automatic ? "found automatically" : "named");
  for (const auto& f : fins)
    std::printf("\n    %-22s %-9s %5zu vertices, root %+.3f %+.3f %+.3f, %.3f m long%s",
                f["name"].get<std::string>().c_str(), f["kind"].get<std::string>().c_str(),
                f["vertices"].get<std::size_t>(), f["root"][0].get<double>(), f["root"][1].get<double>(),
                f["root"][2].get<double>(),
                std::hypot(f["tip"][0].get<double>() - f["root"][0].get<double>(),
                           f["tip"][1].get<double>() - f["root"][1].get<double>(),
                           f["tip"][2].get<double>() - f["root"][2].get<double>()),
                f["moves"].get<bool>() ? ", moves" : "");
  if (fins.empty()) std::printf(" none");
  std::printf("\n  memory: binding %.1f MB, %.1f MB a frame (deformed mesh and image)\n",
              double(n * sizeof(deform::BoundVertex)) / 1e6, double(frame_bytes) / 1e6);
}

}  // namespace

int run_info(const std::string& path, bool json) {
  const Scene scene = load_scene(path);
  const SceneFish fish = make_scene_fish(scene.fish);
  nlohmann::json out = describe(path, scene, fish);
  if (const std::optional<std::string> w = wave_warning(fish.rig)) {
    std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w->c_str());
    out["warnings"].push_back(*w);
  }
  if (json) std::cout << out.dump(2) << "\n";
  else print_description(path, scene, fish, out);
  return 0;
}

}  // namespace finray::app
