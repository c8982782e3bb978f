#include "renderer/ray_scene.h"

#include <embree3/rtcore.h>

#include "renderer/quads.h"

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
  // A mesh as Embree holds it.
  struct MeshRecord {
    RTCGeometry geometry = nullptr;
    RTCBuffer indices = nullptr;         // copies of a mesh share its buffer
    std::shared_ptr<const Quads> quads;  // an instanced mesh's quads, else null
    RTCScene own_scene = nullptr;        // an instanced mesh's scene, else null
    const Vec3f* vertex_data = nullptr;  // its positions at shutter open, in Embree's buffer
    std::size_t vertex_count = 0, triangle_count = 0;
    unsigned time_steps = 1;
    bool deformable = false;  // its BVH is refitted
    bool dirty = true;        // changed since the last commit
  };
  std::vector<MeshRecord> meshes;         // by mesh id
  std::vector<std::uint32_t> top_meshes;  // by top-level geometry id: its mesh id, or kInstanceBit | instance
  std::vector<RTCGeometry> instances;     // set_instances' list, attached to the top level
  std::vector<unsigned> instance_ids;     // their top-level geometry ids
  std::vector<Placement> placements;
  static constexpr std::uint32_t kInstanceBit = 0x80000000u;

  // What top-level geometry `id` is. Embree reuses the ids of detached
  // instances, so an id may come back for another mesh or instance.
  void name_top(unsigned id, std::uint32_t what) {
    if (id >= top_meshes.size()) top_meshes.resize(id + 1, kNoInstance);
    top_meshes[id] = what;
  }
  struct CutOutData {
    CutOut cut_out;
    const Quads* quads;  // the mesh's, to name its triangles; null for a triangle mesh
  };
  std::vector<std::unique_ptr<CutOutData>> cut_outs;  // stable addresses, handed to Embree
  std::string error;                                  // set by the device error callback, thrown by check()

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

// Embree's context with the query's own flag, which the filter reads back
// (Embree hands the filter the context it was given).
struct QueryContext {
  RTCIntersectContext embree;
  bool past_clear = false;
};
QueryContext make_context(bool past_clear) {
  QueryContext c;
  rtcInitIntersectContext(&c.embree);
  c.past_clear = past_clear;
  return c;
}

// Embree's filter for cut-out geometry: hits the cut-out passes are rejected,
// so traversal goes on past them.
void cut_out_filter(const RTCFilterFunctionNArguments* args) {
  const auto& data = *static_cast<const RayScene::Impl::CutOutData*>(args->geometryUserPtr);
  const bool past_clear = reinterpret_cast<const QueryContext*>(args->context)->past_clear;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    std::uint32_t primitive = RTCHitN_primID(args->hit, args->N, i);
    float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    if (data.quads) data.quads->to_triangle(primitive, u, v, primitive);
    if (data.cut_out(primitive, u, v, past_clear)) args->valid[i] = 0;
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
  for (const Impl::MeshRecord& m : impl_->meshes) rtcReleaseGeometry(m.geometry);
  for (const Impl::MeshRecord& m : impl_->meshes) rtcReleaseBuffer(m.indices);
  for (const Impl::MeshRecord& m : impl_->meshes)
    if (m.own_scene) rtcReleaseScene(m.own_scene);
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

namespace {

// A mesh over `indices`, an index buffer that it shares (and retains): of
// `quads` when there are any, else of `triangles` triangles.
RTCGeometry new_mesh(RayScene::Impl& impl, std::span<const Vec3f> positions, RTCBuffer indices, std::size_t triangles,
                     std::shared_ptr<const Quads> quads, bool deformable, bool moving) {
  if (positions.empty()) throw std::invalid_argument("Embree: a mesh needs vertices");
  RTCGeometry g = rtcNewGeometry(impl.device, quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
  const unsigned steps = moving ? 2 : 1;
  const Vec3f* vertex_data = nullptr;
  rtcSetGeometryTimeStepCount(g, steps);
  for (unsigned step = 0; step < steps; ++step) {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, step, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), positions.size()));
    impl.check("allocating mesh buffers");
    std::memcpy(v, positions.data(), positions.size_bytes());
    if (step == 0) vertex_data = reinterpret_cast<const Vec3f*>(v);
  }
  if (quads)
    rtcSetGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, indices, 0, 4 * sizeof(unsigned),
                         quads->size());
  else rtcSetGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices, 0, 3 * sizeof(unsigned), triangles);
  rtcRetainBuffer(indices);
  if (deformable) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
  rtcCommitGeometry(g);
  impl.check("creating a mesh");
  impl.meshes.push_back({.geometry = g,
                         .indices = indices,
                         .quads = std::move(quads),
                         .vertex_data = vertex_data,
                         .vertex_count = positions.size(),
                         .triangle_count = triangles,
                         .time_steps = steps,
                         .deformable = deformable});
  return g;
}

