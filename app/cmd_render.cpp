// finray render: a scene file to frames (and a video).
#include <tbb/global_control.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "app/json_reader.h"
#include "app/render_job.h"
#include "app/scene_file.h"
#include "app/video.h"

namespace finray::app {
namespace {

void apply_overrides(const RenderArgs& a, Scene& scene) {
  if (!a.size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 || h < 1 ||
        w > 16384 || h > 16384)
      throw SceneError("--size \"" + a.size + "\": expected WIDTHxHEIGHT, e.g. 640x360");
    scene.settings.width = w;
    scene.settings.height = h;
  }
  if (a.spp > 0) scene.settings.spp = a.spp;
  if (!a.out.empty()) scene.output_dir = a.out;
  if (!a.format.empty())
    scene.format = a.format == "png" ? OutputFormat::png : (a.format == "exr" ? OutputFormat::exr : OutputFormat::both);
}

// One line per frame; on a terminal the line is rewritten in place.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(::isatty(STDERR_FILENO)) {}
  void frame(const FrameReport& r) {
    ++done_;
    const double seconds = (r.deform_ms + r.bvh_ms + r.render_ms + r.write_ms) / 1000;
    elapsed_ += seconds;
    const double eta = elapsed_ / double(done_) * double(total_ - done_);
    const double msps = double(r.stats.camera_paths) / (r.render_ms * 1e3);
    std::fprintf(stderr, "%sframe %4d  %zu/%zu  %.2f s (deform %.0f ms, bvh %.0f ms, render %.0f ms, write %.0f ms)"
                         "  %.2f Msamples/s  eta %.0f s%s",
                 tty_ ? "\r\033[K" : "", r.frame, done_, total_, seconds, r.deform_ms, r.bvh_ms, r.render_ms,
                 r.write_ms, msps, eta, tty_ && done_ < total_ ? "" : "\n");
    std::fflush(stderr);
  }
  double elapsed() const { return elapsed_; }

 private:
  std::size_t total_, done_ = 0;
  bool tty_;
  double elapsed_ = 0;
};

}  // namespace

int run_render(const RenderArgs& args) {
  Scene scene = load_scene(args.scene);
  apply_overrides(args, scene);
  const std::vector<int> frames = frames_to_render(args.frames, scene.frame_count);

  std::unique_ptr<tbb::global_control> limit;
  if (args.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);

  std::fprintf(stderr, "finray: rendering %zu frame(s) of %s at %dx%d, %d spp, to %s\n", frames.size(),
               args.scene.c_str(), scene.settings.width, scene.settings.height, scene.settings.spp,
               scene.output_dir.string().c_str());
  Progress progress(frames.size());
  render_frames(scene, frames, args.threads, [&](const FrameReport& r) { progress.frame(r); });
  std::fprintf(stderr, "finray: done, %zu frame(s) in %.1f s\n", frames.size(), progress.elapsed());
  if (!args.video.empty()) {
    if (frames.back() - frames.front() + 1 != int(frames.size()) || scene.format == OutputFormat::exr)
      throw SceneError("--video needs a contiguous range of PNG frames");
    make_video(scene.output_dir, frames.front(), int(frames.size()), scene.frame_rate, args.video);
    std::fprintf(stderr, "finray: wrote %s\n", args.video.c_str());
  }
  return 0;
}

}  // namespace finray::app
