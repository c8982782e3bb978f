// finray figures: every figure scene of a folder rendered and composed into
// out/figures/NAME.png, plus a contact sheet of them all.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "app/commands/commands.h"
#include "app/jobs/thread_limit.h"
#include "app/jobs/figures.h"
#include "app/jobs/frame_list.h"
#include "app/scene/json_reader.h"
#include "renderer/image_io.h"

namespace finray::app {

int run_figures(const FiguresArgs& args) {
  std::vector<std::filesystem::path> scenes = figure_scenes(args.scenes);
  if (!args.only.empty()) {
    std::erase_if(scenes, [&](const std::filesystem::path& p) {
      return std::find(args.only.begin(), args.only.end(), p.stem().string()) == args.only.end();
    });
    if (scenes.size() != args.only.size()) throw SceneError("--only: not every figure named is in " + args.scenes);
  }
  if (scenes.empty()) throw SceneError(args.scenes + " holds no figure scenes (fig_*.json)");
  // Load them all first, so that a bad file stops the run before anything renders.
  std::vector<Scene> loaded;
  for (const auto& path : scenes) {
    loaded.push_back(load_scene(path));
    if (!loaded.back().figure) throw SceneError(path.string() + ": a figure scene needs a \"figure\" block");
  }
  const ThreadLimit limit(args.threads);
  std::filesystem::create_directories(args.out);

  constexpr Vec3f kBackground = {0.9f, 0.9f, 0.9f};
  constexpr int kGap = 6;
  std::vector<render::Image> sheet;
  for (std::size_t f = 0; f < loaded.size(); ++f) {
    const Scene& scene = loaded[f];
    const auto start = std::chrono::steady_clock::now();
    std::vector<render::Image> panels;
    PanelRenderer renderer(args.threads);
    for (const FigurePanel& panel : scene.figure->panels) {
      render::RenderSettings settings = panel.scene->settings;
      if (!args.size.empty()) {
        Scene sized = *panel.scene;
        override_size(sized, args.size);
        settings = sized.settings;
      }
      if (args.spp > 0) settings.spp = args.spp;
      panels.push_back(renderer.render(panel, settings).image);
    }
    const render::Image figure = compose(panels, scene.figure->columns, kGap, kBackground);
    const std::filesystem::path out = std::filesystem::path(args.out) / (scenes[f].stem().string() + ".png");
    render::write_png(out, figure, scene.exposure);
    sheet.push_back(fit(figure, 640, 360));
    if (!args.quiet)
      std::fprintf(stderr, "%s  %zu panel%s  %.1f s  (%s)\n", out.string().c_str(), panels.size(),
                   panels.size() == 1 ? "" : "s",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   scene.figure->caption.c_str());
  }
  const std::filesystem::path contact = std::filesystem::path(args.out) / "contact_sheet.png";
  render::write_png(contact, compose(sheet, 4, 2 * kGap, kBackground));
  if (!args.quiet) std::fprintf(stderr, "%s  %zu figures\n", contact.string().c_str(), sheet.size());
  return 0;
}

}  // namespace finray::app