// The same over a copy of `indices` (three per triangle) in a buffer of its
// own, as triangles or paired into quads.
RTCGeometry new_mesh(RayScene::Impl& impl, std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                     bool as_quads, bool deformable, bool moving) {
  if (indices.empty() || indices.size() % 3 != 0)
    throw std::invalid_argument("Embree: a mesh needs a multiple of 3 indices");
  std::shared_ptr<const Quads> quads;
  if (as_quads) quads = std::make_shared<const Quads>(pair_triangles(indices));
  const std::span<const std::uint32_t> stored = quads ? std::span<const std::uint32_t>(quads->indices) : indices;
  RTCBuffer buffer = rtcNewBuffer(impl.device, stored.size_bytes());
  impl.check("allocating mesh buffers");
  std::memcpy(rtcGetBufferData(buffer), stored.data(), stored.size_bytes());
  RTCGeometry g = nullptr;
  try {
    g = new_mesh(impl, positions, buffer, indices.size() / 3, std::move(quads), deformable, moving);
  } catch (...) {
    rtcReleaseBuffer(buffer);
    throw;
  }
  rtcReleaseBuffer(buffer);  // the geometry holds it
  return g;
}

RTCScene new_own_scene(RayScene::Impl& impl, RTCGeometry g, bool deformable) {
  // Compact: Embree's leaves index the vertex buffer instead of copying
  // triangles, which halves a school's BVH memory.
  RTCScene own = rtcNewScene(impl.device);
  rtcSetSceneFlags(own, RTC_SCENE_FLAG_COMPACT | (deformable ? RTC_SCENE_FLAG_DYNAMIC : RTC_SCENE_FLAG_NONE));
  // Embree heeds the geometry's REFIT quality only in a LOW-quality scene
  // (rtcSetGeometryBuildQuality(3)); otherwise every commit rebuilds it.
  if (deformable) rtcSetSceneBuildQuality(own, RTC_BUILD_QUALITY_LOW);
  impl.meshes.back().own_scene = own;
  rtcAttachGeometry(own, g);
  impl.check("adding an instanced mesh");
  return own;
}

void set_transform(RTCGeometry g, unsigned step, const Affine& a) {
  const float m[12] = {a.x.x, a.x.y, a.x.z, a.y.x,      a.y.y,      a.y.z,
                       a.z.x, a.z.y, a.z.z, a.offset.x, a.offset.y, a.offset.z};
  rtcSetGeometryTransform(g, step, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
}

}  // namespace

std::uint32_t RayScene::add_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                                 bool deformable, bool moving) {
  const std::uint32_t mesh = std::uint32_t(impl_->meshes.size());
  RTCGeometry g = new_mesh(*impl_, positions, indices, /*as_quads=*/false, deformable, moving);
  const unsigned id = rtcAttachGeometry(impl_->scene, g);
  impl_->check("adding a mesh");
  impl_->name_top(id, mesh);
  return mesh;
}

std::uint32_t RayScene::add_instanced_mesh(std::span<const Vec3f> positions, std::span<const std::uint32_t> indices,
                                           bool deformable, bool moving) {
  const std::uint32_t mesh = std::uint32_t(impl_->meshes.size());
  new_own_scene(*impl_, new_mesh(*impl_, positions, indices, /*as_quads=*/true, deformable, moving), deformable);
  return mesh;
}

std::uint32_t RayScene::add_instanced_copy(std::uint32_t of, std::span<const Vec3f> positions, bool deformable,
                                           bool moving) {
  if (of >= impl_->meshes.size() || !impl_->meshes[of].own_scene)
    throw std::invalid_argument("Embree: a copy of a mesh that was not added as instanced");
  const Impl::MeshRecord original = impl_->meshes[of];  // new_mesh adds to the records
  if (positions.size() != original.vertex_count)
    throw std::invalid_argument("Embree: a copy with another vertex count than its mesh's");
  const std::uint32_t mesh = std::uint32_t(impl_->meshes.size());
  new_own_scene(
      *impl_,
      new_mesh(*impl_, positions, original.indices, original.triangle_count, original.quads, deformable, moving),
      deformable);
  return mesh;
}

