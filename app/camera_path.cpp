#include "app/camera_path.h"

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

render::Camera frame_camera(const Scene& scene, const swim::Rig& rig, const swim::SwimState& open,
                            const swim::SwimState* close) {
  auto at = [&](const swim::SwimState& state) {
    render::Camera c = camera_at(scene, state.time);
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
