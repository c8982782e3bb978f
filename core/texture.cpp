#include "core/texture.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace finray {

Texture::Texture(int width, int height, std::vector<Vec3f> texels) {
  if (width <= 0 || height <= 0 || texels.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("texture: the texels do not fill " + std::to_string(width) + "x" +
                                std::to_string(height));
  levels_.push_back({width, height, std::move(texels)});
  // Each level the 2x2 box average of the one above (an odd edge wraps into the first texel).
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& up = levels_.back();
    Level down{std::max(1, up.width / 2), std::max(1, up.height / 2), {}};
    down.texels.resize(std::size_t(down.width) * std::size_t(down.height));
    for (int y = 0; y < down.height; ++y)
      for (int x = 0; x < down.width; ++x) {
        const int x0 = up.width > 1 ? 2 * x : x, y0 = up.height > 1 ? 2 * y : y;
        const int x1 = up.width > 1 ? x0 + 1 : x0, y1 = up.height > 1 ? y0 + 1 : y0;
        down.texels[std::size_t(y) * std::size_t(down.width) + std::size_t(x)] =
            (up.at(x0, y0) + up.at(x1, y0) + up.at(x0, y1) + up.at(x1, y1)) * 0.25f;
      }
    levels_.push_back(std::move(down));
  }
}

Vec3f Texture::Level::bilinear(Vec2f uv) const {
  const float x = (uv.x - std::floor(uv.x)) * float(width) - 0.5f;
  const float y = (uv.y - std::floor(uv.y)) * float(height) - 0.5f;
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - float(x0), fy = y - float(y0);
  return lerp(lerp(at(x0, y0), at(x0 + 1, y0), fx), lerp(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy);
}

Vec3f Texture::sample(Vec2f uv, float lod) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return levels_[0].texels[0];
  lod = clamp(std::isfinite(lod) ? lod : 0.0f, 0.0f, float(levels_.size() - 1));
  const int l = std::min(int(lod), int(levels_.size()) - 1);
  const float f = lod - float(l);
  const Vec3f a = levels_[std::size_t(l)].bilinear(uv);
  return f > 0 && l + 1 < int(levels_.size()) ? lerp(a, levels_[std::size_t(l) + 1].bilinear(uv), f) : a;
}

}  // namespace finray
