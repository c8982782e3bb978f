// The figures (app/jobs/figures.h, app/shot/helpers.h): every shipped figure scene
// loads and draws, panels change the figure's scene as they say, the
// helpers keep their topology from frame to frame, and the numbers the
// figures demonstrate hold.
#include "app/shot/scene_fish.h"
#include "app/jobs/figures.h"

#include <gtest/gtest.h>

#include <map>

#include "app/shot/helpers.h"
#include "app/scene/json_reader.h"
#include "swim/measure.h"

namespace finray::app {
using namespace swim;  // the rig and its measures
namespace {

const std::filesystem::path kFigures = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/figures";

Scene figure_scene(const std::string& text) { return parse_scene(text, kFigures / "test.json"); }

TEST(Figures, EveryFigureSceneLoadsAndDrawsItsHelpers) {
  const auto scenes = figure_scenes(kFigures);
  EXPECT_GE(scenes.size(), 15u);
  for (const auto& path : scenes) {
    const Scene scene = load_scene(path);
    ASSERT_TRUE(scene.figure) << path;
    EXPECT_FALSE(scene.figure->caption.empty()) << path;
    for (const FigurePanel& panel : scene.figure->panels) {
      const swim::Rig rig = make_scene_fish(panel.scene->fish).rig;
      const PanelPose posed = pose_panel(panel, rig);
      EXPECT_EQ(posed.pose.positions.size(), rig.model.mesh.positions.size()) << path;
      if (panel.scene->helpers.any()) {
        const Mesh helpers = helper_mesh(panel.scene->helpers, rig, posed.state, posed.pose, 0);
        EXPECT_NO_THROW(validate_mesh(helpers)) << path;
        EXPECT_GT(triangle_count(helpers), 0u) << path;
      }
    }
  }
}

TEST(Figures, PanelsMergeTheirSceneOverTheFigure) {
  const Scene s = figure_scene(R"({
    "extends": "base.json",
    "helpers": { "control_points": true },
    "figure": { "caption": "test", "panels": [
      { "frame": 3 },
      { "rest": true, "scene": { "camera": { "projection": "orthographic", "height": 0.5 } } },
      { "move": { "point": 2, "offset": [0, 0, 0.1], "preserve": true, "steps": 2 } } ] }
  })");
  ASSERT_TRUE(s.figure);
  const auto& p = s.figure->panels;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].frame, 3);
  EXPECT_EQ(p[0].scene->camera.projection, render::Projection::perspective);
  EXPECT_EQ(p[1].scene->camera.projection, render::Projection::orthographic);  // the base's fov superseded
  EXPECT_FLOAT_EQ(p[1].scene->camera.ortho_height, 0.5f);
  EXPECT_TRUE(p[1].scene->helpers.control_points);  // the rest of the figure's scene kept
  EXPECT_FALSE(p[1].scene->figure);
  ASSERT_TRUE(p[2].move);
  EXPECT_EQ(p[2].move->steps, 2);
}

TEST(Figures, ErrorsInAPanelNameTheirPlace) {
  const std::string text =
      "{ \"extends\": \"base.json\",\n"
      "  \"figure\": { \"panels\": [ { \"scene\": {\n"
      "    \"camera\": { \"fvo\": 3 } } } ] } }\n";
  try {
    figure_scene(text);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("test.json:3:17:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean \"fov\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(figure_scene(R"({ "extends": "base.json", "figure": { "panels": [] } })"), SceneError);
  EXPECT_THROW(figure_scene(R"({ "extends": "base.json", "figure": { "panels": [ { "frame": 24 } ] } })"), SceneError);
  EXPECT_THROW(figure_scene(R"({ "extends": "base.json", "figure": { "panels": [
      { "move": { "point": 1, "offset": [0, 0, 1], "steps": 1 } } ] } })"),
               SceneError);
  EXPECT_THROW(figure_scene(R"({ "extends": "base.json", "figure": { "panels": [
      { "rest": true, "move": { "point": 1, "offset": [0, 0, 1] } } ] } })"),
               SceneError);
  // A fin the fish does not have is named when the helpers are drawn.
  const Scene s = figure_scene(R"({ "extends": "base.json", "helpers": { "fin_vertices": ["wing"] } })");
  const swim::Rig rig = make_scene_fish(s.fish).rig;
  try {
    helper_mesh(s.helpers, rig, steady_state(rig.spec.swim, 0), rest_pose(rig), 0);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("pectoral_fin_left"), std::string::npos) << e.what();
  }
}

// A renderer updates the helpers in place: the same vertices and triangles at every frame.
TEST(Figures, HelpersKeepTheirTopologyAsTheFishSwims) {
  const Scene s = figure_scene(R"({ "extends": "base.json",
    "fish": { "gait": { "pectoral_amplitude": 20 } },
    "helpers": { "control_points": true, "rest_control_points": true, "control_polygon": true, "control_curve": true,
                 "sub_axes": true, "bound_vertex": 100, "fin_vertices": ["pectoral_fin_left"],
                 "fin_outlines": ["pectoral_fin_left"], "fin_axes": ["pectoral_fin_left"] } })");
  const swim::Rig rig = make_scene_fish(s.fish).rig;
  const SwimState a = state_at(rig, 0), b = state_at(rig, 7);
  const Mesh ma = helper_mesh(s.helpers, rig, a, pose_at(rig, a), 0);
  const Mesh mb = helper_mesh(s.helpers, rig, b, pose_at(rig, b), 0);
  EXPECT_EQ(ma.positions.size(), mb.positions.size());
  EXPECT_EQ(ma.indices, mb.indices);
  EXPECT_NE(ma.positions, mb.positions);
}

