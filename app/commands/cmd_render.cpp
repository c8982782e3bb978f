// finray render: a scene file to frames (and a video).
#include <unistd.h>

#include <algorithm>
#include <limits>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "app/commands/commands.h"
#include "app/jobs/thread_limit.h"
#include "app/shot/camera_path.h"
#include "app/jobs/frame_list.h"
#include "app/scene/json_reader.h"
#include "app/jobs/labels.h"
#include "core/atomic_file.h"
#include "app/jobs/render_job.h"
#include "app/shot/scene_fish.h"
#include "app/scene/scene_file.h"
#include "app/jobs/shard.h"
#include "app/jobs/video.h"

namespace finray::app {
namespace {

void apply_overrides(const RenderArgs& a, Scene& scene) {
  if (a.preview) {
    // Few samples, denoised, at half size: seconds for a shot's framing.
    constexpr int kPreviewSpp = 8;
    render::RenderSettings& s = scene.settings;
    if (a.size.empty()) s.width = std::max(1, s.width / 2), s.height = std::max(1, s.height / 2);
    s.spp = std::clamp(s.spp, 2, kPreviewSpp);  // two at least, for the denoiser
    s.adaptive.noise_threshold = 0;
    scene.denoise = true;
    std::filesystem::path dir = scene.output_dir;
    if (!dir.has_filename()) dir = dir.parent_path();  // "out/water/"
    scene.output_dir = dir.string() + "-preview";
  }
  if (!a.size.empty()) override_size(scene, a.size);
  if (a.spp > 0) scene.settings.spp = a.spp;
  if (a.denoise) scene.denoise = true;
  if (a.denoise_neighbours >= 0) scene.denoise_neighbours = a.denoise_neighbours, scene.denoise = true;
  if (a.noise_threshold >= 0) scene.settings.adaptive.noise_threshold = float(a.noise_threshold);
  if (a.seed >= 0) scene.settings.seed = std::uint64_t(a.seed);
  if (!a.out.empty()) scene.output_dir = a.out;
  if (!a.format.empty())  // CLI11 has checked it is one of them
    for (const Named<OutputFormat>& f : kOutputFormats)
      if (a.format == f.name) scene.format = f.value;
  if (a.labels) {
    scene.labels = true;
    if (a.format.empty() && scene.format == OutputFormat::png) scene.format = OutputFormat::both;
  }
  if (scene.labels && scene.format == OutputFormat::png)
    throw SceneError("the labels are layers of the EXR frames: give --format exr or both");
}

// On a terminal: one status line, rewritten in place, with a bar and ETA,
// moving within a frame too. Otherwise: one log line per frame, and one at
// least every 10 s while a long frame renders.
class Progress {
 public:
  // `adaptive_threshold` > 0: the samples adaptive sampling took are reported, of `spp` a pixel at most.
  Progress(std::size_t total, bool quiet, double adaptive_threshold, int spp)
      : total_(total), quiet_(quiet), tty_(::isatty(STDERR_FILENO)), threshold_(adaptive_threshold), spp_(spp) {
    if (!quiet_) ticker_ = std::thread([this] { tick(); });
  }
  ~Progress() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ending_ = true;
    }
    wake_.notify_all();
    if (ticker_.joinable()) ticker_.join();
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // What the renderer writes the frame in flight's share into (JobOptions::frame_progress).
  std::atomic<float>* share() { return &share_; }

