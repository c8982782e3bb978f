#include "app/jobs/render_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <set>

#include <tbb/parallel_for.h>

#include "app/shot/camera_path.h"
#include "app/shot/scene_fish.h"
#include "app/jobs/frame_claim.h"
#include "app/shot/helpers.h"
#include "app/jobs/labels.h"
#include "app/scene/json_reader.h"
#include "app/shot/props.h"
#include "core/atomic_file.h"
#include "renderer/denoise.h"
#include "renderer/image_io.h"
#include "renderer/sample_pool.h"

namespace finray::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::filesystem::path frame_path(const std::filesystem::path& dir, int frame, const char* extension) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.%s", frame, extension);
  return dir / name;
}

std::vector<std::filesystem::path> frame_outputs(const Scene& scene, int frame) {
  std::vector<std::filesystem::path> out;
  if (scene.format != OutputFormat::exr) out.push_back(frame_path(scene.output_dir, frame, "png"));
  if (scene.format != OutputFormat::png) out.push_back(frame_path(scene.output_dir, frame, "exr"));
  if (scene.labels) out.push_back(labels_path(scene.output_dir, frame));
  return out;
}

std::vector<Material> scene_materials(const Scene& scene, const swim::Rig& rig) {
  std::vector<Material> materials = rig.model.materials;
  if (scene.helpers.fish_alpha < 1)  // see-through, to show the helpers inside
    for (Material& m : materials) {
      m.alpha_mode = AlphaMode::blend;
      m.alpha *= scene.helpers.fish_alpha;
    }
  if (scene.floor) materials.push_back(floor_material(scene.floor->kind));
  if (scene.helpers.any())
    for (Material& m : helper_materials()) materials.push_back(std::move(m));
  return materials;
}

std::optional<Mesh> scene_floor(const Scene& scene, const swim::Rig& rig) {
  if (!scene.floor) return std::nullopt;
  // Centred under where the fish starts.
  const Vec3f under = scene.school ? to_float(scene.school->spec.start.centre)
                                   : to_float(rig.path ? rig.path->position(0) : to_double(scene.fish.rig.position));
  return make_floor_mesh(*scene.floor, under, std::uint32_t(rig.model.materials.size()));
}

FrameRenderer::FrameRenderer(const Scene& scene, const swim::Rig& rig, int threads)
    : scene_(scene), rig_(rig), renderer_(threads) {
  std::vector<Material> materials = scene_materials(scene, rig);
  if (scene.school) {
    school_ = std::make_unique<SceneSchool>(make_scene_school(scene, rig));
    // Kinds of their own (and fish drawn for obstacles) bring their materials
    // after the scene's; a school of the scene's fish uses the scene's.
    for (std::size_t k = 0; k < school_->rigs.size(); ++k) {
      const bool own = k > 0 || !scene.school->kinds.empty();
      first_kind_material_.push_back(own ? std::uint32_t(materials.size()) : 0);
      if (own)
        materials.insert(materials.end(), school_->rigs[k].model.materials.begin(),
                         school_->rigs[k].model.materials.end());
    }
  }
  renderer_.set_materials(materials);
  renderer_.set_medium(scene.water);
  if (school_) {
    auto mesh_of = [&](std::size_t kind) {  // a kind's mesh with its own materials
      Mesh m = school_->rigs[kind].model.mesh;
      for (MeshPart& part : m.parts) part.material += first_kind_material_[kind];
      return m;
    };
    const int variants = scene.school->pose_variants;
    if (variants > 0) {  // K shared poses per kind, fixed; the fish place them
      for (std::size_t k = 0; k < school_->rigs.size(); ++k)
        for (int v = 0; v < variants; ++v) {
          swim::FishPose pose = swim::pose_at_phase(school_->rigs[k], 2 * std::numbers::pi * v / variants);
          Mesh m = mesh_of(k);
          m.positions = std::move(pose.positions), m.normals = std::move(pose.normals);
          school_meshes_.push_back(renderer_.add_instanced_mesh(std::move(m), false));
        }
    } else {  // each fish its own mesh, refitted every frame, placed where it is
      // The fish of a kind share its triangles, parts and uvs: the first one's.
      std::vector<std::optional<std::uint32_t>> first(school_->rigs.size());
      for (std::size_t kind : school_->kind) {
        const bool moving = scene.shutter > 0;
        school_meshes_.push_back(first[kind] ? renderer_.add_instanced_copy(*first[kind], true, moving)
                                             : renderer_.add_instanced_mesh(mesh_of(kind), true, moving));
        if (!first[kind]) first[kind] = school_meshes_.back();
      }
    }
  } else {
    fish_ = renderer_.add_mesh(rig.model.mesh, /*deformable=*/true, /*moving=*/scene.shutter > 0);
  }
  if (std::optional<Mesh> floor = scene_floor(scene, rig)) renderer_.add_mesh(std::move(*floor), false);
  if (scene.helpers.any()) {
    const std::uint32_t first = std::uint32_t(materials.size() - helper_materials().size());
    helpers_ = renderer_.add_mesh(
        helper_mesh(scene.helpers, rig, swim::steady_state(rig.spec.swim, 0), swim::rest_pose(rig), first),
        /*deformable=*/true);
    first_helper_material_ = first;
  }
}

