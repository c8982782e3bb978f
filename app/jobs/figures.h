// The thesis' figures (docs/method.md, "Figures to reproduce"), each a scene in
// scenes/figures/ with a "figure" block: its panels rendered, composed side
// by side, and written as out/figures/NAME.png, with a contact sheet of all.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "swim/pose.h"
#include "app/jobs/render_job.h"
#include "app/scene/scene_file.h"

namespace finray::app {

// The pose a panel draws, and the gait moment it is drawn at (for the camera,
// the lights' time and the fins' axes).
struct PanelPose {
  swim::SwimState state;
  swim::FishPose pose;
};
PanelPose pose_panel(const FigurePanel& panel, const swim::Rig& rig);

struct PanelRender {
  render::Image image, variance;
};
// Renders panels, keeping the rig and its BVH while consecutive panels share
// a scene (a strip's frames), instead of rigging the fish again for each.
class PanelRenderer {
 public:
  explicit PanelRenderer(int threads) : threads_(threads) {}
  // One panel at `settings` (its scene's, with the caller's changes).
  PanelRender render(const FigurePanel& panel, const render::RenderSettings& settings);

 private:
  int threads_;
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<swim::Rig> rig_;
  std::unique_ptr<FrameRenderer> renderer_;
};

// One panel on its own.
PanelRender render_panel(const FigurePanel& panel, const render::RenderSettings& settings, int threads);

// Images side by side in `columns` columns (0: one row), each cell the size
// of the largest, centred, `gap` pixels of `background` between and around.
render::Image compose(const std::vector<render::Image>& images, int columns, int gap, Vec3f background);

// An image scaled by area averaging to fit inside width x height, keeping its aspect.
render::Image fit(const render::Image& image, int width, int height);

// The figure scenes of a folder (fig_*.json), in name order.
std::vector<std::filesystem::path> figure_scenes(const std::filesystem::path& folder);

}  // namespace finray::app
