#include "fish/fin_box.h"

#include <stdexcept>

#include "core/shapes.h"

namespace finray::fish {

FishModel make_fin_box(float length) {
  if (!(length > 0)) throw std::invalid_argument("fin box: the length must be positive");
  const float s = length;
  FishModel model;
  Mesh& mesh = model.mesh;
  mesh.parts = {{"body", 0}, {"pectoral_left", 1}};
  // The wall: the body, which the fin joins.
  append_box(mesh, Vec3f{-0.5f, -0.2f, -0.04f} * s, Vec3f{0.5f, 0.2f, 0.0f} * s, {8, 4, 1}, 0);
  // The fin: a box 0.45 long across the wall, 0.12 wide along it, 0.03 thick,
  // finely divided along its length so that the deformation shows.
  const std::uint32_t first = std::uint32_t(mesh.positions.size());
  append_box(mesh, Vec3f{-0.06f, -0.015f, 0.0f} * s, Vec3f{0.06f, 0.015f, 0.45f} * s, {8, 2, 60}, 1);
  FinAxis fin;
  fin.part = "pectoral_left";
  fin.kind = FinKind::pectoral;
  for (std::uint32_t i = first; i < mesh.positions.size(); ++i) {
    fin.vertices.push_back(i);
    if (mesh.positions[i].z == 0) fin.roots.push_back(i);  // the root face, on the wall
  }
  fin.root = {0, 0, 0};
  fin.tip = Vec3f{0, 0, 0.45f} * s;
  fin.reference = {0, 1, 0};
  fin.hinge = {0, 1, 0};  // rowing swings the tip fore and aft, along the wall
  fin.side = 1;
  model.fins = {fin};
  model.materials = {
      {.name = "wall", .base_color = {0.55f, 0.55f, 0.58f}, .roughness = 0.7f},
      {.name = "fin", .base_color = {0.85f, 0.78f, 0.62f}, .roughness = 0.5f},
  };
  model.axis_start = Vec3f{-0.5f, 0, -0.02f} * s;
  model.axis_end = Vec3f{0.5f, 0, -0.02f} * s;
  model.length = s;
  return model;
}

}  // namespace finray::fish
