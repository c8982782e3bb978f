#include "renderer/ray_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace finray::render {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<RTCGeometry> geometries;    // by mesh id
  std::vector<RTCScene> own_scenes;       // by mesh id: an instanced mesh's scene, else null
  std::vector<std::uint32_t> top_meshes;  // by top-level geometry id: its mesh id, or kInstanceBit | instance
  std::vector<RTCGeometry> instances;     // set_instances' list, attached to the top level
  std::vector<unsigned> instance_ids;     // their top-level geometry ids
  std::vector<Placement> placements;
  std::vector<bool> dirty;  // by mesh id: changed since the last commit
  static constexpr std::uint32_t kInstanceBit = 0x80000000u;

  // What top-level geometry `id` is. Embree reuses the ids of detached
  // instances, so an id may come back for another mesh or instance.
  void name_top(unsigned id, std::uint32_t what) {
    if (id >= top_meshes.size()) top_meshes.resize(id + 1, kNoInstance);
    top_meshes[id] = what;
  }
  std::vector<std::size_t> vertex_counts;
  std::vector<unsigned> time_steps;
  std::vector<std::unique_ptr<RayScene::CutOut>> cut_outs;  // stable addresses, handed to Embree
  std::string error;                                        // set by the device error callback, thrown by check()

  void check(const char* what) {
    if (error.empty()) return;
    std::string message = std::string("Embree: ") + what + ": " + error;
    error.clear();
    throw std::runtime_error(message);
  }
};

namespace {

// Registered once per device (Embree tutorials/minimal). It must not throw
// through Embree's C frames, so it records the message for Impl::check.
void on_embree_error(void* user, RTCError code, const char* message) {
  auto* impl = static_cast<RayScene::Impl*>(user);
  impl->error = "error " + std::to_string(int(code)) + (message ? std::string(": ") + message : std::string());
}

// Embree's filter for cut-out geometry: hits the cut-out passes are rejected,
// so traversal goes on past them.
void cut_out_filter(const RTCFilterFunctionNArguments* args) {
  const auto& cut_out = *static_cast<const RayScene::CutOut*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (cut_out(RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                RTCHitN_v(args->hit, args->N, i)))
      args->valid[i] = 0;
  }
}

}  // namespace

RayScene::RayScene(int threads) : impl_(std::make_unique<Impl>()) {
  const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : std::string();
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device)
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(impl_->device, on_embree_error, impl_.get());
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_LOW);
  impl_->check("creating the scene");
}

RayScene::~RayScene() {
  for (RTCGeometry g : impl_->instances) rtcReleaseGeometry(g);
  for (RTCGeometry g : impl_->geometries) rtcReleaseGeometry(g);
  for (RTCScene s : impl_->own_scenes)
    if (s) rtcReleaseScene(s);
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

namespace {

RTCGeometry new_mesh(RayScene::Impl& impl, std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                     bool deformable, bool moving) {
  if (positions.empty() || indices.empty() || indices.size() % 3 != 0)
    throw std::invalid_argument("Embree: a mesh needs vertices and a multiple of 3 indices");
  RTCGeometry g = rtcNewGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const unsigned steps = moving ? 2 : 1;
  rtcSetGeometryTimeStepCount(g, steps);
  for (unsigned step = 0; step < steps; ++step) {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, step, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), positions.size()));
    impl.check("allocating mesh buffers");
    std::memcpy(v, positions.data(), positions.size_bytes());
  }
  auto* i = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), indices.size() / 3));
  impl.check("allocating mesh buffers");
  std::memcpy(i, indices.data(), indices.size_bytes());
  if (deformable) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
  rtcCommitGeometry(g);
  impl.geometries.push_back(g);
  impl.dirty.push_back(true);
  impl.vertex_counts.push_back(positions.size());
  impl.time_steps.push_back(steps);
  return g;
}