  void frame(const FrameReport& r) {
    const std::lock_guard<std::mutex> lock(mutex_);
    last_line_ = std::chrono::steady_clock::now();
    ++done_;
    if (r.outcome != FrameOutcome::rendered) {
      ++skipped_;
      if (!quiet_ && !tty_)
        std::fprintf(stderr, "frame %4d  %s\n", r.frame,
                     r.outcome == FrameOutcome::existed ? "exists, kept" : "claimed by another process, skipped");
      return;
    }
    const double seconds = (r.deform_ms + r.bvh_ms + r.render_ms + r.denoise_ms + r.write_ms) / 1000;
    elapsed_ += seconds;
    ++rendered_;
    if (quiet_) return;
    const double eta = elapsed_ / double(rendered_) * double(total_ - done_);
    const double msps = r.render_ms > 0 ? double(r.stats.camera_paths) / (r.render_ms * 1e3) : 0;
    samples_ += double(r.stats.camera_paths), pixels_ += double(r.stats.pixels);
    fewest_ = std::min(fewest_, r.stats.fewest_samples), most_ = std::max(most_, r.stats.most_samples);
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = int(kWidth * done_ / std::max<std::size_t>(1, total_));
      std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu  frame %d in %.2f s  %.1f Msamples/s  eta %d:%02d",
                   std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(kWidth - filled), '.').c_str(), done_, total_, r.frame, seconds, msps,
                   int(eta) / 60, int(eta) % 60);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      const std::string denoise =
          r.denoise_ms > 0 ? ", denoise " + std::to_string(int(r.denoise_ms + 0.5)) + " ms" : "";
      char spp[96] = "";
      if (threshold_ > 0)
        std::snprintf(spp, sizeof spp, "  spp %.1f (%d to %d)", mean_samples(r), r.stats.fewest_samples,
                      r.stats.most_samples);
      std::fprintf(stderr,
                   "frame %4d  %zu/%zu  %.2f s (deform %.0f ms, bvh %.0f ms, render %.0f ms%s, write %.0f ms)"
                   "  %.2f Msamples/s%s  eta %.0f s\n",
                   r.frame, done_, total_, seconds, r.deform_ms, r.bvh_ms, r.render_ms, denoise.c_str(), r.write_ms,
                   msps, spp, eta);
    }
    std::fflush(stderr);
  }
  void finish(bool complete) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && !quiet_ && done_ < total_) std::fprintf(stderr, "\n");
    if (quiet_) return;
    std::fprintf(stderr, "finray: %s, %zu frame(s) rendered in %.1f s, %zu skipped\n", complete ? "done" : "stopped",
                 rendered_, elapsed_, skipped_);
    if (threshold_ > 0 && rendered_ > 0) adaptive_summary();
  }

 private:
  // Twice a second: the bar redrawn with the frame in flight's share (a
  // terminal), or a line when 10 s have passed without one (a log).
  void tick() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(500), [this] { return ending_; })) {
      const float share = share_.load(std::memory_order_relaxed);
      if (done_ >= total_ || share <= 0 || share >= 1) continue;
      const auto now = std::chrono::steady_clock::now();
      if (tty_) {
        constexpr int kWidth = 24;
        const int filled = int(kWidth * (double(done_) + share) / double(std::max<std::size_t>(1, total_)));
        std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu  frame in flight %.0f%%",
                     std::string(std::size_t(filled), '#').c_str(),
                     std::string(std::size_t(kWidth - filled), '.').c_str(), done_, total_, 100.0 * share);
      } else if (now - last_line_ >= std::chrono::seconds(10)) {
        std::fprintf(stderr, "frame %zu/%zu in flight: %.0f%% of its samples traced\n", done_ + 1, total_,
                     100.0 * share);
        last_line_ = now;
      }
      std::fflush(stderr);
    }
  }
  // A frame's samples a pixel: its samples over its pixels (every pixel takes one at least).
  double mean_samples(const FrameReport& r) const {
    return r.stats.pixels > 0 ? double(r.stats.camera_paths) / double(r.stats.pixels) : 0;
  }
  // What adaptive sampling took, and why it saved little where it did.
  void adaptive_summary() const {
    const double mean = pixels_ > 0 ? samples_ / pixels_ : 0, saved = 1 - mean / spp_;
    std::fprintf(stderr,
                 "finray: adaptive sampling took %.1f samples a pixel on average (%d to %d) of %d: %.0f%% saved\n",
                 mean, fewest_, most_, spp_, 100 * saved);
    if (saved < 0.1)
      std::fprintf(stderr,
                   "finray: the noise of most pixels stayed above the threshold (%g of their value) to the last "
                   "sample: raise --noise-threshold, or give --spp fewer samples\n",
                   threshold_);
  }
  std::size_t total_, done_ = 0, rendered_ = 0, skipped_ = 0;
  bool quiet_, tty_;
  double threshold_;
  int spp_;
  double elapsed_ = 0, samples_ = 0, pixels_ = 0;
  int fewest_ = std::numeric_limits<int>::max(), most_ = 0;
  std::atomic<float> share_{0};
  std::mutex mutex_;  // the lines written, and what they say
  std::condition_variable wake_;
  bool ending_ = false;
  std::chrono::steady_clock::time_point last_line_ = std::chrono::steady_clock::now();
  std::thread ticker_;
};

