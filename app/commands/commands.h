// The finray subcommands. Each returns the exit status; errors are thrown
// (SceneError for the user's input, anything else for runtime failures) and
// turned into messages and statuses by main().
#pragma once

#include <string>
#include <vector>

#include "app/scene/photo_source.h"

namespace finray::app {

struct RenderArgs {
  std::string scene;            // scene file
  std::string frames;           // frame list ("" = all)
  std::string size;             // "WxH" ("" = the scene's)
  int spp = 0;                  // 0 = the scene's
  std::string out;              // output folder ("" = the scene's)
  std::string format;           // png, exr, both ("" = the scene's)
  int threads = 0;              // 0 = all cores
  std::string video;            // mp4 to encode the frames into ("" = none)
  bool denoise = false;         // denoise the frames (as the scene's image.denoise)
  int denoise_neighbours = -1;  // frames each side pooled for the denoiser (-1 = the scene's)
  double noise_threshold = -1;  // adaptive sampling's threshold (-1 = the scene's; 0 = off)
  bool preview = false;         // a quick look: few samples, denoised, half size, into DIR-preview
  long long seed = -1;          // -1 = the scene's
  bool quiet = false;           // no progress output
  bool skip_existing = false;
  bool overwrite = false;
  std::string shard;  // "I/N" ("" = from the array-job environment, else all)
  double claim_timeout_s = 6 * 3600;
  bool labels = false;             // label the frames (Scene::labels)
  int count = 0;                   // dataset: shots (0: the scene's variations.count, else 1)
  std::string command = "render";  // for messages: "render" or "dataset"
};
int run_render(const RenderArgs& args);

// finray dataset: the shot rendered with labels into args.out, then its
// COCO annotations and MOT tracks gathered from every frame written there.
int run_dataset(const RenderArgs& args);

// finray validate: load and rig the scene, render nothing.
int run_validate(const std::string& scene);

// finray info: the rig as bound, in words or JSON.
int run_info(const std::string& scene, bool json);

struct StatsArgs {
  std::string scene;
  std::string frames;
  bool json = false;
};
int run_stats(const StatsArgs& args);

// finray report: one HTML page for the shot (report.html in `out`, default
// the shot's output folder): its frames as a flipbook and its video, the
// swim cycle in 3D (three.js), plots of the per-frame stats and the frame
// times, the amplitude envelope against the gait's and published ranges.
struct ReportArgs {
  std::string scene;
  std::string out;
};
int run_report(const ReportArgs& args);

struct BenchDeformArgs {
  int vertices = 1000000;  // approximate vertex count of the procedural fish
  int repeats = 9;         // timed runs; the median is reported
  int threads = 0;
  bool json = false;
  std::string write_mesh;  // also write the fish's rest mesh here as PLY ("" = no)
};
int run_bench_deform(const BenchDeformArgs& args);

struct BenchRenderArgs {
  std::string scene;
  std::string frames = "0-2";  // frames rendered and timed
  std::string size;            // "WxH" ("" = the scene's)
  int spp = 0;                 // 0 = the scene's
  int threads = 0;
  bool json = false;
};
// finray bench render: per-frame deform, BVH update, render and write times,
// throughput, and BVH refit against a rebuild.
int run_bench_render(const BenchRenderArgs& args);

struct ExportArgs {
  std::string scene;
  int frame = 0;
  std::string obj;                       // OUT.obj (and OUT.mtl beside it)
  std::string gltf;                      // OUT.glb or OUT.gltf: the swim as morph targets
  std::string frames;                    // with gltf: bake these frames of the shot ("" = one looping swim cycle)
  int keys = 0;                          // with gltf and a cycle: key poses in it (0 = one per frame of the cycle)
  std::string midlines;                  // OUT.csv: the posed midlines and keypoints, frame by frame
  std::string track_format = "midline";  // with midlines: "keypoints", "midline" or "trajectory"
  int points = 11;                       // with midlines: points along each midline, snout to tail tip
};
// finray export: one frame's geometry, posed, for a peer renderer (--obj);
// or the swim as glTF 2.0 morph targets (--gltf), a looping cycle or the
// shot's frames baked; or the posed midlines in a tracker's layout
// (--midlines, app/scene/track_file.h), every fish of a school.
int run_export(const ExportArgs& args);

struct PhotoArgs {
  PhotoDesc photo;
  std::string out;    // FISH.glb or FISH.gltf
  std::string parts;  // a PNG of the body and the fins found (fish::PhotoFish::parts), or ""
};
// finray fish-from-photo: the fish of a side photograph, rigged and
// textured, written as glTF (its fins in the node's extras).
int run_fish_from_photo(const PhotoArgs& args);

struct FiguresArgs {
  std::string scenes = "scenes/figures";  // folder of figure scenes (fig_*.json)
  std::string out = "out/figures";
  std::vector<std::string> only;  // these figures (file stems), else all
  std::string size;               // "WxH" per panel ("" = each scene's)
  int spp = 0;                    // 0 = each scene's
  int threads = 0;
  bool quiet = false;
};
// finray figures: the thesis' figures, rendered and composed, and a contact sheet.
int run_figures(const FiguresArgs& args);

}  // namespace finray::app