void FrameRenderer::pose_school(double open, const double* close) {
  SceneSchool& school = *school_;
  const std::size_t n = school.kind.size();
  const int variants = scene_.school->pose_variants;
  std::vector<render::Instance> instances(n);
  for (std::size_t i = 0; i < n; ++i) {
    render::Instance& in = instances[i];
    in.tint = school.tints[i];
    if (variants > 0) {
      in.placement.mesh = school_meshes_[school.kind[i] * std::size_t(variants) +
                                         std::size_t(nearest_variant(school, i, open, variants))];
      in.placement.open = school_placement(school, i, open);
      in.placement.moving = close != nullptr;
      in.placement.close = close ? school_placement(school, i, *close) : in.placement.open;
    } else {
      in.placement.mesh = school_meshes_[i];
    }
  }
  if (variants == 0) {
    // Posed a batch at a time across the threads, then handed to the renderer in order.
    constexpr std::size_t kBatch = 64;
    std::vector<swim::FishPose> poses(kBatch), closes(close ? kBatch : 0);
    for (std::size_t first = 0; first < n; first += kBatch) {
      const std::size_t count = std::min(kBatch, n - first);
      tbb::parallel_for(std::size_t(0), count, [&](std::size_t j) {
        const std::size_t i = first + j;
        pose_school_fish(school, i, open, poses[j]);
        if (close) pose_school_fish(school, i, *close, closes[j]);
      });
      for (std::size_t j = 0; j < count; ++j)
        if (close)
          renderer_.update_mesh(school_meshes_[first + j], poses[j].positions, poses[j].normals, closes[j].positions,
                                closes[j].normals);
        else renderer_.update_mesh(school_meshes_[first + j], poses[j].positions, poses[j].normals);
    }
  }
  renderer_.set_instances(std::move(instances));
}

void FrameRenderer::pose_at(int frame, FrameReport& report) {
  const auto t = std::chrono::steady_clock::now();
  state_ = swim::state_at(rig_, frame);
  // Motion blur: the fish again where they are when the shutter closes.
  close_.reset();
  if (scene_.shutter > 0) close_ = swim::state_at(rig_, frame + double(scene_.shutter));
  if (school_) {
    pose_school(state_.time, close_ ? &close_->time : nullptr);
  } else {
    swim::pose_into(rig_, state_, pose_);
    if (close_) swim::pose_into(rig_, *close_, pose_close_);
  }
  report.deform_ms += ms_since(t);
}

