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
    mean_ = mean_surface();
    // The column coordinate q(x) = ∫ dx / length(x): one unit per scale,
    // however the scales shrink along the body, so the rows stay seamless.
    double q = 0;
    for (int i = 0; i <= kTable; ++i) {
      columns_[std::size_t(i)] = float(q);
      q += double(kReach / kTable) / double(scale_length((float(i) + 0.5f) * kReach / kTable));
    }
  }

  bool reads_uv2() const override { return false; }

  PatternSample at(Vec2f uv, float footprint, Vec2f, float) const override {
    PatternSample out;
    out.film = mean_.film;  // where no scale is drawn, the scales' mean
    const float x = uv.x, y = 0.5f - uv.y;
    const float h = half_depth(x);
    const float s = y / h;  // -1 at the belly's midline, +1 at the back's
    // Silvering: the flank and belly, faded toward the back.
    const float silver = 1 - smoothstep(look_.silver_top, look_.silver_top + 0.4f, s);
    out.metallic = out.iridescence = silver;
    if (look_.scale_rows <= 0) return out;
    // The gill cover's edge, curving back at mid-height, bounds the scaled body.
    const float gill = kHead + 0.03f * (1 - s * s);
    const float scaled = smoothstep(gill - 0.01f, gill + 0.02f, x);
    if (scaled <= 0) return out;
    // From afar, the scales' mean; up close, each scale.
    const float near = detail(footprint, scale_height(x));
    Cell cell;
    float shade = mean_.shade, film = mean_.film, rough = mean_.roughness;
    if (near > 0) {
      const float r = (s + 1) * 0.5f * look_.scale_rows, q = column(x);
      cell = look_.plates ? plate(q, r) : scale(q, r);
      // Each scale a little lighter or darker, its film a little thicker or thinner.
      const Surface own = surface(cell);
      const float jitter = hash01(cell.i, cell.j, 0x5ca1e) - 0.5f, thicker = hash01(cell.i, cell.j, 0xf11a) - 0.5f;
      // The lateral line: a row of pored scales.
      const float line_s = lerp(look_.lateral_line_head, look_.lateral_line_tail, smoothstep(0.25f, peduncle_, x));
      const float line =
          look_.lateral_line * (1 - smoothstep(0.2f, 0.55f, std::abs(s - line_s) * 0.5f * look_.scale_rows));
      shade = lerp(shade, own.shade * (1 + 0.12f * jitter) * (1 - line), near);
      film = lerp(film, clamp(own.film + 0.25f * thicker, 0.0f, 1.0f), near);
      rough = lerp(rough, own.roughness, near);
    }
    out.color = Vec3f{1, 1, 1} * lerp(1.0f, shade, scaled);
    out.roughness = lerp(1.0f, rough, scaled);
    out.film = film;
    out.slope = {scaled * near * cell.slope.x, scaled * near * cell.slope.y};
    return out;
  }

 private:
  static constexpr int kTable = 1024;
  static constexpr float kReach = 1.05f;  // body lengths the column table spans
  static constexpr float kRadius = 0.9f;  // a scale's disc, in scale units (0.625 covers the plane)
  static constexpr float kHead = 0.18f;   // no scales in front of the gill cover
  static constexpr float kBevel = 0.15f;  // a plate's bevelled rim, in row heights

  // The scale or plate a point (q columns, r rows along and across the body) lies on.
  struct Cell {
    int i = 0, j = 0;  // which
    float out = 0;     // from its centre (0) to its edge (1)
    float margin = 0;  // 1 at its pigmented edge, 0 inside
    Vec2f slope;       // the surface's slope there along u and v (PatternSample::slope)
  };
  // The rows are offset by half a column; row j's centres at (i + offset, j + 0.5).
  static float offset(int j) { return (j & 1) ? 0.5f : 0.0f; }

  // An overlapping scale: the most anterior whose disc holds the point lies
  // on top, showing its free posterior margin, which rises toward its edge.
  Cell scale(float q, float r) const {
    const int j0 = int(std::floor(r));
    Cell best;
    float best_c = 1e30f, dx = 0, dy = 0;
    for (int j = j0 - 1; j <= j0 + 1; ++j) {
      const float cy = float(j) + 0.5f;
      // The discs that may reach q, most anterior first: the first that holds the point is this row's.
      for (int i = int(std::floor(q - offset(j) - kRadius)) + 1; float(i) + offset(j) < q + kRadius; ++i) {
        const float cx = float(i) + offset(j), ex = q - cx, ey = r - cy;
        if (ex * ex + ey * ey < kRadius * kRadius) {
          if (cx < best_c) best_c = cx, dx = ex, dy = ey, best.i = i, best.j = j;
          break;
        }
      }
    }
    if (best_c > 1e29f) return best;  // (the discs cover the plane: not reached)
    const float d = std::max(std::sqrt(dx * dx + dy * dy), 1e-4f);
    best.out = d / kRadius;
    best.margin = smoothstep(0.72f, 1.0f, best.out);
    const float rise = look_.scale_relief / (d * kRadius);  // along the body and across it, in scale units
    best.slope = {rise * dx / look_.scale_aspect, -rise * dy};
    return best;
  }

  // A bony plate, as a boxfish's carapace: the nearest centre's (the offset
  // rows make them hexagons), flat, bevelled down to dark seams between them.
  Cell plate(float q, float r) const {
    const int j0 = int(std::floor(r));
    const float a = look_.scale_aspect;  // distances in row heights
    float d1 = 1e30f, d2 = 1e30f;
    Vec2f c1, c2;
    Cell best;
    for (int j = j0 - 1; j <= j0 + 1; ++j)
      for (int i = int(std::floor(q - offset(j))) - 1; i <= int(std::floor(q - offset(j))) + 1; ++i) {
        const Vec2f c{(float(i) + offset(j)) * a, float(j) + 0.5f};
        const float d = std::hypot(q * a - c.x, r - c.y);
        if (d < d1) {
          d2 = d1, c2 = c1, d1 = d, c1 = c, best.i = i, best.j = j;
        } else if (d < d2) {
          d2 = d, c2 = c;
        }
      }
    // The distance to the seam, the bisector of the two nearest centres.
    const float gap = std::hypot(c2.x - c1.x, c2.y - c1.y);
    const float seam = (d2 * d2 - d1 * d1) / (2 * gap);
    best.out = clamp(1 - seam / (0.5f * gap), 0.0f, 1.0f);
    best.margin = 1 - smoothstep(0.0f, 0.1f, seam);
    // The bevel: the plate falls toward the seam, so it rises toward its own centre.
    const float fall = seam < kBevel ? look_.scale_relief : 0.0f;
    best.slope = {fall * (c1.x - c2.x) / gap, -fall * (c1.y - c2.y) / gap};
    return best;
  }

  // What a cell paints at a point: its shade, film and roughness multipliers.
  struct Surface {
    float shade = 1, film = 0.5f, roughness = 1;
  };
  Surface surface(const Cell& c) const {
    return {1 - look_.scale_margin * c.margin, 0.3f + 0.3f * c.out, 1 + c.margin * (look_.ctenoid ? 0.8f : 0.3f)};
  }
  // Their means over the cells (without the per-scale jitter, whose mean is
  // none): what a footprint wider than a scale sees.
  Surface mean_surface() const {
    Surface sum{0, 0, 0};
    constexpr int n = 128;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < 2 * n; ++b) {
        const float q = (float(a) + 0.5f) / n, r = 2 * (float(b) + 0.5f) / (2 * n);
        const Surface one = surface(look_.plates ? plate(q + 4, r + 4) : scale(q + 4, r + 4));
        sum.shade += one.shade, sum.film += one.film, sum.roughness += one.roughness;
      }
    const float count = float(n) * float(2 * n);
    return {sum.shade / count, sum.film / count, sum.roughness / count};
  }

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
  Surface mean_;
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

class EyePattern final : public SurfacePattern {
 public:
  PatternSample at(Vec2f, float, Vec2f uv2, float footprint2) const override {
    PatternSample out;
    const float facing = uv2.x, blur = std::max(footprint2, 0.01f);
    const float pupil = smoothstep(kPupil - blur, kPupil + blur, facing);
    const float iris = smoothstep(kIris - blur, kIris + blur, facing);
    out.color = Vec3f{1, 1, 1} * lerp(lerp(kRim, 1.0f, iris), kPupilShade, pupil);
    return out;
  }

 private:
  static constexpr float kPupil = 0.8f, kIris = 0.55f;  // facing at their edges
  static constexpr float kPupilShade = 0.01f, kRim = 0.4f;
};

}  // namespace

std::shared_ptr<const SurfacePattern> make_skin_pattern(const BodyPlan& plan, const SkinLook& look) {
  return std::make_shared<SkinPattern>(plan, look);
}
std::shared_ptr<const SurfacePattern> make_fin_pattern(const FinLook& look) {
  return std::make_shared<FinPattern>(look);
}
std::shared_ptr<const SurfacePattern> make_eye_pattern() { return std::make_shared<EyePattern>(); }

}  // namespace finray::fish
