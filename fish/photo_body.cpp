#include "fish/photo_parts.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace finray::fish {
namespace {

// A table over the body's columns, read at body-plan x (linear between columns).
std::function<float(float)> table(std::vector<float> values, float px_per_length) {
  return [values = std::move(values), px_per_length](float x) {
    const float f = std::clamp(x * px_per_length - 0.5f, 0.0f, float(values.size() - 1));
    const auto i = std::size_t(f);
    const std::size_t j = std::min(i + 1, values.size() - 1);
    return lerp(values[i], values[j], f - float(i));
  };
}

// How a body's width over its depth runs from the head to the peduncle, as
// the ends' shares of the body's own: a compressed fish's tail is flatter
// than its head (a squirrelfish's falls from 0.50 to 0.32), an eel's tail is
// a blade (0.88 to 0.55), a globular fish's rounder throughout (a
// porcupinefish's 0.95 to 0.82); a fusiform fish's holds (a tuna's keels
// even widen its peduncle).
//
// A compressed fish seen from above is a spindle of its own, not its side's
// diamond: a filefish's or a squirrelfish's deep body narrows to a blunt
// head. Its width is an envelope widest about a third of the way back
// (fish/procedural.h's profile(u, 0.45, 1.0), which peaks at u = 0.31),
// that follows the depth only toward the peduncle (by u^6), where the body
// is a thin keel either way. The envelope's three numbers were fitted on
// the closed loop's two compressed species (docs/photo.md).
//
// A flatfish seen edge-on is a spindle too, thickest about its middle,
// where its gut is (profile(u, 0.5, 0.8): the procedural flounder's own
// thickness, the only flatfish the loop has, and so fitted on it).
struct WidthTaper {
  float head, tail;
  bool spindle = false;      // an envelope, not the depth, away from the tail
  float rise = 0, fall = 0;  // the envelope's profile(u, rise, fall)
};
constexpr float kSpindleTail = 6.0f;
// A cetacean's tail stock is a keel, deep and narrow, above its flukes: its
// width over depth falls to this share of the thorax's at the peduncle
// (fitted on the procedural dolphin, whose falls to 0.47 of it by a curve,
// docs/photo.md).
constexpr float kTailStockShare = 0.7f;
WidthTaper width_taper(BodyShape shape) {
  switch (shape) {
    case BodyShape::compressed:
      return {1.25f, 0.8f, true, 0.45f, 1.0f};
    case BodyShape::flat:
      return {1.0f, 1.0f, true, 0.5f, 0.8f};
    case BodyShape::elongate:
      return {1.0f, 0.62f};
    case BodyShape::globular:
      return {1.05f, 0.88f};
    default:
      return {1.0f, 1.0f};
  }
}

// The body's half-width column by column from its half-depth `half`, before
// it is scaled to the width asked. An elongate fish's tail is compressed
// behind its vent: its width holds its share of the depth ahead of `vent`
// (the share of the body's columns where its anal fin rises, an eel's vent
// just ahead of it; none: the head) and narrows smoothly from there to the
// tail's share.
std::vector<float> width_profile(const std::vector<float>& half, BodyShape shape, bool flukes, float vent) {
  WidthTaper taper = width_taper(shape);
  if (flukes) taper.tail = std::min(taper.tail, kTailStockShare);
  const float deepest = *std::max_element(half.begin(), half.end());
  std::vector<float> wide(half.size());
  for (std::size_t i = 0; i < wide.size(); ++i) {
    const float u = float(i) / float(std::max<std::size_t>(1, wide.size() - 1));
    const float along = shape == BodyShape::elongate ? smoothstep(vent, 1.0f, u) : u;
    const float by_depth = half[i] * lerp(taper.head, taper.tail, along);
    if (!taper.spindle) {
      wide[i] = by_depth;
      continue;
    }
    const float follows = std::pow(u, kSpindleTail);
    wide[i] = follows * by_depth + (1 - follows) * deepest * profile(u, taper.rise, taper.fall);
  }
  return wide;
}

}  // namespace