void set_transform(RTCGeometry g, unsigned step, const Affine& a) {
  const float m[12] = {a.x.x, a.x.y, a.x.z, a.y.x,      a.y.y,      a.y.z,
                       a.z.x, a.z.y, a.z.z, a.offset.x, a.offset.y, a.offset.z};
  rtcSetGeometryTransform(g, step, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
}

}  // namespace

std::uint32_t RayScene::add_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                                 bool deformable, bool moving) {
  const std::uint32_t mesh = std::uint32_t(impl_->geometries.size());
  RTCGeometry g = new_mesh(*impl_, positions, indices, deformable, moving);
  impl_->own_scenes.push_back(nullptr);
  const unsigned id = rtcAttachGeometry(impl_->scene, g);
  impl_->check("adding a mesh");
  impl_->name_top(id, mesh);
  return mesh;
}

std::uint32_t RayScene::add_instanced_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                                           bool deformable, bool moving) {
  const std::uint32_t mesh = std::uint32_t(impl_->geometries.size());
  RTCGeometry g = new_mesh(*impl_, positions, indices, deformable, moving);
  RTCScene own = rtcNewScene(impl_->device);
  if (deformable) rtcSetSceneFlags(own, RTC_SCENE_FLAG_DYNAMIC);
  impl_->own_scenes.push_back(own);
  rtcAttachGeometry(own, g);
  impl_->check("adding an instanced mesh");
  return mesh;
}

void RayScene::set_instances(std::span<const Placement> list) {
  bool same = list.size() == impl_->placements.size();
  for (std::size_t i = 0; same && i < list.size(); ++i)
    same = list[i].mesh == impl_->placements[i].mesh && list[i].moving == impl_->placements[i].moving;
  for (const Placement& p : list)
    if (p.mesh >= impl_->own_scenes.size() || !impl_->own_scenes[p.mesh])
      throw std::invalid_argument("Embree: an instance of a mesh that was not added as instanced");
  if (!same) {
    for (std::size_t i = 0; i < impl_->instances.size(); ++i) {
      rtcDetachGeometry(impl_->scene, impl_->instance_ids[i]);
      impl_->top_meshes[impl_->instance_ids[i]] = kNoInstance;
      rtcReleaseGeometry(impl_->instances[i]);
    }
    impl_->instances.clear(), impl_->instance_ids.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(g, impl_->own_scenes[list[i].mesh]);
      rtcSetGeometryTimeStepCount(g, list[i].moving ? 2 : 1);
      const unsigned id = rtcAttachGeometry(impl_->scene, g);
      impl_->check("adding an instance");
      impl_->name_top(id, Impl::kInstanceBit | std::uint32_t(i));
      impl_->instances.push_back(g), impl_->instance_ids.push_back(id);
    }
  }
  impl_->placements.assign(list.begin(), list.end());
}

void RayScene::update_positions(std::uint32_t geometry, std::span<const Vec3f> positions,
                                std::span<const Vec3f> positions_close) {
  if (geometry >= impl_->geometries.size() || positions.size() != impl_->vertex_counts[geometry] ||
      (!positions_close.empty() && positions_close.size() != positions.size()))
    throw std::invalid_argument("Embree: update_positions with the wrong geometry or vertex count");
  if (!positions_close.empty() && impl_->time_steps[geometry] < 2)
    throw std::invalid_argument("Embree: shutter-close positions for a mesh that was not added as moving");
  RTCGeometry g = impl_->geometries[geometry];
  for (unsigned step = 0; step < impl_->time_steps[geometry]; ++step) {
    const std::span<const Vec3f> p = step == 0 || positions_close.empty() ? positions : positions_close;
    auto* v = static_cast<float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, step));
    std::memcpy(v, p.data(), p.size_bytes());
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, step);
  }
  rtcCommitGeometry(g);
  impl_->dirty[geometry] = true;
  impl_->check("updating a mesh");
}

