// Rendering a shot: for each frame, pose the fish, refit the BVH, trace, write.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "swim/pose.h"
#include "app/scene/scene_file.h"
#include "app/shot/scene_school.h"
#include "renderer/image_io.h"
#include "renderer/renderer.h"

namespace finray::app {

enum class FrameOutcome {
  rendered,           // rendered and written
  existed,            // already complete, kept (--skip-existing)
  claimed_elsewhere,  // another live process is rendering it
};

struct FrameReport {
  int frame = 0;  // frame number in the shot
  FrameOutcome outcome = FrameOutcome::rendered;
  double deform_ms = 0;   // posing the fish
  double bvh_ms = 0;      // updating the mesh and refitting the BVH
  double render_ms = 0;   // path tracing
  double denoise_ms = 0;  // denoising, when the scene asks for it
  double write_ms = 0;    // encoding and writing the files
  render::RenderStats stats;
  std::vector<std::filesystem::path> files;  // what was written
};

struct JobOptions {
  int threads = 0;                               // 0: all cores
  bool skip_existing = false;                    // keep frames that are complete
  bool overwrite = false;                        // replace frames that are complete
  double stale_claim_s = 6 * 3600;               // a claim older than this is taken over
  const std::atomic<bool>* stop = nullptr;       // raised: finish the frame in flight, then stop
  const std::atomic<bool>* abort = nullptr;      // raised: stop at once, writing nothing more
  std::atomic<float>* frame_progress = nullptr;  // the frame in flight's share traced, 0 to 1
};

// One frame to render: which, how, what besides the image, and a flag that cancels it.
struct FrameRequest {
  int frame = 0;
  render::RenderSettings settings;
  render::FrameExtras extras;
  const std::atomic<bool>* cancel = nullptr;  // raised: render::Cancelled is thrown
  std::atomic<float>* progress = nullptr;     // the share of the frame's samples traced (Renderer::render)
};

// What the centre of each pixel of a rendered frame sees, exactly (the
// labels of a vision dataset): which fish, and how it moves on the screen.
struct FrameTruth {
  int width = 0, height = 0;
  // Per pixel, row-major: the fish seen, 1 + its index in the school (the
  // scene's one fish is 1), 0 where no fish is; stable over the shot.
  std::vector<std::uint32_t> fish;
  // Per pixel: where what it sees appears in the frame before and the frame
  // after, less where it is now, in pixels, x right and y down (backward and
  // forward optical flow); see Renderer::motion_to.
  std::vector<Vec2f> motion_prev, motion_next;
};

// What the centre of each pixel of the frame just rendered sees, and where
// its point is at other frames of the shot (Renderer::follow), by frame:
// what the labels' motion and the sample pool are drawn from.
struct FrameSight {
  std::vector<render::SurfaceSeen> seen;
  std::map<int, std::vector<render::PixelThen>> at;
};

// The renderer with the scene's fish in it (or its school's, each an
// instanced mesh): poses the fish for a frame, refits the BVH and traces. `report` gathers the stages' timings and the
// render's statistics (the caller adds its own stages' to it).
class FrameRenderer {
 public:
  FrameRenderer(const Scene& scene, const swim::Rig& rig, int threads);
  render::RenderedFrame render(const FrameRequest& request, FrameReport& report);
  // The frame again through BVHs built afresh at it rather than refitted
  // from its block's build: what `finray bench render` compares refitting
  // with (report.bvh_ms is the build's). The next render() builds its
  // block again.
  render::RenderedFrame render_rebuilt(const FrameRequest& request, FrameReport& report);
  // A figure's panel: the fish in a pose the caller made (at rest, or a
  // hand-moved axis), the camera and lights of the frame at `state`, no
  // motion blur.
  render::RenderedFrame render(const FrameRequest& request, const swim::SwimState& state, const swim::FishPose& pose,
                               FrameReport& report);
  // What the frame just rendered sees, and where it is at `others` (call
  // after render(request), before the next render).
  FrameSight sight(const FrameRequest& request, std::span<const int> others);
  // The labels of the frame just rendered, from its sight of the frames
  // before and after it.
  FrameTruth truth(const FrameRequest& request, const FrameSight& sight) const;
  // Forgets the poses kept of frames before `frame` (sight() keeps each
  // frame's, as a shot's neighbouring frames ask for them again).
  void forget_before(int frame);
  // Which fish a surface is, in FrameTruth::fish's numbering (0: none).
  std::uint32_t fish_of(const render::SurfaceSeen& seen) const;
  // The camera of a frame, as render() sets it (at shutter open).
  render::Camera camera(int frame) const { return camera_at(swim::state_at(rig_, frame), nullptr); }
  const swim::Rig& rig() const { return rig_; }
  // The school, or null for a scene of one fish.
  const SceneSchool* school() const { return school_.get(); }
  const render::Renderer& renderer() const { return renderer_; }
  // The fish as posed for the last frame rendered (at shutter open).
  const swim::FishPose& pose() const { return pose_; }

