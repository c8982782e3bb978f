#include "app/jobs/figures.h"

#include <algorithm>
#include <cmath>

#include "app/scene/json_reader.h"
#include "app/shot/scene_fish.h"

namespace finray::app {

PanelPose pose_panel(const FigurePanel& panel, const swim::Rig& rig) {
  PanelPose out;
  out.state = swim::state_at(rig, panel.frame);
  // At rest, and in a hand-made move of the body axis, the fins hold still.
  if (panel.rest || panel.move) out.state.fins = {};
  if (panel.rest) {
    out.pose = swim::rest_pose(rig);
  } else if (panel.move) {
    const AxisMove& m = *panel.move;
    swim::pose_into(rig, out.state,
                    swim::moved_axis_points(rig, std::size_t(m.point), to_double(m.offset), m.preserve, m.steps),
                    out.pose);
  } else {
    swim::pose_into(rig, out.state, out.pose);
  }
  return out;
}

PanelRender PanelRenderer::render(const FigurePanel& panel, const render::RenderSettings& settings) {
  if (panel.scene != scene_) {
    renderer_.reset();  // it refers to the rig and scene it replaces
    rig_ = std::make_unique<swim::Rig>(make_scene_fish(panel.scene->fish).rig);
    renderer_ = std::make_unique<FrameRenderer>(*panel.scene, *rig_, threads_);
    scene_ = panel.scene;
  }
  const PanelPose posed = pose_panel(panel, *rig_);
  FrameReport report;
  render::RenderedFrame out = renderer_->render(
      {.frame = panel.frame, .settings = settings, .extras = {.variance = true}}, posed.state, posed.pose, report);
  return {std::move(out.image), std::move(out.variance)};
}

PanelRender render_panel(const FigurePanel& panel, const render::RenderSettings& settings, int threads) {
  return PanelRenderer(threads).render(panel, settings);
}

render::Image compose(const std::vector<render::Image>& images, int columns, int gap, Vec3f background) {
  if (images.empty()) return {};
  const int n = int(images.size());
  const int cols = columns > 0 ? std::min(columns, n) : n, rows = (n + cols - 1) / cols;
  int cell_w = 0, cell_h = 0;
  for (const render::Image& im : images) cell_w = std::max(cell_w, im.width), cell_h = std::max(cell_h, im.height);
  render::Image out = render::make_image(cols * cell_w + (cols + 1) * gap, rows * cell_h + (rows + 1) * gap);
  std::fill(out.pixels.begin(), out.pixels.end(), background);
  for (int k = 0; k < n; ++k) {
    const render::Image& im = images[std::size_t(k)];
    const int x0 = gap + (k % cols) * (cell_w + gap) + (cell_w - im.width) / 2;
    const int y0 = gap + (k / cols) * (cell_h + gap) + (cell_h - im.height) / 2;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) out.at(x0 + x, y0 + y) = im.at(x, y);
  }
  return out;
}

render::Image fit(const render::Image& image, int width, int height) {
  const double scale = std::min(double(width) / image.width, double(height) / image.height);
  const int w = std::max(1, int(std::lround(image.width * scale))),
            h = std::max(1, int(std::lround(image.height * scale)));
  render::Image out = render::make_image(w, h);
  // Each output pixel averages the source area it covers, partial pixels weighted.
  const double sx = double(image.width) / w, sy = double(image.height) / h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double x0 = x * sx, x1 = (x + 1) * sx, y0 = y * sy, y1 = (y + 1) * sy;
      Vec3d sum = {};
      double weight = 0;
      for (int j = int(y0); j < std::min(image.height, int(std::ceil(y1))); ++j)
        for (int i = int(x0); i < std::min(image.width, int(std::ceil(x1))); ++i) {
          const double a =
              (std::min(x1, i + 1.0) - std::max(x0, double(i))) * (std::min(y1, j + 1.0) - std::max(y0, double(j)));
          sum += to_double(image.at(i, j)) * a;
          weight += a;
        }
      out.at(x, y) = to_float(sum / weight);
    }
  return out;
}

std::vector<std::filesystem::path> figure_scenes(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("fig_", 0) == 0 && entry.path().extension() == ".json")
      out.push_back(entry.path());
  }
  if (ec) throw SceneError(folder.string() + ": cannot list the figure scenes: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace finray::app