void RayScene::set_instances(std::span<const Placement> list) {
  bool same = list.size() == impl_->placements.size();
  for (std::size_t i = 0; same && i < list.size(); ++i)
    same = list[i].mesh == impl_->placements[i].mesh && list[i].moving == impl_->placements[i].moving;
  for (const Placement& p : list)
    if (p.mesh >= impl_->meshes.size() || !impl_->meshes[p.mesh].own_scene)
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
      rtcSetGeometryInstancedScene(g, impl_->meshes[list[i].mesh].own_scene);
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
  if (geometry >= impl_->meshes.size() || positions.size() != impl_->meshes[geometry].vertex_count ||
      (!positions_close.empty() && positions_close.size() != positions.size()))
    throw std::invalid_argument("Embree: update_positions with the wrong geometry or vertex count");
  Impl::MeshRecord& m = impl_->meshes[geometry];
  if (!positions_close.empty() && m.time_steps < 2)
    throw std::invalid_argument("Embree: shutter-close positions for a mesh that was not added as moving");
  RTCGeometry g = m.geometry;
  for (unsigned step = 0; step < m.time_steps; ++step) {
    const std::span<const Vec3f> p = step == 0 || positions_close.empty() ? positions : positions_close;
    auto* v = static_cast<float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, step));
    std::memcpy(v, p.data(), p.size_bytes());
    rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, step);
  }
  rtcCommitGeometry(g);
  impl_->meshes[geometry].dirty = true;
  impl_->check("updating a mesh");
}

std::span<const Vec3f> RayScene::positions(std::uint32_t geometry) const {
  const Impl::MeshRecord& m = impl_->meshes[geometry];  // on the shading path: unchecked
  return {m.vertex_data, m.vertex_count};
}

void RayScene::set_cut_out(std::uint32_t geometry, CutOut cut_out) {
  if (geometry >= impl_->meshes.size()) throw std::invalid_argument("Embree: set_cut_out on no geometry");
  RTCGeometry g = impl_->meshes[geometry].geometry;
  impl_->cut_outs.push_back(
      std::make_unique<Impl::CutOutData>(Impl::CutOutData{std::move(cut_out), impl_->meshes[geometry].quads.get()}));
  rtcSetGeometryUserData(g, impl_->cut_outs.back().get());
  rtcSetGeometryIntersectFilterFunction(g, cut_out_filter);
  rtcSetGeometryOccludedFilterFunction(g, cut_out_filter);
  rtcCommitGeometry(g);
  impl_->meshes[geometry].dirty = true;
  impl_->check("setting a cut-out");
}

void RayScene::rebuild_deformable() {
  // Embree's refitting builder builds afresh when a mesh's topology changed
  // (BVHNRefitT::build): an index buffer marked updated says it has.
  for (Impl::MeshRecord& m : impl_->meshes)
    if (m.deformable) {
      rtcUpdateGeometryBuffer(m.geometry, RTC_BUFFER_TYPE_INDEX, 0);
      rtcCommitGeometry(m.geometry);
      m.dirty = true;
    }
  impl_->check("marking the meshes for a rebuild");
}

void RayScene::commit() {
  // Instanced meshes first, then the instances over them, then the top level (Embree's order).
  for (Impl::MeshRecord& m : impl_->meshes)
    if (m.own_scene && m.dirty) rtcCommitScene(m.own_scene), m.dirty = false;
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
  if (const Quads* quads = impl.meshes[hit.geometry].quads.get())
    quads->to_triangle(hit.primitive, hit.u, hit.v, hit.primitive);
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

bool RayScene::intersect(Vec3f o, Vec3f d, float tmin, float tmax, float time, Hit& hit, bool past_clear) const {
  QueryContext context = make_context(past_clear);
  RTCRayHit rh = make_ray_hit(o, d, tmin, tmax, time);
  rtcIntersect1(impl_->scene, &context.embree, &rh);
  return read_hit(*impl_, rh, hit);
}

void RayScene::intersect_coherent(std::span<const RayQuery> rays, std::span<Hit> hits, std::span<bool> found) const {
  if (hits.size() != rays.size() || found.size() != rays.size())
    throw std::invalid_argument("Embree: intersect_coherent needs one hit and one flag per ray");
  QueryContext context = make_context(false);
  context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  constexpr std::size_t kBatch = 64;
  RTCRayHit batch[kBatch];
  for (std::size_t start = 0; start < rays.size(); start += kBatch) {
    const std::size_t n = std::min(kBatch, rays.size() - start);
    for (std::size_t i = 0; i < n; ++i) {
      const RayQuery& r = rays[start + i];
      batch[i] = make_ray_hit(r.origin, r.dir, r.tmin, r.tmax, r.time);
    }
    rtcIntersect1M(impl_->scene, &context.embree, batch, unsigned(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) found[start + i] = read_hit(*impl_, batch[i], hits[start + i]);
  }
}

bool RayScene::occluded(Vec3f o, Vec3f d, float tmin, float tmax, float time, bool past_clear) const {
  QueryContext context = make_context(past_clear);
  RTCRay ray{};
  ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
  ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
  ray.tnear = tmin;
  ray.tfar = tmax;
  ray.time = time;
  ray.mask = std::numeric_limits<unsigned>::max();
  rtcOccluded1(impl_->scene, &context.embree, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

}  // namespace finray::render