// The outline of a fin sheet is closed: every vertex on it has two outline edges.
TEST(Figures, FinOutlineIsAClosedLoop) {
  const Scene s = figure_scene(R"({ "extends": "base.json" })");
  const swim::Rig rig = make_scene_fish(s.fish).rig;
  for (const fish::FinAxis& fin : rig.fin_axes) {
    const auto edges = fin_outline(rig.model.mesh, fin.vertices);
    ASSERT_GE(edges.size(), 3u) << fin.part;
    std::map<std::uint32_t, int> degree;
    for (const auto& [a, b] : edges) ++degree[a], ++degree[b];
    for (const auto& [v, d] : degree) EXPECT_EQ(d, 2) << fin.part << " vertex " << v;
  }
}

// Figs. 4.2/4.3 on the fin box: the root face stays on the wall, and with the
// same turn of the outer control points clustered root points deform more of
// the fin than even ones.
TEST(Figures, FinBoxDeformsMoreWithClusteredControlPoints) {
  double fraction[2] = {};
  for (int k = 0; k < 2; ++k) {
    const Scene s = load_scene(kFigures / (k == 0 ? "fig_4_2.json" : "fig_4_3.json"));
    const swim::Rig rig = make_scene_fish(s.fish).rig;
    ASSERT_EQ(rig.fins.size(), 1u);
    // Every vertex at z = 0: the root face's (8 + 1) x (2 + 1), and the side faces' edges there.
    EXPECT_EQ(rig.fins[0].roots.size(), 9u * 3u + 2 * 3u + 2 * 9u);
    swim::Rig still = rig;
    still.fins.clear();
    const SwimState state = state_at(rig, 0);
    const FinStats f = measure_fins(rig, pose_at(rig, state), pose_at(still, state));
    EXPECT_LT(f.fin_root_max_displacement, 1e-6);
    fraction[k] = f.fin_deformed_fraction;
  }
  EXPECT_EQ(load_scene(kFigures / "fig_4_2.json").fish.rig.fin_spacing, FinSpacing::even);
  EXPECT_GT(fraction[1], fraction[0] + 0.1);
}

TEST(Figures, ComposeAndFit) {
  render::Image a = render::make_image(4, 2), b = render::make_image(2, 2);
  std::fill(a.pixels.begin(), a.pixels.end(), Vec3f{1, 0, 0});
  std::fill(b.pixels.begin(), b.pixels.end(), Vec3f{0, 1, 0});
  const render::Image row = compose({a, b}, 0, 1, {0, 0, 1});
  EXPECT_EQ(row.width, 2 * 4 + 3);
  EXPECT_EQ(row.height, 2 + 2);
  EXPECT_EQ(row.at(1, 1), (Vec3f{1, 0, 0}));
  EXPECT_EQ(row.at(7, 1), (Vec3f{0, 1, 0}));  // b centred in its 4-wide cell from x = 6
  EXPECT_EQ(row.at(6, 1), (Vec3f{0, 0, 1}));
  EXPECT_EQ(row.at(5, 1), (Vec3f{0, 0, 1}));  // the gap
  const render::Image column = compose({a, b}, 1, 1, {0, 0, 1});
  EXPECT_EQ(column.width, 4 + 2);
  EXPECT_EQ(column.height, 2 * 2 + 3);
  // Area averaging keeps the mean.
  render::Image ramp = render::make_image(9, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 9; ++x) ramp.at(x, y) = Vec3f{float(x), float(y), 1};
  const render::Image small = fit(ramp, 4, 4);
  EXPECT_EQ(small.width, 4);
  EXPECT_EQ(small.height, 1);
  double mean = 0;
  for (const Vec3f& p : small.pixels) mean += p.x / 4;
  EXPECT_NEAR(mean, 4.0, 1e-5);
}

TEST(Figures, PanelRendersWithItsHelpers) {
  Scene s = load_scene(kFigures / "fig_3_1.json");
  const FigurePanel& panel = s.figure->panels.at(0);
  render::RenderSettings settings = panel.scene->settings;
  settings.width = 200, settings.height = 100, settings.spp = 4;
  const PanelRender r = render_panel(panel, settings, 0);
  ASSERT_EQ(r.image.pixels.size(), 200u * 100u);
  // The red control points show: some pixel far redder than the grey studio.
  bool red = false;
  for (const Vec3f& p : r.image.pixels) red = red || (p.x > 3 * p.y && p.x > 3 * p.z && p.x > 0.05f);
  EXPECT_TRUE(red);
}

}  // namespace
}  // namespace finray::app
