#include "app/jobs/labels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <tbb/parallel_for.h>

#include "core/atomic_file.h"

namespace finray::app {
namespace fs = std::filesystem;

namespace {

nlohmann::json xyz(Vec3d p) { return {p.x, p.y, p.z}; }

// Whether a vertex shows: its material's alpha (and alpha texture) there is
// over its cut-off, for one of the triangles it is a corner of.
std::vector<bool> opaque_vertices(const fish::FishModel& model) {
  const Mesh& mesh = model.mesh;
  std::vector<bool> opaque(mesh.positions.size(), false);
  for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
    const Material& m = model.materials[mesh.parts[mesh.triangle_part[t]].material];
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = mesh.indices[3 * t + std::size_t(c)];
      float alpha = m.alpha_mode == AlphaMode::opaque ? 1 : m.alpha;
      if (m.alpha_mode != AlphaMode::opaque && m.alpha_texture && !mesh.uvs.empty())
        alpha *= m.alpha_texture->sample(mesh.uvs[v]).x;
      opaque[v] = opaque[v] || alpha >= (m.alpha_mode == AlphaMode::mask ? m.alpha_cutoff : 0.5f);
    }
  }
  return opaque;
}

// The caudal fin's two lobe tips: of its vertices that show, those farthest
// up and down its span.
std::vector<MeshKeypoint> tail_fork(const swim::Rig& rig) {
  const Mesh& mesh = rig.model.mesh;
  const std::vector<bool> opaque = opaque_vertices(rig.model);
  for (const fish::FinAxis& fin : rig.fin_axes) {
    if (fin.kind != fish::FinKind::caudal) continue;
    std::vector<std::uint32_t> shown;
    for (std::uint32_t v : fin.vertices)
      if (opaque[v]) shown.push_back(v);
    if (shown.empty()) continue;
    Vec3f span = fin.tip - fin.root;
    if (span.y < 0) span = span * -1.0f;  // upward at rest
    const auto [low, high] = std::minmax_element(shown.begin(), shown.end(), [&](auto a, auto b) {
      return dot(mesh.positions[a], span) < dot(mesh.positions[b], span);
    });
    return {{"tail_fork_upper", {*high}}, {"tail_fork_lower", {*low}}};
  }
  return {};
}

float distance2(Vec3f a, Vec3f b) { return dot(a - b, a - b); }

std::uint32_t nearest(const Mesh& mesh, Vec3f p) {
  std::uint32_t best = 0;
  for (std::uint32_t v = 1; v < mesh.positions.size(); ++v)
    if (distance2(mesh.positions[v], p) < distance2(mesh.positions[best], p)) best = v;
  return best;
}

// The keypoints a dataset labels, each a vertex on the surface, so that a
// ray from the camera meets it where it shows: the rig's (mesh_keypoints),
// each eye as its vertex farthest from the other eye (its outer face, where
// the track export takes the eye's centre), the snout's vertex at the
// spine's front (which posed_frame puts on the spine, inside the head) and
// the tail fork's tips.
std::vector<MeshKeypoint> surface_keypoints(const swim::Rig& rig) {
  const Mesh& mesh = rig.model.mesh;
  std::vector<MeshKeypoint> points = mesh_keypoints(rig);
  auto centre = [&](const MeshKeypoint& k) {
    Vec3f sum;
    for (std::uint32_t v : k.vertices) sum += mesh.positions[v];
    return sum / float(k.vertices.size());
  };
  auto find = [&](const char* name) {
    return std::find_if(points.begin(), points.end(), [&](const MeshKeypoint& k) { return k.name == name; });
  };
  const auto left = find("eye_left"), right = find("eye_right");
  if (left != points.end() && right != points.end()) {
    const Vec3f l = centre(*left), r = centre(*right);
    for (auto [eye, other] : {std::pair{left, r}, std::pair{right, l}})
      eye->vertices = {*std::max_element(eye->vertices.begin(), eye->vertices.end(), [&](auto a, auto b) {
        return distance2(mesh.positions[a], other) < distance2(mesh.positions[b], other);
      })};
  }
  const double snout = rig.rest_samples.last_station() - rig.model.length;
  points.push_back({"snout", {nearest(mesh, to_float(swim::spine_at(rig, swim::rest_pose(rig), snout)))}});
  for (MeshKeypoint& tip : tail_fork(rig)) points.push_back(std::move(tip));
  return points;
}

}  // namespace

