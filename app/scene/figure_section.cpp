// The scene file's sections for the thesis' figures: helpers drawn over the
// fish, and a figure's panels.
#include "app/scene/scene_sections.h"

namespace finray::app {
namespace {

// A panel's hand-made move of one of the body axis' `n` control points.
AxisMove read_move(JsonReader move, int n) {
  AxisMove m;
  if (!move.has("point") || !move.has("offset")) move.fail("", "a move needs a \"point\" and an \"offset\"");
  m.point = move.integer("point", m.point, 0, n - 1);
  m.offset = move.vec3("offset", {});
  m.preserve = move.boolean("preserve", m.preserve);
  m.steps = move.integer("steps", m.steps, -1, n);
  if (move.has("steps") && !m.preserve)
    move.fail("steps", "\"steps\" are steps of distance preservation: give \"preserve\": true");
  move.finish();
  return m;
}

}  // namespace

HelperDesc read_helpers(JsonReader helpers) {
  HelperDesc h;
  h.control_points = helpers.boolean("control_points", h.control_points);
  h.rest_control_points = helpers.boolean("rest_control_points", h.rest_control_points);
  h.control_polygon = helpers.boolean("control_polygon", h.control_polygon);
  h.control_curve = helpers.boolean("control_curve", h.control_curve);
  h.sub_axes = helpers.boolean("sub_axes", h.sub_axes);
  if (helpers.has("bound_vertex")) h.bound_vertex = std::uint32_t(helpers.integer("bound_vertex", 0, 0));
  h.fin_vertices = helpers.strings("fin_vertices");
  h.fin_outlines = helpers.strings("fin_outlines");
  h.fin_axes = helpers.strings("fin_axes");
  h.fish_alpha = float(helpers.number("fish_alpha", h.fish_alpha, 0.02, 1));
  h.scale = float(helpers.number("scale", h.scale, 0.01, 100));
  helpers.finish();
  return h;
}

Figure read_figure(JsonReader figure, const JsonDocument& doc, const Scene& scene) {
  Figure fig;
  fig.caption = figure.string("caption", fig.caption);
  fig.columns = figure.integer("columns", fig.columns, 0, 64);
  // Each panel's scene: this one, or with the panel's "scene" merged over it.
  const auto shared_base = std::make_shared<const Scene>(scene);
  std::vector<JsonReader> panels = figure.objects("panels");
  if (panels.empty()) figure.fail("panels", "a figure needs at least one panel");
  for (std::size_t k = 0; k < panels.size(); ++k) {
    JsonReader& panel = panels[k];
    FigurePanel p;
    p.scene = shared_base;
    if (panel.has("scene")) {
      panel.object("scene");  // read below, merged over the figure's scene
      p.scene = std::make_shared<const Scene>(
          read_scene(overlay(doc, "/figure/panels/" + std::to_string(k) + "/scene", "figure")));
    }
    p.frame = panel.integer("frame", p.frame, 0, p.scene->frame_count - 1);
    p.rest = panel.boolean("rest", p.rest);
    if (panel.has("move")) p.move = read_move(panel.object("move"), p.scene->fish.rig.control_points);
    if (p.rest && p.move) panel.fail("move", "a panel is either at \"rest\" or has a \"move\", not both");
    panel.finish();
    fig.panels.push_back(std::move(p));
  }
  figure.finish();
  return fig;
}

}  // namespace finray::app