// Ctrl-C once: finish the frame in flight, then stop. Twice, or SIGTERM (a
// scheduler's, before its SIGKILL): stop now, within a sample of each row in
// flight; the frame in flight is dropped, so no file is left half-written.
std::atomic<bool> g_stop{false}, g_abort{false};
extern "C" void on_terminate(int) {
  g_stop.store(true), g_abort.store(true);
  constexpr char kSaid[] = "\nfinray: stopping now, dropping the frame in flight\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kSaid, sizeof kSaid - 1);
}
extern "C" void on_interrupt(int) {
  if (g_stop.exchange(true)) {
    g_abort.store(true);
    return;
  }
  // Said at once (write(2) is safe in a signal handler; stdio is not).
  constexpr char kSaid[] = "\nfinray: stopping after the frame in flight; Ctrl-C again stops now, dropping it\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kSaid, sizeof kSaid - 1);
}

// The frames this process renders, after every option has been checked
// against the scene and the others (all of it before the first sample).
std::vector<int> checked_frames(const RenderArgs& args, Scene& scene, Shard& shard) try {
  apply_overrides(args, scene);
  shard = resolve_shard(args.shard, [](const char* name) { return std::getenv(name); });
  // A preview without --frames looks at the shot's first, middle and last
  // frames: its framing, in seconds rather than the whole shot's minutes.
  const int n = scene.frame_count;
  const std::string which = args.preview && args.frames.empty() && n > 3
                                ? "0," + std::to_string(n / 2) + "," + std::to_string(n - 1)
                                : args.frames;
  std::vector<int> frames = shard_frames(frames_to_render(which, n), shard);
  if (args.skip_existing && args.overwrite) throw SceneError("--skip-existing and --overwrite exclude each other");
  if (!args.video.empty() && shard.count > 1) throw SceneError("--video needs the whole shot, not a shard");
  // What --video needs is known before the first sample, not after the last frame.
  if (!args.video.empty() && scene.format == OutputFormat::exr) throw SceneError(kVideoNeedsPng);
  if (!args.video.empty() && (frames.empty() || frames.back() - frames.front() + 1 != int(frames.size())))
    throw SceneError("--video needs a contiguous range of frames, and --frames " + which +
                     " is not one: give --frames A-B, or no --frames for the whole shot");
  if (!denoise_has_samples(scene)) throw SceneError(kDenoiseNeedsSamples);
  return frames;
} catch (const SceneError& e) {
  throw OptionError(args.command, e.what());
}

// What a request that will take hours costs, said before it starts: its
// camera paths, and the least time they take at the rate a fast CPU traces
// the simplest scene (the water's cost more). Nothing for one that takes
// less than ten minutes a frame and an hour in all.
std::optional<std::string> cost_warning(const Scene& scene, std::size_t frames) {
  constexpr double kFastest = 20e6;  // camera paths a second
  const render::RenderSettings& s = scene.settings;
  const double per_frame = double(s.width) * double(s.height) * double(s.spp), frame_s = per_frame / kFastest;
  if (frame_s < 600 && frame_s * double(frames) < 3600) return std::nullopt;
  auto duration = [](double seconds) {
    char d[32];
    if (seconds < 7200) std::snprintf(d, sizeof d, "%.0f minutes", seconds / 60);
    else std::snprintf(d, sizeof d, "%.0f hours", seconds / 3600);
    return std::string(d);
  };
  // Adaptive sampling may stop pixels early: spp is then what they may take.
  const char* may = s.adaptive.noise_threshold > 0 ? "up to " : "";
  char text[340];
  std::snprintf(text, sizeof text,
                "%dx%d at %d spp is %s%.3g camera paths a frame: %s%s or more a frame, %s%s or more for the %zu "
                "frame(s), at the 20 million a second a fast CPU traces (fewer --spp, or --noise-threshold, cost less)",
                s.width, s.height, s.spp, may, per_frame, may, duration(frame_s).c_str(), may,
                duration(frame_s * double(frames)).c_str(), frames);
  return text;
}

