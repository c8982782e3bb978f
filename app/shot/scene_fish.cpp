#include "app/shot/scene_fish.h"

#include <cstdio>
#include <memory>
#include <new>
#include <stdexcept>

#include "app/scene/json_reader.h"
#include "app/scene/photo_source.h"
#include "fish/fin_box.h"
#include "fish/species.h"
#include "renderer/image_io.h"
#include "renderer/ray_scene.h"
#include "swim/measure.h"
#include "swim/track.h"

namespace finray::app {
namespace {

// A model's textures are read at most this many texels on a side (a fish
// filling a 4K frame shows no finer), box-filtered down as they are read.
constexpr int kMaxTextureSide = 4096;

// Each textured material takes its textures (with their mip pyramids) for
// the renderer to sample at the mesh's uvs, per pixel.
std::vector<std::string> attach_textures(fish::GltfFish& f) {
  std::vector<std::string> warnings;
  const Mesh& mesh = f.model.mesh;
  // The texture of `image`; with `alpha`, its alpha channel too (when it has one).
  auto load = [&](std::size_t m, const fish::TextureImage& image, bool data,
                  std::shared_ptr<const Texture>* alpha = nullptr) -> std::shared_ptr<const Texture> {
    if (image.empty()) return nullptr;
    if (mesh.uvs.empty()) {
      warnings.push_back("material \"" + f.model.materials[m].name + "\": a texture but no TEXCOORD_0, not used");
      return nullptr;
    }
    if (!image.bytes && !std::filesystem::is_regular_file(image.file)) {
      warnings.push_back("texture " + image.file.string() + " is missing, not used");
      return nullptr;
    }
    std::optional<render::Image> a;
    render::Image img;
    render::ImageNotes notes;
    const std::string name = image.bytes ? image.name : image.file.string();
    try {
      img = image.bytes ? render::read_image(*image.bytes, image.mime, image.name, data, alpha ? &a : nullptr, &notes,
                                             kMaxTextureSide)
                        : render::read_image(image.file, data, alpha ? &a : nullptr, &notes, kMaxTextureSide);
    } catch (const std::bad_alloc&) {  // out of memory is not the file's fault: exit 1, not a scene error
      throw;
    } catch (const std::exception& e) {
      warnings.push_back(std::string(e.what()) + ", not used");
      return nullptr;
    }
    if (img.width != notes.file_width || img.height != notes.file_height)
      warnings.push_back("texture " + name + " is " + std::to_string(notes.file_width) + " x " +
                         std::to_string(notes.file_height) + " pixels: read at " + std::to_string(img.width) + " x " +
                         std::to_string(img.height) +
                         ", as fine as a fish in a 4K frame shows (a smaller file "
                         "loads sooner)");
    if (!notes.damage.empty()) warnings.push_back("texture " + name + " is damaged: " + notes.damage);
    if (a) *alpha = std::make_shared<Texture>(a->width, a->height, std::move(a->pixels));
    return std::make_shared<Texture>(img.width, img.height, std::move(img.pixels));
  };
  for (std::size_t m = 0; m < f.textures.size(); ++m) {
    Material& material = f.model.materials[m];
    // A cut-out material takes its alpha from the base colour texture.
    material.base_color_texture = load(m, f.textures[m].base_color, false,
                                       material.alpha_mode != AlphaMode::opaque ? &material.alpha_texture : nullptr);
    material.normal_texture = load(m, f.textures[m].normal, true);
    material.metallic_roughness_texture = load(m, f.textures[m].metallic_roughness, true);
    material.emission_texture = load(m, f.textures[m].emissive, false);
    material.normal_scale = f.textures[m].normal_scale;
  }
  return warnings;
}

// The fins that move on their own, in fish coordinates. Fins found as cards
// are refined (the model gains vertices) so that they bend.
std::vector<fish::FinAxis> choose_fins(const FishDesc& desc, fish::FishModel& model,
                                       std::vector<std::string>& warnings) {
  std::vector<fish::FinAxis> fins;
  // A model file finray wrote names its fins (fish/gltf_writer.h): they are the model's.
  const FinSource source =
      desc.fin_source == FinSource::model && !model.fins.empty() ? FinSource::model : fin_source(desc);
  if (source == FinSource::model) fins = model.fins;
  if (source == FinSource::automatic) {
    std::vector<std::string> skipped;
    std::vector<fish::FoundFin> found = fish::find_fins(model, mesh_ray_cast(model.mesh), {}, &skipped);
    if (fish::refine_coarse_fins(model, found))
      skipped.clear(), found = fish::find_fins(model, mesh_ray_cast(model.mesh), {}, &skipped);
    for (const fish::FoundFin& f : found) fins.push_back(f.fin);
    for (const std::string& s : skipped) warnings.push_back(fish_name(desc) + ": a found " + s);
  }
  for (const fish::FinRegion& r : desc.fin_regions) {
    try {
      fins.push_back(fish::fit_fin_axis(model, r.kind, fish::select_vertices(model.mesh, r), r.name, r.side));
    } catch (const std::invalid_argument& e) {
      throw SceneError(desc.place.error(e.what()));
    }
  }
  return fins;
}

// A model whose body is not the size of any fish: most often a file in
// centimetres or millimetres read as metres (glTF's unit).
std::optional<std::string> size_warning(float length, const FishDesc& desc) {
  if (length >= 0.01f && length <= 20) return std::nullopt;
  char m[400];
  std::snprintf(m, sizeof m, "%s: the fish is %.4g m long from snout to tail%s: %s",
                desc.model.filename().string().c_str(), double(length),
                desc.length_given || desc.scale != 1 ? " as scaled" : "",
                length > 20 ? "if the file is in centimetres, give fish.scale 0.01 (in millimetres, 0.001), or "
                              "fish.length in metres"
                            : "give fish.length in metres, or fish.scale");
  return m;
}

// The fish's tracked swim fitted to its rig, over the whole track.
void attach_replay(const FishDesc& desc, SceneFish& fish) {
  const double rate = desc.rig.swim.frame_rate, end = std::max(0.0, desc.tracked->times.back());
  const std::string name = desc.track->file.filename().string() + ": ";
  std::shared_ptr<swim::TrackReplay> replay;
  try {
    replay = std::make_shared<swim::TrackReplay>(
        swim::make_replay(fish.rig, *desc.tracked, int(std::ceil(end * rate)) + 1, rate, desc.track->options));
  } catch (const std::invalid_argument& e) {
    throw SceneError(desc.track->file.string() + ": error: " + e.what());
  }
  for (const std::string& w : replay_warnings(replay->report, desc.track->options)) fish.warnings.push_back(name + w);
  fish.rig.replay = std::move(replay);
}

}  // namespace

std::optional<std::string> wave_warning(const swim::Rig& rig) {
  const std::optional<swim::WaveMismatch> w = swim::wave_not_carried(rig);
  if (!w) return std::nullopt;
  char m[320];
  std::snprintf(m, sizeof m,
                "the gait asks for a wavelength of %.2f body lengths, but a body axis of %d control points carries "
                "%.2f: %s",
                w->asked, w->control_points, w->measured,
                w->enough ? ("give fish.axis.control_points " + std::to_string(w->enough) + " or more").c_str()
                          : "no axis of up to 15 control points carries it");
  return m;
}

std::vector<fish::GltfFish::MaterialTextures> export_textures(const SceneFish& fish) {
  return fish.photo_texture ? photo_texture_files(*fish.photo_texture, fish.rig.model.materials.size())
                            : fish.texture_files;
}

fish::RayCast mesh_ray_cast(const Mesh& mesh) {
  auto rays = std::make_shared<render::RayScene>(1);
  rays->add_mesh(mesh.positions, mesh.indices, false);
  rays->commit();
  return [rays](Vec3f origin, Vec3f dir, float t_max) -> std::optional<fish::RayHit> {
    render::Hit hit;
    if (!rays->intersect(origin, dir, 0, t_max, 0, hit)) return std::nullopt;
    return fish::RayHit{hit.t, hit.ng, hit.primitive};
  };
}

SceneFish make_scene_fish(const FishDesc& desc) {
  SceneFish fish;
  fish::FishModel model;
  std::vector<fish::FinAxis> fins;
  if (desc.photo) {
    try {
      fish::PhotoFish built = build_photo_fish(*desc.photo);
      model = std::move(built.model);
      fish.warnings = std::move(built.warnings);
      fish.photo_texture = std::make_shared<const fish::PhotoTexture>(std::move(built.texture));
    } catch (const std::bad_alloc&) {  // out of memory is not the file's fault: exit 1, not a scene error
      throw;
    } catch (const std::exception& e) {  // the builder's messages name the file
      throw SceneError(e.what());
    }
  } else if (desc.model.empty()) {
    if (desc.species == fish::kFinBox) {
      model = fish::make_fin_box(desc.length);
    } else {
      const fish::Species* species = fish::find_species(desc.species);
      if (!species) throw SceneError("no procedural species \"" + desc.species + "\"");
      model = species->make({desc.length, desc.rings, desc.ring_vertices});
    }
  } else {
    try {
      fish::GltfFish loaded = fish::load_model_fish(desc.model, {desc.mesh, desc.head, desc.up});
      fish.warnings = attach_textures(loaded);
      fish.warnings.insert(fish.warnings.begin(), loaded.warnings.begin(), loaded.warnings.end());
      model = std::move(loaded.model);
      fish.texture_files = std::move(loaded.textures);
      fish.auto_rig = loaded.auto_rig;
      if (const float s = desc.length_given ? desc.length / model.length : desc.scale; s != 1) fish::scale(model, s);
      if (const std::optional<std::string> w = size_warning(model.length, desc)) fish.warnings.push_back(*w);
    } catch (const std::bad_alloc&) {  // out of memory is not the file's fault: exit 1, not a scene error
      throw;
    } catch (const std::exception& e) {  // the loader's messages name the file
      throw SceneError(e.what());
    }
  }
  if (desc.fin_source != FinSource::none) fins = choose_fins(desc, model, fish.warnings);
  if (desc.highlight_fins) {
    // Red pectoral, orange pelvic, yellow dorsal, green anal, blue caudal; the body grey.
    constexpr Vec3f kColours[] = {
        {0.8f, 0.02f, 0.02f}, {0.8f, 0.3f, 0.02f}, {0.8f, 0.7f, 0.02f}, {0.05f, 0.6f, 0.05f}, {0.05f, 0.15f, 0.8f}};
    Mesh& mesh = model.mesh;
    mesh.colors.assign(mesh.positions.size(), {0.5f, 0.5f, 0.5f});
    for (Material& m : model.materials) m.base_color_texture.reset();  // flat colours only
    for (fish::GltfFish::MaterialTextures& t : fish.texture_files) t.base_color = {};
    fish.photo_texture.reset();
    for (const fish::FinAxis& fin : fins)
      for (std::uint32_t i : fin.vertices) mesh.colors[i] = kColours[int(fin.kind)];
  }

  try {
    swim::RigSpec spec = desc.rig;
    // Unless the scene says how many, the body axis gets as many control
    // points as the gait's body wave needs (a wave shorter than the body
    // needs more than the thesis' five to bend in it).
    if (desc.choose_control_points)
      if (const std::optional<swim::WaveMismatch> w = swim::wave_not_carried(swim::make_rig(model, {}, spec));
          w && w->enough > 0)
        spec.control_points = w->enough;
    fish.rig = swim::make_rig(std::move(model), std::move(fins), spec);
    if (desc.tracked) attach_replay(desc, fish);
  } catch (const std::invalid_argument& e) {
    throw SceneError(desc.place.error(e.what()));
  }
  fish.warnings.insert(fish.warnings.begin(), desc.track_warnings.begin(), desc.track_warnings.end());
  return fish;
}

}  // namespace finray::app
