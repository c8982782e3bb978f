#include "app/shot/camera_path.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "app/shot/scene_fish.h"

namespace finray::app {

render::Camera camera_at(const Scene& scene, double time) {
  render::Camera c = scene.camera;
  const std::vector<CameraKey>& keys = scene.camera_keys;
  if (keys.empty()) return c;
  if (time <= keys.front().time || keys.size() == 1) {
    const CameraKey& k = time <= keys.front().time ? keys.front() : keys.back();
    c.position = k.position, c.look_at = k.look_at, c.fov_deg = k.fov_deg;
    return c;
  }
  if (time >= keys.back().time) {
    c.position = keys.back().position, c.look_at = keys.back().look_at, c.fov_deg = keys.back().fov_deg;
    return c;
  }
  std::size_t i = 0;
  while (keys[i + 1].time < time) ++i;
  const CameraKey &k1 = keys[i], &k2 = keys[i + 1];
  const CameraKey& k0 = i > 0 ? keys[i - 1] : k1;
  const CameraKey& k3 = i + 2 < keys.size() ? keys[i + 2] : k2;
  const float u = float((time - k1.time) / (k2.time - k1.time));
  // Uniform Catmull-Rom through p1 and p2, its end tangents from the neighbours.
  auto spline = [u](Vec3f p0, Vec3f p1, Vec3f p2, Vec3f p3) {
    const float u2 = u * u, u3 = u2 * u;
    return (p1 * 2 + (p2 - p0) * u + (p0 * 2 - p1 * 5 + p2 * 4 - p3) * u2 + (p1 * 3 - p0 - p2 * 3 + p3) * u3) * 0.5f;
  };
  c.position = spline(k0.position, k1.position, k2.position, k3.position);
  c.look_at = spline(k0.look_at, k1.look_at, k2.look_at, k3.look_at);
  c.fov_deg = lerp(k1.fov_deg, k2.fov_deg, u);
  return c;
}

namespace {

// Whether `p` is inside the closed surface `mesh`: most of six rays from it
// along the axes cross the surface an odd number of times (a hole or an
// open fin sheet spoils a ray or two, not most).
bool inside(const Mesh& mesh, Vec3f p) {
  const Bounds3f box = compute_bounds(mesh.positions);
  if (!box.contains(p)) return false;
  const fish::RayCast cast = mesh_ray_cast(mesh);
  const float reach = 2 * length(box.hi - box.lo), step = 1e-5f * reach;
  int odd = 0;
  for (Vec3f dir : {Vec3f{1, 0, 0}, Vec3f{-1, 0, 0}, Vec3f{0, 1, 0}, Vec3f{0, -1, 0}, Vec3f{0, 0, 1}, Vec3f{0, 0, -1}}) {
    int crossings = 0;
    Vec3f from = p;
    for (float left = reach; crossings < 1000;) {
      const std::optional<fish::RayHit> hit = cast(from, dir, left);
      if (!hit) break;
      ++crossings, from = from + dir * (hit->t + step), left -= hit->t + step;
    }
    odd += crossings % 2;
  }
  return odd >= 4;
}

}  // namespace

std::optional<std::string> framing_warning(const Scene& scene, const swim::Rig& rig) {
  const swim::SwimState state = swim::state_at(rig, 0);
  const render::Camera c = frame_camera(scene, rig, state, nullptr);
  const swim::FishPose pose = swim::pose_at(rig, state);
  const Vec3f forward = normalize(c.look_at - c.position), right = normalize(cross(forward, c.up));
  const Vec3f up = cross(right, forward);
  const float aspect = float(scene.settings.width) / float(scene.settings.height);
  const bool ortho = c.projection == render::Projection::orthographic;
  const float half = ortho ? 0.5f * c.ortho_height : std::tan(0.5f * radians(c.fov_deg));
  const Bounds3f box = compute_bounds(pose.positions);
  int in_view = 0, in_front = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;  // the fish's extent up the image, in image heights
  for (const Vec3f& p : pose.positions) {
    const Vec3f d = p - c.position;
    const float z = dot(d, forward);
    if (!ortho && z <= 0) continue;
    ++in_front;
    const float scale = ortho ? half : half * z;
    const float x = dot(d, right) / (scale * aspect), y = dot(d, up) / scale;
    in_view += std::abs(x) <= 1 && std::abs(y) <= 1;
    lo = std::min(lo, y), hi = std::max(hi, y);
  }
  const Vec3f centre = (box.lo + box.hi) * 0.5f;
  char m[400];
  if (box.contains(c.position)) {  // the posed mesh copied only for a camera within its box
    Mesh posed = rig.model.mesh;
    posed.positions = pose.positions;
    if (inside(posed, c.position)) {
      std::snprintf(m, sizeof m,
                    "at frame 0 the camera, at [%.3g, %.3g, %.3g], is inside the fish (%.3g m long, from [%.3g, %.3g, "
                    "%.3g] to [%.3g, %.3g, %.3g]): move it out, give the model's units (fish.scale, fish.length), or "
                    "give camera.frame to frame the fish",
                    double(c.position.x), double(c.position.y), double(c.position.z), double(rig.model.length),
                    double(box.lo.x), double(box.lo.y), double(box.lo.z), double(box.hi.x), double(box.hi.y),
                    double(box.hi.z));
      return m;
    }
  }
  if (in_view == 0) {
    std::snprintf(m, sizeof m,
                  "at frame 0 the fish is %s the camera's view: it is at [%.3g, %.3g, %.3g]; aim camera.look_at at "
                  "it, or give camera.frame to frame it",
                  in_front == 0 ? "behind the camera, out of" : "outside", double(centre.x), double(centre.y),
                  double(centre.z));
    return m;
  }
  if ((hi - lo) / 2 < 0.01f) {
    std::snprintf(m, sizeof m,
                  "at frame 0 the fish spans %.2g %% of the image's height: it is %.3g m from the camera and %.3g m "
                  "long; move the camera nearer, or give the model's units (fish.scale, fish.length)",
                  double(50 * (hi - lo)), double(distance(centre, c.position)), double(rig.model.length));
    return m;
  }
  return std::nullopt;
}

namespace {

// The scene's camera moved to frame the fish at rest (frame_camera): for a
// vertex a across, b up and c along the view from the fish's middle, at the
// distance D the camera sees it at a / ((D + c) tan(half width)) of the
// image's half width, so D is the largest of |a| / (fill tan) - c (and the
// same up the image) over the vertices.
render::Camera framing(const Scene& scene, const swim::Rig& rig) {
  constexpr float kFill = 0.9f;
  render::Camera c = scene.camera;
  const std::vector<Vec3f> rest = swim::rest_pose(rig).positions;
  const Bounds3f box = compute_bounds(rest);
  const Vec3f centre = (box.lo + box.hi) * 0.5f;
  const float aspect = float(scene.settings.width) / float(scene.settings.height);
  const Vec3f forward = normalize(c.look_at - c.position), right = normalize(cross(forward, c.up));
  const Vec3f up = cross(right, forward);
  const bool ortho = c.projection == render::Projection::orthographic;
  const float tan_v = std::tan(0.5f * radians(c.fov_deg)), tan_h = tan_v * aspect;
  float most = 0;  // the distance (perspective) or the half height (orthographic) that frames every vertex
  for (const Vec3f& p : rest) {
    const Vec3f d = p - centre;
    const float a = std::abs(dot(d, right)), b = std::abs(dot(d, up)), along = dot(d, forward);
    most = ortho ? std::max({most, a / aspect, b}) : std::max(most, std::max(a / tan_h, b / tan_v) / kFill - along);
  }
  c.look_at = centre;
  if (ortho) {
    c.ortho_height = 2 * most / kFill;
    c.position = centre - forward * (2 * length(box.hi - box.lo));
  } else {
    c.position = centre - forward * most;
  }
  return c;
}

}  // namespace

render::Camera frame_camera(const Scene& scene, const swim::Rig& rig, const swim::SwimState& open,
                            const swim::SwimState* close) {
  const render::Camera framed = scene.camera_frames ? framing(scene, rig) : render::Camera{};
  auto at = [&](const swim::SwimState& state) {
    render::Camera c = scene.camera_frames ? framed : camera_at(scene, state.time);
    if (scene.camera_follows) {
      const Vec3f offset = swim::follow_offset(rig, state);
      c.position += offset, c.look_at += offset;
    }
    return c;
  };
  render::Camera camera = at(open);
  if (close) camera.shutter_travel = at(*close).position - camera.position;
  return camera;
}

}  // namespace finray::app
