// finray export: one frame's geometry, posed, for a peer renderer (Embree's
// pathtracer reads the OBJ; bench/run drives it), or the swim as glTF.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/commands/commands.h"
#include "app/jobs/frame_list.h"
#include "app/shot/scene_fish.h"
#include "app/scene/json_reader.h"
#include "app/export/mesh_export.h"
#include "app/jobs/render_job.h"
#include "app/shot/scene_school.h"
#include "app/export/track_export.h"
#include "app/scene/track_file.h"
#include "core/atomic_file.h"
#include "app/commands/shot_data.h"
#include "fish/gltf_writer.h"

namespace finray::app {

namespace {

// The swim as glTF, written to args.gltf.
int export_gltf(const ExportArgs& args, const Scene& scene, const SceneFish& fish) {
  std::string what;
  const fish::GltfAnimation anim = swim_animation(scene, fish, args.frames, args.keys, what);
  for (const std::string& w : fish::write_gltf(args.gltf, anim))
    std::fprintf(stderr, "finray: warning: %s\n", w.c_str());
  std::fprintf(stderr, "finray: wrote %s of %s to %s\n", what.c_str(), args.scene.c_str(), args.gltf.c_str());
  return 0;
}

// Every fish's posed midline over the frames, written to args.midlines.
int export_midlines(const ExportArgs& args, const Scene& scene) {
  const SceneFish fish = make_scene_fish(scene.fish);
  const std::vector<int> list = frames_to_render(args.frames, scene.frame_count);
  std::vector<PosedFish> posed;
  swim::FishPose pose;
  if (scene.school) {
    const SceneSchool school = make_scene_school(scene, fish.rig);
    std::vector<std::vector<MeshKeypoint>> keypoints;  // per kind
    for (const swim::Rig& rig : school.rigs) keypoints.push_back(mesh_keypoints(rig));
    for (std::size_t i = 0; i < school.swimmers.size(); ++i) {
      const swim::Rig& rig = school.rigs[school.kind[i]];
      PosedFish& f = posed.emplace_back();
      f.id = i < scene.school->tracked.size() ? scene.school->tracked[i].id : std::to_string(i);
      for (int frame : list) {
        const double time = frame / scene.frame_rate;
        pose_school_fish(school, i, time, pose);
        f.frames.push_back(posed_frame(rig, keypoints[school.kind[i]], pose, args.points, time, school.swimmers[i].scale));
      }
    }
  } else {
    PosedFish& f = posed.emplace_back();
    f.id = scene.fish.tracked ? scene.fish.tracked->id : "";
    const std::vector<MeshKeypoint> keypoints = mesh_keypoints(fish.rig);
    for (int frame : list) {
      swim::pose_into(fish.rig, swim::state_at(fish.rig, frame), pose);
      f.frames.push_back(posed_frame(fish.rig, keypoints, pose, args.points, frame / scene.frame_rate, 1));
    }
  }
  const TrackFormat format = args.track_format == "keypoints"  ? TrackFormat::keypoints
                             : args.track_format == "trajectory" ? TrackFormat::trajectory
                                                                 : TrackFormat::midline;
  const std::string text = write_track(posed, format, scene.frame_rate);
  write_text_atomically(args.midlines, [&](std::ofstream& out) { out << text; });
  std::fprintf(stderr, "finray: wrote %zu frames of %zu fish of %s to %s\n", list.size(), posed.size(),
               args.scene.c_str(), args.midlines.c_str());
  return 0;
}

}  // namespace

fish::GltfAnimation swim_animation(const Scene& scene, const SceneFish& fish, const std::string& frames, int keys,
                                   std::string& what) {
  const swim::Rig& rig = fish.rig;
  fish::GltfAnimation anim;
  anim.name = fish_name(scene.fish);
  anim.mesh = rig.model.mesh;
  anim.materials = rig.model.materials;
  anim.textures = export_textures(fish);
  for (const swim::FinRig& f : rig.fins) anim.fins.push_back(f.axis);
  swim::FishPose pose;
  auto add_key = [&](const swim::SwimState& state, float time) {
    swim::pose_into(rig, state, pose);
    anim.positions.push_back(pose.positions);
    anim.normals.push_back(pose.normals);
    anim.times.push_back(time);
  };
  if (frames.empty()) {
    const double f = rig.spec.swim.gait.wave.frequency;
    if (!(f > 0)) throw SceneError("--gltf: the gait does not beat (frequency 0): give --frames to bake the shot");
    const double period = 1 / f;
    const int n = keys > 0 ? keys : std::max(2, int(std::lround(period * scene.frame_rate)));
    for (int k = 0; k < n; ++k)
      add_key(swim::steady_state(rig.spec.swim, 2 * std::numbers::pi * k / n), float(period * k / n));
    anim.loop_end = float(period);
    const double ratio = rig.spec.swim.gait.fins.ratio;
    if (std::abs(ratio - std::round(ratio)) > 1e-9)
      std::fprintf(stderr,
                   "finray: warning: the fins beat %.3g times per body cycle, so the loop has a seam in their motion\n",
                   ratio);
    what = "one swim cycle (" + std::to_string(n) + " keys over " + std::to_string(period) + " s)";
  } else {
    const std::vector<int> list = frames_to_render(frames, scene.frame_count);
    for (int frame : list) add_key(swim::state_at(rig, frame), float(frame / scene.frame_rate));
    what = std::to_string(list.size()) + " frames";
  }
  return anim;
}

int run_export(const ExportArgs& args) {
  if (int(args.obj.empty()) + int(args.gltf.empty()) + int(args.midlines.empty()) != 2)
    throw OptionError("export", "give one output: --obj OUT.obj, --gltf OUT.glb or --midlines OUT.csv");
  if (!args.midlines.empty() && args.keys > 0) throw OptionError("export", "--keys goes with --gltf");
  const Scene scene = load_scene(args.scene);
  for (const std::string& out : {args.obj, args.gltf, args.midlines})
    if (!out.empty()) create_parent_folder(out);
  if (!args.midlines.empty()) return export_midlines(args, scene);
  if (!args.gltf.empty()) {
    const std::string ext = std::filesystem::path(args.gltf).extension().string();
    if (ext != ".glb" && ext != ".gltf")
      throw SceneError("--gltf " + args.gltf + ": the file must end in .glb or .gltf");
    return export_gltf(args, scene, make_scene_fish(scene.fish));
  }
  if (!args.frames.empty() || args.keys > 0) throw SceneError("--frames and --keys go with --gltf");
  if (args.frame < 0 || args.frame >= scene.frame_count)
    throw SceneError("--frame " + std::to_string(args.frame) + ": the shot has frames 0 to " +
                     std::to_string(scene.frame_count - 1));
  const swim::Rig rig = make_scene_fish(scene.fish).rig;
  swim::FishPose pose;
  swim::pose_into(rig, swim::state_at(rig, args.frame), pose);
  Mesh fish = rig.model.mesh;
  fish.positions = pose.positions;
  fish.normals = pose.normals;
  std::vector<Mesh> meshes = {fish};
  if (std::optional<Mesh> floor = scene_floor(scene, rig)) meshes.push_back(std::move(*floor));
  write_obj(args.obj, meshes, scene_materials(scene, rig));
  std::fprintf(stderr, "finray: wrote frame %d of %s to %s\n", args.frame, args.scene.c_str(), args.obj.c_str());
  return 0;
}

}  // namespace finray::app
