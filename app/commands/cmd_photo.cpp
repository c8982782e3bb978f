// finray fish-from-photo: a rigged, textured fish from a side photograph, as
// a glTF model any scene can swim (fish.model).
#include <cstdio>

#include "app/commands/commands.h"
#include "core/atomic_file.h"
#include "app/scene/photo_source.h"
#include "fish/gltf_writer.h"
#include "renderer/image_io.h"

namespace finray::app {
namespace {

// What the photograph gave, in words; `colours`: each fin found with its
// colour in the parts picture.
void print_photo_report(const fish::PhotoReport& r, const fish::FishModel& model, bool colours) {
  std::printf("  head %s (%s), level within %.1f degrees; %.3g mm a pixel; snout to fork %.0f %% of the length\n",
              r.head_right ? "right" : "left", r.head_found ? "found" : "given", double(std::abs(r.tilt_deg)),
              double(r.metres_per_pixel) * 1000, double(r.fork_fraction) * 100);
  std::printf("  length %.3f m (snout to tail), width %.2f of the depth%s\n", double(model.length), double(r.width),
              r.width_from_top ? " (from the top view)" : "");
  std::printf("  eye %s at (%.0f, %.0f), radius %.1f px\n", r.eye_found ? "found" : "placed", double(r.eye.x),
              double(r.eye.y), double(r.eye_radius));
  if (r.second_eye)
    std::printf("  second eye found at (%.0f, %.0f)\n", double(r.second_eye->x), double(r.second_eye->y));
  std::printf("  fins:");
  for (const fish::PhotoFin& f : r.fins)
    if (f.added) std::printf(" %s (added)", f.part.c_str());
    else if (!colours || f.colour < 0) std::printf(" %s (%.1f cm2)", f.part.c_str(), double(f.area) * 1e4);
    else
      std::printf(" %s (%.1f cm2, %s)", f.part.c_str(), double(f.area) * 1e4,
                  fish::kPhotoPartColours[f.colour % fish::kPhotoPartColourCount].name);
  std::printf("\n  mesh: %zu vertices, %zu triangles\n", model.mesh.positions.size(), triangle_count(model.mesh));
}

}  // namespace

int run_fish_from_photo(const PhotoArgs& args) {
  const fish::PhotoFish built = build_photo_fish(args.photo);
  for (const std::string& w : built.warnings) std::fprintf(stderr, "finray: warning: %s\n", w.c_str());
  const fish::FishModel& model = built.model;
  fish::GltfAnimation anim{.name = std::filesystem::path(args.photo.image).stem().string(),
                           .mesh = model.mesh,
                           .materials = model.materials,
                           .textures = photo_texture_files(built.texture, model.materials.size()),
                           .positions = {model.mesh.positions},
                           .normals = {model.mesh.normals},
                           .times = {0},
                           .fins = model.fins};
  create_parent_folder(args.out);
  for (const std::string& w : fish::write_gltf(args.out, anim))
    std::fprintf(stderr, "finray: warning: %s\n", w.c_str());
  std::printf("finray: %s -> %s\n", args.photo.image.string().c_str(), args.out.c_str());
  const bool parts = !args.parts.empty();
  if (parts) {
    create_parent_folder(args.parts);
    const fish::PhotoTexture& p = built.parts;
    render::write_texture_png(args.parts, render::Image{p.width, p.height, p.rgb});
    std::printf("finray: the parts found -> %s (the fins' colours below; a fringe %s)\n", args.parts.c_str(),
                fish::kPhotoFringeColour.name);
  }
  print_photo_report(built.report, model, parts);
  return 0;
}

}  // namespace finray::app
