// A colour texture with its mip pyramid: bilinear within a level, linear
// between levels (trilinear filtering), wrapping in both directions. The
// level comes from the footprint of the ray that looks it up, so a texture
// seen from far is averaged rather than aliased.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "core/vecmath.h"

namespace finray {

class Texture {
 public:
  // Linear RGB texels, row-major from the top-left (glTF's uv origin).
  Texture(int width, int height, std::vector<Vec3f> texels);

  int width() const { return levels_[0].width; }
  int height() const { return levels_[0].height; }
  int level_count() const { return int(levels_.size()); }

  // The colour at uv, at level of detail `lod` (0: full resolution; each
  // step halves it; clamped to the pyramid).
  Vec3f sample(Vec2f uv, float lod = 0) const;
  // The level at which a footprint `texel_width` texels of level 0 wide is one texel.
  static float lod_for(float texel_width) { return texel_width > 1 ? std::log2(texel_width) : 0.0f; }

 private:
  struct Level {
    int width, height;
    std::vector<Vec3f> texels;
    Vec3f at(int x, int y) const {
      x = ((x % width) + width) % width, y = ((y % height) + height) % height;
      return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
    Vec3f bilinear(Vec2f uv) const;
  };
  std::vector<Level> levels_;
};

}  // namespace finray