float profile_agreement(const Silhouette& a, const Silhouette& b) {
  constexpr int n = 64;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int k = 0; k < n; ++k) {
    const float t = float(k) / float(n - 1);
    const double p = a.half_depth(lerp(float(a.snout), float(a.tail), t)),
                 q = b.half_depth(lerp(float(b.snout), float(b.tail), t));
    sa += p, sb += q, saa += p * p, sbb += q * q, sab += p * q;
  }
  const double cov = sab - sa * sb / n, va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? float(cov / std::sqrt(va * vb)) : 0.0f;
}

float front_over_back(const Silhouette& s) {
  constexpr int n = 16;  // stations a quarter
  auto height = [&](float t) {
    const int x = std::clamp(int(lerp(float(s.snout), float(s.tail), t)), 0, s.fish.cols - 1);
    return double(cv::countNonZero(s.fish.col(x)));
  };
  double front = 0, back = 0;
  for (int k = 0; k < n; ++k) {
    const float t = 0.25f * (float(k) + 0.5f) / float(n);
    front += height(t), back += height(1 - t);
  }
  return back > 0 ? float(front / back) : std::numeric_limits<float>::infinity();
}

TopSpace top_space(const Silhouette& top, const Silhouette& side, const PlanSpace& space) {
  const float top_body = float(std::max(1, top.peduncle - top.snout)),
              side_body = float(std::max(1, side.peduncle - side.snout));
  return {float(top.snout), top.centre(float(top.peduncle)), side_body / top_body / space.length};
}

std::function<float(float)> width_from_top(const Silhouette& top, const TopSpace& ts) {
  std::vector<float> half(top.top.size());
  for (std::size_t i = 0; i < half.size(); ++i) half[i] = 0.5f * (top.bottom[i] - top.top[i]) * ts.plan_per_px;
  return table(std::move(half), 1 / ts.plan_per_px);
}

PlanSpace plan_space(const Silhouette& s) {
  // The axis' row: the body's centre line, averaged over its depth.
  double sum = 0, weight = 0;
  for (std::size_t i = 0; i < s.top.size(); ++i) {
    const double h = s.bottom[i] - s.top[i];
    sum += h * 0.5 * (s.top[i] + s.bottom[i]), weight += h;
  }
  return {float(s.snout), float(sum / std::max(weight, 1e-9)), float(s.tail + 1 - s.snout)};
}

BodyPlan body_plan(const Silhouette& s, const PlanSpace& space, float width, BodyShape shape, bool flukes,
                   const Silhouette* top) {
  std::vector<float> half, mid;
  for (std::size_t i = 0; i < s.top.size(); ++i) {
    half.push_back(0.5f * (s.bottom[i] - s.top[i]) / space.length);
    mid.push_back((space.axis - 0.5f * (s.top[i] + s.bottom[i])) / space.length);
  }
  // The width profile scaled so that the greatest width is `width` times the greatest depth.
  float vent = 0;
  for (const SilhouetteFin& f : s.fins)
    if (f.kind == FinKind::anal && f.moving && vent == 0)
      vent = std::clamp(float(f.box.x - s.snout) / float(std::max<std::size_t>(1, half.size() - 1)), 0.0f, 0.9f);
  std::vector<float> wide = width_profile(half, shape, flukes, vent);
  const float scale = width * *std::max_element(half.begin(), half.end()) / *std::max_element(wide.begin(), wide.end());
  for (float& w : wide) w *= scale;
  BodyPlan plan{.peduncle = float(s.peduncle + 1 - s.snout) / space.length,
                .section = 2.2f,
                .half_depth = table(half, space.length),
                .half_width = top ? width_from_top(*top, top_space(*top, s, space)) : table(wide, space.length),
                .color =
                    [](float, float) {
                      return Vec3f{1, 1, 1};
                    },
                .mid = table(mid, space.length)};
  return plan;
}

BodyShape shape_of(const Silhouette& s) {
  const float aspect = float(s.peduncle - s.snout) / std::max(s.greatest_depth(), 1.0f);
  return aspect >= 7 ? BodyShape::elongate : aspect < 2.6f ? BodyShape::compressed : BodyShape::fusiform;
}

float default_width(BodyShape shape) {
  switch (shape) {
    case BodyShape::compressed:
      return 0.45f;
    case BodyShape::elongate:
      return 0.9f;
    case BodyShape::globular:
      return 0.95f;
    case BodyShape::flat:
      return 0.17f;
    default:
      return 0.65f;
  }
}

}  // namespace finray::fish