 private:
  const Scene& scene_;
  const swim::Rig& rig_;
  render::Renderer renderer_;
  render::RenderedFrame trace(const FrameRequest& request, const swim::SwimState& state, const swim::SwimState* close,
                              FrameReport& report);
  // Poses the fish (a school's handed over to the renderer) at a frame, at
  // shutter open and close, into state_, close_ and pose_.
  void pose_at(int frame, FrameReport& report);
  // The fish posed (and the helpers drawn about them) handed to the renderer.
  void hand_over(const swim::SwimState& state, const swim::SwimState* close);
  // A shot's frame's BVH is built at the last multiple of this, refitted since.
  static constexpr int kBuildEvery = 24;
  int built_at_ = -1;
  swim::SwimState state_;
  std::optional<swim::SwimState> close_;
  // The frame's camera, following the school's centroid when it should.
  render::Camera camera_at(const swim::SwimState& open, const swim::SwimState* close) const;
  // The fish (and camera) at another frame, for motion vectors; kept by frame.
  render::SceneThen scene_then(double frame) const;
  const render::SceneThen& then_at(int frame);
  std::map<int, render::SceneThen> thens_;

  // A school: each fish's mesh its own instanced mesh (or the shared poses), placed per frame.
  void pose_school(double open, const double* close);
  std::unique_ptr<SceneSchool> school_;
  std::vector<std::uint32_t> school_meshes_;        // per fish (deformed on its own) or per kind and variant
  std::vector<std::uint32_t> first_kind_material_;  // per kind: where its materials start

  std::uint32_t fish_ = 0;
  std::optional<std::uint32_t> helpers_;  // the helpers' mesh, when the scene draws any
  std::uint32_t first_helper_material_ = 0;
  swim::FishPose pose_, pose_close_;
};

// Everything the renderer draws besides the fish, and the materials of all:
// the fish's (see-through when the helpers say), then the floor's (when the
// scene has one), then the helpers' (when it draws any).
std::vector<Material> scene_materials(const Scene& scene, const swim::Rig& rig);
std::optional<Mesh> scene_floor(const Scene& scene, const swim::Rig& rig);

// The header of a frame's EXR: what rendered it and how fast.
std::vector<render::ExrAttribute> exr_attributes(const Scene& scene, const render::Renderer& renderer,
                                                 const FrameReport& report);

// A frame's labels as EXR channels: "instance" (FrameTruth::fish),
// "motion_prev.X/Y" and "motion_next.X/Y".
std::vector<render::NamedChannel> label_channels(const FrameTruth& truth);

// DIR/frame_NNNN.EXT
std::filesystem::path frame_path(const std::filesystem::path& dir, int frame, const char* extension);

// Every file a frame writes in the scene's format.
std::vector<std::filesystem::path> frame_outputs(const Scene& scene, int frame);

// Checks that the frames may be written and creates the output folder:
// without skip_existing or overwrite, a frame that already exists is a
// SceneError; a folder that cannot be created is a runtime error.
void prepare_output(const Scene& scene, const std::vector<int>& frames, const JobOptions& options);

// Renders `frames` (each in [0, scene.frame_count)) into scene.output_dir,
// after prepare_output; calls on_frame after each one. Each frame is claimed (frame_claim.h) while it
// renders, so that processes sharing the folder never render one twice.
// Returns false when stopped early by options.stop or options.abort.
// `rig` is make_scene_fish(scene.fish).rig, built by the caller so that a bad model
// is reported before anything is written.
bool render_frames(const Scene& scene, const swim::Rig& rig, const std::vector<int>& frames, const JobOptions& options,
                   const std::function<void(const FrameReport&)>& on_frame);

}  // namespace finray::app