render::RenderedFrame FrameRenderer::render(const FrameRequest& request, FrameReport& report) {
  // The frame's BVH is the one built at the last multiple of kBuildEvery,
  // refitted: the same whichever frame the process started at.
  const int built = request.frame / kBuildEvery * kBuildEvery;
  if (built != built_at_) {
    renderer_.rebuild_deformable();
    if (built != request.frame) {
      pose_at(built, report);
      const auto t = std::chrono::steady_clock::now();
      hand_over(state_, close_ ? &*close_ : nullptr);
      renderer_.commit();
      report.bvh_ms += ms_since(t);
    }
    built_at_ = built;
  }
  pose_at(request.frame, report);
  return trace(request, state_, close_ ? &*close_ : nullptr, report);
}

render::RenderedFrame FrameRenderer::render_rebuilt(const FrameRequest& request, FrameReport& report) {
  renderer_.rebuild_deformable();
  built_at_ = -1;
  pose_at(request.frame, report);
  return trace(request, state_, close_ ? &*close_ : nullptr, report);
}

render::RenderedFrame FrameRenderer::render(const FrameRequest& request, const swim::SwimState& state,
                                            const swim::FishPose& pose, FrameReport& report) {
  pose_ = pose;
  return trace(request, state, nullptr, report);
}

render::Camera FrameRenderer::camera_at(const swim::SwimState& state, const swim::SwimState* close) const {
  render::Camera camera = frame_camera(scene_, rig_, state, close);
  if (school_ && scene_.camera_on_school) {  // moved, as it is, to aim at the school where it is at first
    const Vec3f to = school_centre(*school_, 0) - camera.look_at;
    camera.position += to, camera.look_at += to;
  }
  if (school_ && scene_.camera_follows) {  // with the school's centroid
    const Vec3f start = school_centre(*school_, 0), open = school_centre(*school_, state.time) - start;
    camera.position += open, camera.look_at += open;
    if (close) camera.shutter_travel += school_centre(*school_, close->time) - start - open;
  }
  return camera;
}

render::SceneThen FrameRenderer::scene_then(double frame) const {
  const swim::SwimState state = swim::state_at(rig_, frame);
  render::SceneThen then{.camera = camera_at(state, nullptr)};
  auto posed = [&](std::uint32_t mesh) -> std::vector<Vec3f>& {
    if (then.positions.size() <= mesh) then.positions.resize(mesh + 1);
    return then.positions[mesh];
  };
  if (!school_) {
    swim::FishPose pose;
    swim::pose_into(rig_, state, pose);
    posed(fish_) = std::move(pose.positions);
  } else if (scene_.school->pose_variants > 0) {  // shared poses: each fish moves as a whole
    for (std::size_t i = 0; i < school_->kind.size(); ++i)
      then.placements.push_back(school_placement(*school_, i, state.time));
  } else {
    std::vector<swim::FishPose> poses(school_->kind.size());
    tbb::parallel_for(std::size_t(0), poses.size(),
                      [&](std::size_t i) { pose_school_fish(*school_, i, state.time, poses[i]); });
    for (std::size_t i = 0; i < poses.size(); ++i) posed(school_meshes_[i]) = std::move(poses[i].positions);
  }
  return then;
}

std::uint32_t FrameRenderer::fish_of(const render::SurfaceSeen& seen) const {
  if (school_) return seen.instance == render::kNoInstance ? 0 : seen.instance + 1;
  return seen.mesh == fish_ ? 1 : 0;
}

const render::SceneThen& FrameRenderer::then_at(int frame) {
  auto it = thens_.find(frame);
  if (it == thens_.end()) it = thens_.emplace(frame, scene_then(frame)).first;
  return it->second;
}

void FrameRenderer::forget_before(int frame) { thens_.erase(thens_.begin(), thens_.lower_bound(frame)); }

FrameSight FrameRenderer::sight(const FrameRequest& request, std::span<const int> others) {
  const render::Camera now = camera(request.frame);
  FrameSight sight{.seen = renderer_.surfaces_seen(now, request.settings)};
  for (int other : others)
    if (!sight.at.contains(other))
      sight.at.emplace(other, renderer_.follow(sight.seen, now, then_at(other), request.settings));
  return sight;
}

