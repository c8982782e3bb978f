#include "fish/skin.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/hash.h"

namespace finray::fish {
namespace {

// A number in [0, 1) for the scale at (i, j).
float hash01(int i, int j, std::uint64_t salt) {
  const std::uint64_t key = (std::uint64_t(std::uint32_t(i)) << 32 | std::uint32_t(j)) ^ salt;
  return float(mix64(key) >> 40) * 0x1.0p-24f;
}

// How much of the detail of size `size` survives a footprint `footprint`
// wide: all of it under a quarter of its size, none once it is as wide.
float detail(float footprint, float size) { return 1 - smoothstep(0.25f, 1.0f, footprint / size); }

class SkinPattern final : public SurfacePattern {
 public:
  SkinPattern(const BodyPlan& plan, const SkinLook& look) : peduncle_(plan.peduncle), look_(look) {
    // The half-depth along the body, tabulated (the plan's profiles are powers).
    float deepest = 0;
    for (int i = 0; i <= kTable; ++i) {
      depth_[std::size_t(i)] = std::max(plan.half_depth(std::min(float(i) * kReach / kTable, peduncle_)), 1e-4f);
      deepest = std::max(deepest, depth_[std::size_t(i)]);
    }
    min_half_depth_ = 0.3f * deepest;  // scales near the snout and peduncle no smaller than this
    if (look.scale_rows <= 0) return;
    // The column coordinate q(x) = ∫ dx / length(x): one unit per scale,
    // however the scales shrink along the body, so the rows stay seamless.
    double q = 0;
    for (int i = 0; i <= kTable; ++i) {
      columns_[std::size_t(i)] = float(q);
      q += double(kReach / kTable) / double(scale_length((float(i) + 0.5f) * kReach / kTable));
    }
  }

  PatternSample at(Vec2f uv, float footprint, Vec2f, float) const override {
    PatternSample out;
    out.film = kMeanFilm;  // where no scale is drawn, the scales' mean
    const float x = uv.x, y = 0.5f - uv.y;
    const float h = half_depth(x);
    const float s = y / h;  // -1 at the belly's midline, +1 at the back's
    // Silvering: the flank and belly, faded toward the back.
    const float silver = 1 - smoothstep(look_.silver_top, look_.silver_top + 0.4f, s);
    out.metallic = out.iridescence = silver;
    if (look_.scale_rows <= 0) return out;
    const float height = scale_height(x);
    // The gill cover's edge, curving back at mid-height, bounds the scaled body.
    const float gill = kHead + 0.03f * (1 - s * s);
    const float keep = detail(footprint, height) * smoothstep(gill - 0.01f, gill + 0.02f, x);
    if (keep <= 0) return out;
    // The scale on top here: the most anterior whose disc holds the point.
    const float r = (s + 1) * 0.5f * look_.scale_rows, q = column(x);
    const int j0 = int(std::floor(r));
    float best_c = 1e30f, dx = 0, dy = 0;
    int best_i = 0, best_j = 0;
    for (int j = j0 - 1; j <= j0 + 1; ++j) {
      const float offset = (j & 1) ? 0.5f : 0.0f, cy = float(j) + 0.5f;
      // The discs that may reach q, most anterior first: the first that holds the point is this row's.
      for (int i = int(std::floor(q - offset - kRadius)) + 1; float(i) + offset < q + kRadius; ++i) {
        const float cx = float(i) + offset, ex = q - cx, ey = r - cy;
        if (ex * ex + ey * ey < kRadius * kRadius) {
          if (cx < best_c) best_c = cx, dx = ex, dy = ey, best_i = i, best_j = j;
          break;
        }
      }
    }
    if (best_c > 1e29f) return out;  // (the discs cover the plane: not reached)
    const float d = std::max(std::sqrt(dx * dx + dy * dy), 1e-4f), m = d / kRadius;  // 0 centre .. 1 free margin
    const float margin = smoothstep(0.72f, 1.0f, m);
    // Each scale a little lighter or darker, its film a little thicker or thinner.
    const float jitter = hash01(best_i, best_j, 0x5ca1e) - 0.5f;
    const float shade = (1 - look_.scale_margin * margin) * (1 + 0.12f * jitter);
    const float mean_shade = 1 - look_.scale_margin * 0.3f;
    // The lateral line: a row of pored scales.
    const float line_s = lerp(look_.lateral_line_head, look_.lateral_line_tail, smoothstep(0.25f, peduncle_, x));
    const float line =
        look_.lateral_line * (1 - smoothstep(0.2f, 0.55f, std::abs(s - line_s) * 0.5f * look_.scale_rows));
    out.color = Vec3f{1, 1, 1} * (lerp(mean_shade, shade, keep) * (1 - line * keep));
    out.roughness = 1 + keep * margin * (look_.ctenoid ? 0.8f : 0.3f);
    out.film =
        lerp(kMeanFilm, clamp(0.3f + 0.25f * (hash01(best_i, best_j, 0xf11a) - 0.5f) + 0.3f * m, 0.0f, 1.0f), keep);
    // The scale rises toward its free margin: along the body and across it.
    const float rise = look_.scale_relief * keep / (d * kRadius);
    out.slope = {rise * dx / look_.scale_aspect, -rise * dy};
    return out;
  }