std::map<std::uint32_t, std::vector<std::uint32_t>> coco_rles(const std::vector<std::uint32_t>& ids, int w, int h) {
  // One pass down the columns: each id's runs change only where the pixels' id does.
  std::map<std::uint32_t, std::vector<std::uint32_t>> counts;
  std::map<std::uint32_t, std::uint32_t> since;  // where each id's current run began
  std::uint32_t at = 0, previous = 0;
  auto change = [&](std::uint32_t id) {  // id's run ends at `at`
    std::vector<std::uint32_t>& c = counts[id];
    c.push_back(at - since[id]);
    since[id] = at;
  };
  for (int x = 0; x < w; ++x)
    for (int y = 0; y < h; ++y, ++at) {
      const std::uint32_t id = ids[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      if (id == previous) continue;
      if (previous) change(previous);  // leaves it
      if (id) change(id);              // enters it: its run of zeros ends
      previous = id;
    }
  for (auto& [id, c] : counts) c.push_back(at - since[id]);
  return counts;
}

std::vector<std::uint32_t> coco_rle(const std::vector<std::uint32_t>& ids, int w, int h, std::uint32_t id) {
  if (id == 0) {  // the background: every pixel of no fish
    std::vector<std::uint32_t> none(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) none[i] = ids[i] == 0 ? 1 : 0;
    return coco_rles(none, w, h)[1];
  }
  std::map<std::uint32_t, std::vector<std::uint32_t>> all = coco_rles(ids, w, h);
  const auto it = all.find(id);
  return it == all.end() ? std::vector<std::uint32_t>{std::uint32_t(ids.size())} : it->second;
}

FrameLabeller::FrameLabeller(const Scene& scene, const FrameRenderer& renderer) : scene_(scene), renderer_(renderer) {
  auto add = [&](const swim::Rig& rig, const std::string& name) {
    kinds_.push_back({&rig, name, surface_keypoints(rig)});
  };
  if (const SceneSchool* school = renderer.school())
    for (std::size_t k = 0; k < school->rigs.size(); ++k) add(school->rigs[k], school->names[k]);
  else add(renderer.rig(), fish_name(scene.fish));
}

namespace {

// Each fish's visible pixels: their box and count.
struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  std::size_t area = 0;
};
std::map<std::uint32_t, Box> boxes_of(const FrameTruth& truth) {
  std::map<std::uint32_t, Box> boxes;
  for (int y = 0; y < truth.height; ++y)
    for (int x = 0; x < truth.width; ++x)
      if (const std::uint32_t id = truth.fish[std::size_t(y) * std::size_t(truth.width) + std::size_t(x)]) {
        Box& b = boxes[id];
        b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y), b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
        ++b.area;
      }
  return boxes;
}

nlohmann::json camera_json(const render::Camera& c) {
  return {{"position", xyz(to_double(c.position))},
          {"look_at", xyz(to_double(c.look_at))},
          {"up", xyz(to_double(c.up))},
          {"fov", c.fov_deg},
          {"projection", c.projection == render::Projection::orthographic ? "orthographic" : "perspective"}};
}

}  // namespace

nlohmann::json FrameLabeller::label(int frame, const FrameTruth& truth) const {
  const render::Camera camera = renderer_.camera(frame);
  const View view{camera, render::CameraRays(camera, scene_.settings), truth.width, truth.height};
  const double time = swim::state_at(renderer_.rig(), frame).time;
  const std::map<std::uint32_t, Box> boxes = boxes_of(truth);
  const std::map<std::uint32_t, std::vector<std::uint32_t>> masks = coco_rles(truth.fish, view.w, view.h);
  const SceneSchool* school = renderer_.school();
  std::vector<nlohmann::json> fish(school ? school->kind.size() : 1);
  tbb::parallel_for(std::size_t(0), fish.size(), [&](std::size_t i) {
    const std::uint32_t id = std::uint32_t(i + 1);
    nlohmann::json& f = fish[i] = fish_labels(i, frame, time, view);
    if (const auto b = boxes.find(id); b != boxes.end()) {
      const Box& box = b->second;
      f["bbox"] = {box.x0, box.y0, box.x1 - box.x0 + 1, box.y1 - box.y0 + 1};
      f["area"] = box.area;
      f["segmentation"] = {{"size", {view.h, view.w}}, {"counts", masks.at(id)}};
    } else {
      f["area"] = 0;  // hidden or outside the frame: a pose, no annotation
    }
  });
  return {{"frame", frame}, {"time", time}, {"width", view.w}, {"height", view.h}, {"camera", camera_json(view.camera)},
          {"fish", fish}};
}