FrameTruth FrameRenderer::truth(const FrameRequest& request, const FrameSight& sight) const {
  const render::RenderSettings& s = request.settings;
  FrameTruth t{.width = s.width, .height = s.height, .fish = std::vector<std::uint32_t>(sight.seen.size())};
  for (std::size_t i = 0; i < sight.seen.size(); ++i) t.fish[i] = fish_of(sight.seen[i]);
  auto motion = [&](int other) {
    const std::vector<render::PixelThen>& points = sight.at.at(other);
    std::vector<Vec2f> m(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) m[i] = points[i].motion();
    return m;
  };
  t.motion_prev = motion(request.frame - 1);
  t.motion_next = motion(request.frame + 1);
  return t;
}

void FrameRenderer::hand_over(const swim::SwimState& state, const swim::SwimState* close) {
  if (!school_) {  // a school's fish were handed over by pose_school
    if (close) renderer_.update_mesh(fish_, pose_.positions, pose_.normals, pose_close_.positions, pose_close_.normals);
    else renderer_.update_mesh(fish_, pose_.positions, pose_.normals);
  }
  if (helpers_) {
    const Mesh helpers = helper_mesh(scene_.helpers, rig_, state, pose_, first_helper_material_);
    renderer_.update_mesh(*helpers_, helpers.positions, helpers.normals);
  }
}

render::RenderedFrame FrameRenderer::trace(const FrameRequest& request, const swim::SwimState& state,
                                           const swim::SwimState* close, FrameReport& report) {
  const render::Camera camera = camera_at(state, close);
  render::Lights lights = scene_.lights;
  lights.time = float(state.time);

  auto t = std::chrono::steady_clock::now();
  hand_over(state, close);
  renderer_.commit();
  report.bvh_ms += ms_since(t);

  t = std::chrono::steady_clock::now();
  render::RenderedFrame out = renderer_.render(camera, lights, request.settings, std::uint32_t(request.frame),
                                               request.extras, request.cancel, request.progress);
  report.render_ms += ms_since(t);
  report.stats = out.stats;
  return out;
}

std::vector<render::ExrAttribute> exr_attributes(const Scene& scene, const render::Renderer& renderer,
                                                 const FrameReport& report) {
  std::string parts;
  const std::vector<std::string> names = renderer.part_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) parts += ';';
    parts += std::to_string(i);
    parts += '=';
    parts += names[i];
  }
  const double seconds = report.render_ms * 1e-3;
  return {{"finray:scene", scene.path.string()},
          {"finray:frame", report.frame},
          {"finray:spp", scene.settings.spp},
          {"finray:max_depth", scene.settings.max_depth},
          {"finray:seed", int(scene.settings.seed)},
          {"finray:parts", parts},
          {"finray:deform_ms", float(report.deform_ms)},
          {"finray:bvh_ms", float(report.bvh_ms)},
          {"finray:render_ms", float(report.render_ms)},
          {"finray:denoise_ms", float(report.denoise_ms)},
          {"finray:denoised", scene.denoise ? 1 : 0},
          {"finray:noise_threshold", scene.settings.adaptive.noise_threshold},
          {"finray:rays", float(report.stats.rays)},
          {"finray:msamples_per_s", float(seconds > 0 ? double(report.stats.camera_paths) / seconds / 1e6 : 0)},
          {"finray:mrays_per_s", float(seconds > 0 ? double(report.stats.rays) / seconds / 1e6 : 0)}};
}

std::vector<render::NamedChannel> label_channels(const FrameTruth& truth) {
  std::vector<render::NamedChannel> c = {
      {"instance", {}}, {"motion_prev.X", {}}, {"motion_prev.Y", {}}, {"motion_next.X", {}}, {"motion_next.Y", {}}};
  for (auto& channel : c) channel.values.reserve(truth.fish.size());
  for (std::size_t i = 0; i < truth.fish.size(); ++i) {
    c[0].values.push_back(float(truth.fish[i]));
    c[1].values.push_back(truth.motion_prev[i].x), c[2].values.push_back(truth.motion_prev[i].y);
    c[3].values.push_back(truth.motion_next[i].x), c[4].values.push_back(truth.motion_next[i].y);
  }
  return c;
}