void RayScene::set_cut_out(std::uint32_t geometry, CutOut cut_out) {
  if (geometry >= impl_->geometries.size()) throw std::invalid_argument("Embree: set_cut_out on no geometry");
  RTCGeometry g = impl_->geometries[geometry];
  impl_->cut_outs.push_back(std::make_unique<CutOut>(std::move(cut_out)));
  rtcSetGeometryUserData(g, impl_->cut_outs.back().get());
  rtcSetGeometryIntersectFilterFunction(g, cut_out_filter);
  rtcSetGeometryOccludedFilterFunction(g, cut_out_filter);
  rtcCommitGeometry(g);
  impl_->dirty[geometry] = true;
  impl_->check("setting a cut-out");
}

void RayScene::commit() {
  // Instanced meshes first, then the instances over them, then the top level (Embree's order).
  for (std::size_t m = 0; m < impl_->own_scenes.size(); ++m)
    if (impl_->own_scenes[m] && impl_->dirty[m]) rtcCommitScene(impl_->own_scenes[m]), impl_->dirty[m] = false;
  for (std::size_t i = 0; i < impl_->instances.size(); ++i) {
    const Placement& p = impl_->placements[i];
    set_transform(impl_->instances[i], 0, p.open);
    if (p.moving) set_transform(impl_->instances[i], 1, p.close);
    rtcCommitGeometry(impl_->instances[i]);
  }
  rtcCommitScene(impl_->scene);
  impl_->check("building the BVH");
}

namespace {

RTCRayHit make_ray_hit(Vec3f o, Vec3f d, float tmin, float tmax, float time) {
  RTCRayHit rh;
  rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
  rh.ray.tnear = tmin;
  rh.ray.tfar = tmax;
  rh.ray.time = time;
  rh.ray.mask = std::numeric_limits<unsigned>::max();
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

bool read_hit(const RayScene::Impl& impl, const RTCRayHit& rh, Hit& hit) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
    hit.instance = impl.top_meshes[rh.hit.instID[0]] & ~RayScene::Impl::kInstanceBit;
    hit.geometry = impl.placements[hit.instance].mesh;
  } else {
    hit.instance = kNoInstance;
    hit.geometry = impl.top_meshes[rh.hit.geomID];
  }
  hit.primitive = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  hit.ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
  return true;
}

}  // namespace

Bounds3f RayScene::bounds() const {
  RTCLinearBounds b;
  rtcGetSceneLinearBounds(impl_->scene, &b);
  const RTCBounds &open = b.bounds0, &close = b.bounds1;
  return {{std::min(open.lower_x, close.lower_x), std::min(open.lower_y, close.lower_y),
           std::min(open.lower_z, close.lower_z)},
          {std::max(open.upper_x, close.upper_x), std::max(open.upper_y, close.upper_y),
           std::max(open.upper_z, close.upper_z)}};
}

bool RayScene::intersect(Vec3f o, Vec3f d, float tmin, float tmax, float time, Hit& hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = make_ray_hit(o, d, tmin, tmax, time);
  rtcIntersect1(impl_->scene, &context, &rh);
  return read_hit(*impl_, rh, hit);
}

void RayScene::intersect_coherent(std::span<const RayQuery> rays, std::span<Hit> hits, std::span<bool> found) const {
  if (hits.size() != rays.size() || found.size() != rays.size())
    throw std::invalid_argument("Embree: intersect_coherent needs one hit and one flag per ray");
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  constexpr std::size_t kBatch = 64;
  RTCRayHit batch[kBatch];
  for (std::size_t start = 0; start < rays.size(); start += kBatch) {
    const std::size_t n = std::min(kBatch, rays.size() - start);
    for (std::size_t i = 0; i < n; ++i) {
      const RayQuery& r = rays[start + i];
      batch[i] = make_ray_hit(r.origin, r.dir, r.tmin, r.tmax, r.time);
    }
    rtcIntersect1M(impl_->scene, &context, batch, unsigned(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) found[start + i] = read_hit(*impl_, batch[i], hits[start + i]);
  }
}

bool RayScene::occluded(Vec3f o, Vec3f d, float tmin, float tmax, float time) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = tmin;
  ray.tfar = tmax;
  ray.time = time;
  ray.mask = std::numeric_limits<unsigned>::max();
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

}  // namespace finray::render