 private:
  static constexpr int kTable = 1024;
  static constexpr float kReach = 1.05f;    // body lengths the column table spans
  static constexpr float kRadius = 0.9f;    // a scale's disc, in scale units (0.625 covers the plane)
  static constexpr float kHead = 0.18f;     // no scales in front of the gill cover
  static constexpr float kMeanFilm = 0.5f;  // the film over a scale, on average (0.3 + 0.3 m, m from ~0.35 to 1)

  // Linear in a table of kTable + 1 entries over [0, kReach], held at its ends.
  static float lookup(const std::array<float, kTable + 1>& table, float x) {
    const float t = clamp(x / kReach, 0.0f, 1.0f) * kTable;
    const int i = std::min(int(t), kTable - 1);
    return lerp(table[std::size_t(i)], table[std::size_t(i) + 1], t - float(i));
  }
  float half_depth(float x) const { return lookup(depth_, x); }
  float scale_height(float x) const { return 2 * std::max(half_depth(x), min_half_depth_) / look_.scale_rows; }
  float scale_length(float x) const { return look_.scale_aspect * scale_height(x); }
  float column(float x) const {
    return lookup(columns_, x) + (x > kReach ? (x - kReach) / scale_length(kReach) : 0.0f);
  }

  float peduncle_;
  SkinLook look_;
  float min_half_depth_ = 0;
  std::array<float, kTable + 1> depth_{}, columns_{};
};

class FinPattern final : public SurfacePattern {
 public:
  explicit FinPattern(const FinLook& look) : look_(look) {}

  PatternSample at(Vec2f, float, Vec2f uv2, float footprint2) const override {
    PatternSample out;
    const float a = uv2.x / look_.ray_spacing, b = clamp(uv2.y, 0.0f, 1.0f);
    const float keep = detail(footprint2, look_.ray_spacing);
    // The rays, at whole a, branch toward the edge: a second set between them.
    auto ray = [](float t, float& slope) {
      const float off = t - std::round(t), dist = std::abs(off);
      const float e = clamp((dist - 0.05f) / 0.17f, 0.0f, 1.0f);
      slope = dist > 0.05f && dist < 0.22f ? -std::copysign(4 * e * (1 - e), off) : 0.0f;
      return 1 - smoothstep(0.05f, 0.22f, dist);
    };
    float slope1, slope2;
    const float branch = smoothstep(0.45f, 0.7f, b);
    const float r1 = ray(a, slope1), r2 = ray(a + 0.5f, slope2) * branch;
    const float rays = std::max(r1, r2) * keep;
    out.color = Vec3f{1, 1, 1} * (1 - look_.ray_darkness * rays);
    // The membrane thins toward the edge; the rays pass little.
    out.transmission = (1 + look_.edge_clearing * b * b) * (1 - 0.7f * rays);
    out.slope2 = {0.15f * keep * (r1 >= r2 ? slope1 : slope2 * branch), 0};
    return out;
  }

 private:
  FinLook look_;
};

}  // namespace

std::shared_ptr<const SurfacePattern> make_skin_pattern(const BodyPlan& plan, const SkinLook& look) {
  return std::make_shared<SkinPattern>(plan, look);
}
std::shared_ptr<const SurfacePattern> make_fin_pattern(const FinLook& look) {
  return std::make_shared<FinPattern>(look);
}

}  // namespace finray::fish