void prepare_output(const Scene& scene, const std::vector<int>& frames, const JobOptions& options) {
  if (!options.skip_existing && !options.overwrite)
    for (int frame : frames)
      for (const auto& p : frame_outputs(scene, frame))
        if (std::filesystem::exists(p))
          throw SceneError(p.string() +
                           " already exists: pass --overwrite to replace it or --skip-existing to keep it");
  std::error_code ec;
  std::filesystem::create_directories(scene.output_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create the output folder " + scene.output_dir.string() + ": " + ec.message());
}

namespace {

// A frame traced, with what was read while the scene was posed at it: its
// samples, what its pixels see and where their points are in the frames
// around it, and its labels (when it is one of the frames to write).
struct TracedFrame {
  render::RenderedFrame rendered;
  FrameSight sight;
  std::vector<render::NamedChannel> label_channels;
  std::optional<nlohmann::json> labels;
};

// The frames a shot's frames are denoised with: each frame's own and its
// `reach` neighbours each side within the shot (image.denoise_neighbours),
// each traced once, in order, and let go when no frame to come needs it.
// A frame's pool depends on the shot alone, never on which frames this
// process writes.
class ShotTraces {
 public:
  ShotTraces(const Scene& scene, FrameRenderer& renderer, const FrameLabeller* labeller, std::span<const int> written)
      : scene_(scene),
        renderer_(renderer),
        labeller_(labeller),
        written_(written.begin(), written.end()),
        reach_(scene.denoise ? scene.denoise_neighbours : 0) {}

  int first(int frame) const { return std::max(frame - reach_, 0); }
  int last(int frame) const { return std::min(frame + reach_, scene_.frame_count - 1); }

  // Frames first(frame) to last(frame), traced where not yet; the stages'
  // times go to `report`. Throws render::Cancelled.
  void trace_around(const FrameRequest& request, FrameReport& report) {
    traced_.erase(traced_.begin(), traced_.lower_bound(first(request.frame)));
    renderer_.forget_before(first(request.frame) - 1);
    for (int g = first(request.frame); g <= last(request.frame); ++g)
      if (!traced_.contains(g)) trace(request, g, report);
  }
  const TracedFrame& at(int frame) const { return traced_.at(frame); }

  // The frame denoised, with its neighbours' smooth light pooled into it
  // when the scene asks (renderer/sample_pool.h).
  render::Image denoised(int frame) const {
    const TracedFrame& own = at(frame);
    const render::DenoiseSettings settings{.open_water = own.rendered.camera_in_medium};
    if (reach_ == 0) return render::denoise(own.rendered.image, own.rendered.layers, own.rendered.split, settings);
    std::vector<render::NeighbourSamples> around;
    for (int g = first(frame); g <= last(frame); ++g)
      if (g != frame) around.push_back({{&at(g).rendered, at(g).sight.seen}, own.sight.at.at(g)});
    const render::RenderedFrame pooled =
        render::pool_samples({&own.rendered, own.sight.seen}, around, scene_.settings.spp);
    return render::denoise(pooled.image, pooled.layers, pooled.split, settings);
  }

 private:
  void trace(const FrameRequest& base, int g, FrameReport& report) {
    FrameRequest request = base;
    request.frame = g;
    FrameReport part;
    TracedFrame traced{.rendered = renderer_.render(request, part)};
    report.deform_ms += part.deform_ms, report.bvh_ms += part.bvh_ms, report.render_ms += part.render_ms;
    report.stats.add(part.stats);
    const auto t = std::chrono::steady_clock::now();
    // A frame traced only as a neighbour needs only what it sees; one this
    // process writes, where its points are in its neighbours (and, labelled,
    // in the frames before and after it).
    const bool written = written_.contains(g), labelled = labeller_ && written;
    std::vector<int> others;
    for (int h = first(g); h <= last(g) && written; ++h)
      if (h != g) others.push_back(h);
    if (labelled) others.push_back(g - 1), others.push_back(g + 1);
    if (reach_ > 0 || labelled) traced.sight = renderer_.sight(request, others);
    if (labelled) {
      const FrameTruth truth = renderer_.truth(request, traced.sight);
      traced.label_channels = label_channels(truth);
      traced.labels = labeller_->label(g, truth);
    }
    report.write_ms += ms_since(t);
    traced_.emplace(g, std::move(traced));
  }

  const Scene& scene_;
  FrameRenderer& renderer_;
  const FrameLabeller* labeller_;
  std::set<int> written_;  // the frames this process writes
  int reach_;
  std::map<int, TracedFrame> traced_;
};

}  // namespace

bool render_frames(const Scene& scene, const swim::Rig& rig, const std::vector<int>& frames, const JobOptions& options,
                   const std::function<void(const FrameReport&)>& on_frame) {
  auto complete = [&](int frame) {
    for (const auto& p : frame_outputs(scene, frame))
      if (!std::filesystem::exists(p)) return false;
    return true;
  };
  prepare_output(scene, frames, options);

  FrameRenderer renderer(scene, rig, options.threads);
  std::optional<FrameLabeller> labeller;
  if (scene.labels) labeller.emplace(scene, renderer);
  ShotTraces traces(scene, renderer, labeller ? &*labeller : nullptr, frames);
  auto raised = [](const std::atomic<bool>* flag) { return flag && flag->load(); };

  for (int frame : frames) {
    if (raised(options.stop) || raised(options.abort)) return false;
    FrameReport report;
    report.frame = frame;
    if (options.skip_existing && complete(frame)) {
      // A process killed after writing the frame but before releasing its
      // claim left the claim behind: taking it over (and dropping it) clears it.
      FrameClaim::acquire(scene.output_dir, frame, options.stale_claim_s);
      report.outcome = FrameOutcome::existed;
      on_frame(report);
      continue;
    }
    const auto claim = FrameClaim::acquire(scene.output_dir, frame, options.stale_claim_s);
    // Another process finished it while we waited for the claim, or holds it now.
    if (!claim || (options.skip_existing && complete(frame))) {
      report.outcome = claim ? FrameOutcome::existed : FrameOutcome::claimed_elsewhere;
      on_frame(report);
      continue;
    }
    const bool exr = scene.format != OutputFormat::png;
    const FrameRequest request{.frame = frame,
                               .settings = scene.settings,
                               .extras = {.layers = exr || scene.denoise, .split = scene.denoise},
                               .cancel = options.abort,
                               .progress = options.frame_progress};
    try {
      traces.trace_around(request, report);
    } catch (const render::Cancelled&) {
      return false;
    }
    const TracedFrame& own = traces.at(frame);
    render::Image denoised;
    std::vector<render::NamedImage> extra;
    if (scene.denoise) {
      const auto t = std::chrono::steady_clock::now();
      denoised = traces.denoised(frame);
      report.denoise_ms = ms_since(t);
      extra = {{"noisy", &own.rendered.image}, {"smooth", &own.rendered.split.smooth}};
    }
    const render::Image& image = scene.denoise ? denoised : own.rendered.image;

    const auto t = std::chrono::steady_clock::now();
    if (own.labels)  // written first: a frame is complete only when its images are there too
      write_text_atomically(labels_path(scene.output_dir, frame),
                            [&](std::ofstream& out) { out << own.labels->dump(); });
    report.files = frame_outputs(scene, frame);
    for (const auto& path : report.files) {
      if (path.extension() == ".json") continue;
      if (path.extension() == ".png") render::write_png(path, image, scene.exposure, scene.png_bits);
      else
        render::write_exr_layers(path, image, own.rendered.layers, exr_attributes(scene, renderer.renderer(), report),
                                 extra, own.label_channels);
    }
    report.write_ms += ms_since(t);
    on_frame(report);
  }
  return true;
}

}  // namespace finray::app
