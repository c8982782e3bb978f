// Rendering a shot: for each frame, pose the fish, refit the BVH, trace, write.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/scene_file.h"
#include "renderer/renderer.h"

namespace finray::app {

struct FrameReport {
  int frame = 0;                   // frame number in the shot
  double deform_ms = 0;            // posing the fish
  double bvh_ms = 0;               // updating the mesh and refitting the BVH
  double render_ms = 0;            // path tracing
  double write_ms = 0;             // encoding and writing the files
  render::RenderStats stats;
  std::vector<std::filesystem::path> files;  // what was written
};

// DIR/frame_NNNN.EXT
std::filesystem::path frame_path(const std::filesystem::path& dir, int frame, const char* extension);

// Renders `frames` (each in [0, scene.frame_count)) into scene.output_dir,
// creating it; calls on_frame after each one. threads = 0: all cores.
void render_frames(const Scene& scene, const std::vector<int>& frames, int threads,
                   const std::function<void(const FrameReport&)>& on_frame);

}  // namespace finray::app

namespace finray::app {

// Parses a frame list: "12", "0-47", "0-47:2" (every 2nd), or several joined
// by commas ("0,4,8-10"). Each frame must be in [0, frame_count). The result
// is sorted without repeats. Throws SceneError for anything else.
std::vector<int> parse_frame_list(const std::string& spec, int frame_count);

// All frames of the shot when `spec` is empty, else parse_frame_list.
std::vector<int> frames_to_render(const std::string& spec, int frame_count);

}  // namespace finray::app