nlohmann::json FrameLabeller::fish_labels(std::size_t i, int frame, double time, const View& view) const {
  const SceneSchool* school = renderer_.school();
  const std::uint32_t id = std::uint32_t(i + 1);
  const Kind& kind = kinds_[school ? school->kind[i] : 0];
  const double scale = school ? school->swimmers[i].scale : 1;
  swim::FishPose pose;
  if (school) pose_school_fish(*school, i, time, pose);
  else swim::pose_into(*kind.rig, swim::state_at(*kind.rig, frame), pose);
  const PosedFrame posed = posed_frame(*kind.rig, kind.points, pose, 16, time, scale);
  const double length = kind.rig->model.length * scale;
  nlohmann::json f = {{"id", id},
                      {"category", kind.name},
                      {"length", length},
                      {"position", xyz(posed.middle)},
                      {"midline", nlohmann::json::array()},
                      {"keypoints", nlohmann::json::array()},
                      {"keypoints_3d", nlohmann::json::object()}};
  for (const Vec3d& p : posed.midline) f["midline"].push_back(xyz(p));
  // COCO's keypoints: x, y, v with v 0 (not labelled: the fish has none,
  // or it is outside the frame), 1 (hidden) or 2 (visible).
  int labelled = 0;
  for (const char* name : kLabelKeypoints) {
    // From the back: the surface's snout, which follows the spine's.
    const auto at =
        std::find_if(posed.keypoints.rbegin(), posed.keypoints.rend(), [&](const auto& k) { return k.first == name; });
    if (at == posed.keypoints.rend()) {
      f["keypoints"].insert(f["keypoints"].end(), {0, 0, 0});
      continue;
    }
    const Vec3f p = to_float(at->second);
    f["keypoints_3d"][name] = xyz(at->second);
    const std::optional<Vec2f> px = view.rays.project(p, view.w, view.h);
    if (!px || !(px->x >= 0 && px->x < float(view.w) && px->y >= 0 && px->y < float(view.h))) {
      f["keypoints"].insert(f["keypoints"].end(), {0, 0, 0});
      continue;
    }
    // Hidden when the line of sight meets something before it: another
    // fish, or this one's own body (its far eye, behind its head).
    float distance = 0;
    const render::SurfaceSeen seen = renderer_.renderer().surface_toward(view.camera, p, distance);
    const bool visible = seen.mesh == render::kNoMesh || seen.distance >= distance - 0.03 * length;
    f["keypoints"].insert(f["keypoints"].end(), {px->x, px->y, visible ? 2 : 1});
    ++labelled;
  }
  f["num_keypoints"] = labelled;
  return f;
}

fs::path labels_path(const fs::path& dir, int frame) { return frame_path(dir, frame, "labels.json"); }

std::size_t write_dataset_files(const fs::path& dir, std::span<const ShotFolder> shots) {
  nlohmann::json coco = {{"info", {{"description", "finray: rendered fish with exact labels"}}},
                         {"images", nlohmann::json::array()},
                         {"annotations", nlohmann::json::array()},
                         {"categories", nlohmann::json::array()}};
  std::map<std::string, int> categories;
  std::size_t images = 0;
  int first_id = 1;  // of the shot's frame 0
  for (const ShotFolder& shot : shots) {
    const fs::path folder = (dir / shot.folder).lexically_normal();
    std::string mot;
    std::set<std::uint32_t> ids;
    for (int frame : shot.frames) {
      const fs::path image = frame_path(folder, frame, "png"), labels = labels_path(folder, frame);
      if (!fs::exists(image) || !fs::exists(labels)) continue;
      std::ifstream in(labels);
      const nlohmann::json l = nlohmann::json::parse(in);
      const int image_id = first_id + frame;
      ++images;
      coco["images"].push_back({{"id", image_id},
                                {"file_name", (shot.folder / image.filename()).lexically_normal().string()},
                                {"width", l["width"]},
                                {"height", l["height"]},
                                {"frame", frame}});
      for (const nlohmann::json& f : l["fish"]) {
        const std::string category = f["category"];
        if (!categories.count(category)) {
          const int c = int(categories.size()) + 1;
          categories[category] = c;
          const nlohmann::json skeleton = {{1, 2}, {1, 3}, {1, 4}, {4, 7}, {1, 5}, {1, 6}, {7, 8}, {7, 9}};
          coco["categories"].push_back({{"id", c},
                                        {"name", category},
                                        {"supercategory", "fish"},
                                        {"keypoints", kLabelKeypoints},
                                        {"skeleton", skeleton}});
        }
        ids.insert(f["id"].get<std::uint32_t>());
        if (f["area"] == 0) continue;
        coco["annotations"].push_back({{"id", coco["annotations"].size() + 1},
                                       {"image_id", image_id},
                                       {"category_id", categories[category]},
                                       {"track_id", f["id"]},
                                       {"bbox", f["bbox"]},
                                       {"area", f["area"]},
                                       {"segmentation", f["segmentation"]},
                                       {"iscrowd", 0},
                                       {"keypoints", f["keypoints"]},
                                       {"num_keypoints", f["num_keypoints"]}});
        const nlohmann::json &b = f["bbox"], &p = f["position"];
        char line[256];
        std::snprintf(line, sizeof line, "%d,%u,%d,%d,%d,%d,1,%.5f,%.5f,%.5f\n", frame + 1, f["id"].get<unsigned>(),
                      b[0].get<int>(), b[1].get<int>(), b[2].get<int>(), b[3].get<int>(), p[0].get<double>(),
                      p[1].get<double>(), p[2].get<double>());
        mot += line;
      }
    }
    if (ids.size() > 1) write_text_atomically(folder / "mot.txt", [&](std::ofstream& out) { out << mot; });
    first_id += shot.frame_count;
  }
  write_text_atomically(dir / "annotations.json", [&](std::ofstream& out) { out << coco.dump(); });
  return images;
}

}  // namespace finray::app