// Renders `scene` as `args` say: its frames, then the video.
int render_scene(const RenderArgs& args, Scene& scene) {
  Shard shard;
  const std::vector<int> frames = checked_frames(args, scene, shard);

  const ThreadLimit limit(args.threads);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_terminate);

  Progress progress(frames.size(), args.quiet, scene.settings.adaptive.noise_threshold, scene.settings.spp);
  const JobOptions options{.threads = args.threads,
                           .skip_existing = args.skip_existing,
                           // A preview's own folder holds previews alone: each replaces the last.
                           .overwrite = args.overwrite || (args.preview && args.out.empty() && !args.skip_existing),
                           .stale_claim_s = args.claim_timeout_s,
                           .stop = &g_stop,
                           .abort = &g_abort,
                           .frame_progress = progress.share()};
  // Everything that can be wrong with the input is found before anything is written.
  const SceneFish fish = make_scene_fish(scene.fish);
  const swim::Rig& rig = fish.rig;
  prepare_output(scene, frames, options);
  for (const std::string& w : fish.warnings) std::fprintf(stderr, "%s: warning: %s\n", args.scene.c_str(), w.c_str());
  if (const std::optional<std::string> w = scene.figure ? std::nullopt : framing_warning(scene, rig))
    std::fprintf(stderr, "%s: warning: %s\n", args.scene.c_str(), w->c_str());
  if (const std::optional<std::string> w = cost_warning(scene, frames.size()))
    std::fprintf(stderr, "%s: warning: %s\n", args.scene.c_str(), w->c_str());
  if (!args.quiet)
    std::fprintf(
        stderr, "finray: rendering %zu frame(s) of %s at %dx%d, %d spp, to %s%s\n", frames.size(), args.scene.c_str(),
        scene.settings.width, scene.settings.height, scene.settings.spp, scene.output_dir.string().c_str(),
        shard.count > 1 ? (" (shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + ")").c_str()
                        : "");
  const bool complete =
      frames.empty() || render_frames(scene, rig, frames, options, [&](const FrameReport& r) { progress.frame(r); });
  progress.finish(complete);
  if (!complete) {
    if (!args.quiet)
      std::fprintf(stderr,
                   "finray: the frames written are complete; to go on, run the same command with "
                   "--skip-existing\n");
    return 130;  // 128 + SIGINT, as shells report an interrupted command
  }
  if (!args.video.empty()) {
    make_video(scene.output_dir, frames.front(), int(frames.size()), scene.frame_rate, args.video);
    if (!args.quiet) std::fprintf(stderr, "finray: wrote %s\n", args.video.c_str());
  }
  return 0;
}

}  // namespace

int run_render(const RenderArgs& args) {
  Scene scene = load_scene(args.scene);
  return render_scene(args, scene);
}

int run_dataset(const RenderArgs& args) {
  RenderArgs a = args;
  a.labels = true;
  const JsonDocument doc = load_json(args.scene);
  Scene base = read_scene(doc);
  const int shots = args.count > 0 ? args.count : base.variations ? base.variations->count : 1;
  std::vector<ShotFolder> folders;
  const std::vector<int> frames = [&] {
    try {
      if (!args.video.empty()) throw SceneError("--video: a dataset's shots make no video; render a shot for one");
      return frames_to_render(args.frames, base.frame_count);
    } catch (const SceneError& e) {
      throw OptionError("dataset", e.what());
    }
  }();
  if (shots == 1 && !base.variations) {  // the scene as it is, into --out
    folders.push_back({".", base.frame_count, frames});
    if (const int status = render_scene(a, base)) return status;
  } else {
    // Shots, not frames, are shared between processes: each renders whole shots.
    const Shard shard = resolve_shard(args.shard, [](const char* name) { return std::getenv(name); });
    a.shard = "0/1";
    const Variations none;
    for (int k = 0; k < shots; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "shot_%04d", k);
      folders.push_back({name, base.frame_count, frames});
      if (k % shard.count != shard.index) continue;
      nlohmann::json drawn;
      Scene scene = read_scene(shot_document(doc, base.variations ? *base.variations : none, k, drawn));
      const std::filesystem::path folder = std::filesystem::path(args.out) / name;
      a.out = folder.string();
      create_parent_folder(folder / "shot.json");
      write_text_atomically(folder / "shot.json", [&](std::ofstream& out) { out << drawn.dump(2); });
      if (const int status = render_scene(a, scene)) return status;
    }
  }
  const std::size_t images = write_dataset_files(args.out, folders);
  if (!args.quiet)
    std::fprintf(stderr, "finray: %s: %zu labelled image(s) of %d shot(s) in annotations.json\n", args.out.c_str(),
                 images, shots);
  return 0;
}

}  // namespace finray::app
