// Camera rays from image-plane coordinates: pinhole or thin lens
// (perspective), or parallel (orthographic); and where in the image a ray can
// meet the scene at all.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "core/vecmath.h"
#include "renderer/integrator.h"  // Ray
#include "renderer/ray_scene.h"
#include "renderer/scene.h"

namespace finray::render {

class CameraRays {
 public:
  CameraRays(const Camera& c, const RenderSettings& s) : c_(c) {
    forward_ = normalize(c.look_at - c.position);
    right_ = normalize(cross(forward_, c.up));
    up_ = cross(right_, forward_);
    const float aspect = float(s.width) / float(s.height);
    half_h_ = c.projection == Projection::orthographic ? 0.5f * c.ortho_height : std::tan(0.5f * radians(c.fov_deg));
    half_w_ = half_h_ * aspect;
    focus_ = c.focus_distance > 0 ? c.focus_distance : length(c.look_at - c.position);
    // A pixel's size: its angle (perspective) or its width in metres (orthographic).
    pixel_ = 2 * half_h_ / float(s.height);
  }
  Vec3f forward() const { return forward_; }
  bool has_lens() const { return c_.projection == Projection::perspective && c_.aperture_radius > 0; }

  // A rectangle of the image, in pixels (x right, y down from the top left).
  struct PixelRect {
    float x0, y0, x1, y1;
    // Whether it overlaps [x0, x1) x [y0, y1) widened by `margin` on every side.
    bool overlaps(float ax0, float ay0, float ax1, float ay1, float margin) const {
      return ax0 - margin < x1 && ax1 + margin > x0 && ay0 - margin < y1 && ay1 + margin > y0;
    }
  };
  // Where in a w x h image a ray can meet anything inside `box`: the bounding
  // rectangle of the box's corners as the camera sees them (a convex box
  // projects inside its corners' hull). The whole plane when that is not a
  // bound: a lens or a moving camera, or a corner behind a pinhole.
  PixelRect reach(const Bounds3f& box, int w, int h) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const PixelRect all{-kInf, -kInf, kInf, kInf};
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z))
      return {kInf, kInf, -kInf, -kInf};  // nothing to meet
    if (has_lens() || !(c_.shutter_travel == Vec3f{})) return all;
    PixelRect r{kInf, kInf, -kInf, -kInf};
    for (int k = 0; k < 8; ++k) {
      const Vec3f d =
          Vec3f{k & 1 ? box.hi.x : box.lo.x, k & 2 ? box.hi.y : box.lo.y, k & 4 ? box.hi.z : box.lo.z} - c_.position;
      float sx = dot(d, right_) / half_w_, sy = dot(d, up_) / half_h_;
      if (c_.projection == Projection::perspective) {
        const float z = dot(d, forward_);
        if (!(z > 0)) return all;
        sx /= z, sy /= z;
      }
      const float x = (sx + 1) * 0.5f * float(w), y = (1 - sy) * 0.5f * float(h);
      if (!std::isfinite(x) || !std::isfinite(y)) return all;
      r = {std::min(r.x0, x), std::min(r.y0, y), std::max(r.x1, x), std::max(r.y1, y)};
    }
    return r;
  }

  // Where a point appears in a w x h image, in pixels (x right, y down from
  // the top left corner, a pixel's centre at +0.5), through the lens's
  // centre at shutter open; nullopt for a point behind a perspective camera.
  // A direction (`at_infinity`) is where a point infinitely far along it
  // appears: where the sky is.
  std::optional<Vec2f> project(Vec3f point, int w, int h, bool at_infinity = false) const {
    const Vec3f d = at_infinity ? point : point - c_.position;
    float sx = dot(d, right_) / half_w_, sy = dot(d, up_) / half_h_;
    if (c_.projection == Projection::perspective) {
      const float z = dot(d, forward_);
      if (!(z > 0)) return std::nullopt;
      sx /= z, sy /= z;
    } else if (at_infinity) {
      return std::nullopt;  // a parallel camera sees no direction at one place
    }
    return Vec2f{(sx + 1) * 0.5f * float(w), (1 - sy) * 0.5f * float(h)};
  }

  // (sx, sy) in [-1, 1]^2 across the image, x right and y up; `lens` and
  // `time` uniform in [0, 1).
  // The ray as a batch query: from its start over its whole length.
  RayQuery generate(float sx, float sy, Vec2f lens, float time) const {
    Vec3f origin = c_.position + c_.shutter_travel * time, dir;
    const Vec3f across = right_ * (sx * half_w_) + up_ * (sy * half_h_);
    if (c_.projection == Projection::orthographic) {
      origin = origin + across, dir = forward_;
    } else {
      dir = normalize(forward_ + across);
      if (has_lens()) {
        // Thin lens: every ray through the pixel's point on the focus plane.
        const Vec3f focus_point = origin + dir * (focus_ / dot(dir, forward_));
        const Vec2f d = concentric_disk(lens);
        origin = origin + (right_ * d.x + up_ * d.y) * c_.aperture_radius;
        dir = normalize(focus_point - origin);
      }
    }
    return {origin, dir, 0.0f, std::numeric_limits<float>::infinity(), time};
  }
  // The camera ray of a query, with its footprint: one pixel wide at the
  // start (orthographic), or widening by a pixel's angle (perspective).
  Ray ray(const RayQuery& q) const {
    const bool parallel = c_.projection == Projection::orthographic;
    return {q.origin, q.dir, q.time, parallel ? pixel_ : 0.0f, parallel ? 0.0f : pixel_};
  }

 private:
  // Shirley & Chiu's concentric map of the square onto the unit disc.
  static Vec2f concentric_disk(Vec2f u) {
    const float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {};
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
      r = a, phi = (kPi / 4) * (b / a);
    } else {
      r = b, phi = kPi / 2 - (kPi / 4) * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
  }

  Camera c_;
  Vec3f forward_, right_, up_;
  float half_w_ = 1, half_h_ = 1, focus_ = 1, pixel_ = 0;
};

}  // namespace finray::render
