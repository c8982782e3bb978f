// The scene file: one JSON document describing a shot (see docs/scene-format.md).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/scene/fish_section.h"
#include "app/scene/school_section.h"
#include "app/scene/variations.h"
#include "app/scene/json_reader.h"
#include "renderer/scene.h"

namespace finray::app {

enum class OutputFormat { png, exr, both };

// A sea floor under the fish: a displaced grid with its own material (app/shot/props.h).
enum class FloorKind { sand, rock };
struct FloorDesc {
  float height = -0.5f;  // y of the mean floor, metres
  float size = 8;        // side of the square, metres, centred under the fish's start
  FloorKind kind = FloorKind::sand;
  int resolution = 320;  // grid vertices per side
};

// A camera keyframe: where the camera is at a time of the shot.
struct CameraKey {
  double time = 0;  // seconds from the first frame
  Vec3f position, look_at;
  float fov_deg = 40;
};

// Drawings of the rig over the fish, as real geometry (the thesis' figures):
// sizes are fractions of the body length, times `scale`.
struct HelperDesc {
  bool control_points = false;                // red spheres at the body axis' control points
  bool rest_control_points = false;           // grey spheres where they are at rest
  bool control_polygon = false;               // white lines joining the control points
  bool control_curve = false;                 // a yellow tube along the control curve
  bool sub_axes = false;                      // each control point's frame: e1, e2, e3 as red, green, blue arrows
  std::optional<std::uint32_t> bound_vertex;  // this vertex P, its M(t) and its u e2, v e3 (Fig. 3.3)
  std::vector<std::string> fin_vertices;      // these fins' vertices as small red spheres (Fig. 4.4)
  std::vector<std::string> fin_outlines;      // these fins' outlines as white lines (Fig. 4.5)
  std::vector<std::string> fin_axes;          // these fins' control points (red) and axis (yellow) (Figs. 4.2, 4.5)
  float fish_alpha = 1;                       // below 1 the fish is see-through (blended), to show what is inside
  float scale = 1;
  bool any() const {
    return control_points || rest_control_points || control_polygon || control_curve || sub_axes || bound_vertex ||
           !fin_vertices.empty() || !fin_outlines.empty() || !fin_axes.empty();
  }
};

// A hand-made move of one body control point, as the thesis draws it (Figs.
// 3.4, 3.5): P_i moved by `offset` (metres, world), then with `preserve` the
// distance preservation walk, stopped after `steps` placements (-1: all).
struct AxisMove {
  int point = 0;
  Vec3f offset;
  bool preserve = false;
  int steps = -1;
};

struct Scene;

// One picture of a figure: the figure's scene with the panel's changes
// ("scene" in the file, merged over it), posed at a frame of its shot, at
// rest, or by a hand-made move.
struct FigurePanel {
  std::shared_ptr<const Scene> scene;
  int frame = 0;
  bool rest = false;  // the undeformed fish
  std::optional<AxisMove> move;
};

// A figure of the thesis (docs/method.md, "Figures to reproduce"): its panels side
// by side in `columns` columns (0: all in one row).
struct Figure {
  std::string caption;
  int columns = 0;
  std::vector<FigurePanel> panels;
};

// Why a denoised render needs two samples a pixel or more, for its errors.
// The refusal of --video with EXR frames alone (a video is made of PNG frames).
inline constexpr const char* kVideoNeedsPng =
    "--video makes its video of the PNG frames, and --format exr writes none: give --format png or both";
inline constexpr const char* kDenoiseNeedsSamples =
    "denoising needs at least 2 samples per pixel, or \"denoise_neighbours\" of 1 or more: each pixel's noise is "
    "estimated from its samples (with its neighbouring frames', pooled)";

struct Scene {
  std::filesystem::path path;        // the scene file, for messages
  int frame_count = 48;              // frames in the shot
  double frame_rate = 24;            // frames per second
  render::RenderSettings settings;   // size, samples, depth, seed
  float exposure = 0;                // stops, applied before tonemapping PNGs
  bool denoise = false;              // frames are denoised (renderer/denoise.h); EXRs keep the noisy beauty too
  int denoise_neighbours = 0;        // frames each side whose samples a frame's denoiser pools (sample_pool.h)
  std::filesystem::path output_dir;  // resolved against the scene file's folder
  OutputFormat format = OutputFormat::png;
  render::Camera camera;
  bool camera_follows = false;         // the camera moves with the fish as it travels
  bool camera_on_school = false;       // the camera moved to aim at the school's centre at frame 0
  bool camera_frames = false;          // the camera is aimed at the fish and moved to frame it (camera_path.h)
  std::vector<CameraKey> camera_keys;  // when not empty, the camera moves through these (in time order)
  render::Lights lights;
  std::optional<render::Medium> water;  // the participating medium, if any
  std::optional<FloorDesc> floor;
  float shutter = 0;    // open fraction of each frame interval (0: no motion blur; 0.5: a 180° shutter)
  int png_bits = 8;     // 8 or 16
  bool labels = false;  // the EXR adds each pixel's fish and its motion (FrameTruth)
  FishDesc fish;
  std::optional<SchoolDesc> school;  // many fish moving together, instead of the one fish
  HelperDesc helpers;
  std::optional<Figure> figure;          // a figure's scene (scenes/figures/); a panel's scene has none
  std::optional<Variations> variations;  // what a dataset's shots draw from (finray dataset)
};

// Whether each denoised pixel has the two samples its noise is estimated
// from: its own, or its neighbouring frames' pooled with them.
inline bool denoise_has_samples(const Scene& scene) {
  return !scene.denoise || scene.settings.spp >= 2 || scene.denoise_neighbours > 0;
}

// The water preset of that name (kWaterTypes, app/scene/scene_sections.h; docs/scene-format.md), or none.
std::optional<render::Medium> water_preset(const std::string& name);

// "png", "exr" or "both" (as the scene file and --format spell them).
constexpr Named<OutputFormat> kOutputFormats[] = {
    {"png", OutputFormat::png}, {"exr", OutputFormat::exr}, {"both", OutputFormat::both}};

// Throws SceneError naming file, line and column for anything wrong:
// bad JSON, an unknown key, a wrong type, a value out of range.
Scene load_scene(const std::filesystem::path& path);
Scene parse_scene(const std::string& text, const std::filesystem::path& path);
Scene read_scene(const JsonDocument& doc);

}  // namespace finray::app
