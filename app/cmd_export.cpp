// finray export: one frame's geometry, posed, for a peer renderer (Embree's
// pathtracer reads the OBJ; bench/run drives it).
#include <cstdio>

#include "app/commands.h"
#include "app/fish_rig.h"
#include "app/json_reader.h"
#include "app/mesh_export.h"
#include "app/render_job.h"

namespace finray::app {

int run_export(const ExportArgs& args) {
  const Scene scene = load_scene(args.scene);
  if (args.frame < 0 || args.frame >= scene.frame_count)
    throw SceneError("--frame " + std::to_string(args.frame) + ": the shot has frames 0 to " +
                     std::to_string(scene.frame_count - 1));
  if (args.obj.empty()) throw SceneError("give the output: --obj OUT.obj");
  const FishRig rig = make_fish_rig(scene.fish);
  FishPose pose;
  pose_fish(rig, swim_state(scene.fish, args.frame, scene.frame_rate), pose);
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
