// A linear-light RGB image, the renderer's output.
#pragma once

#include <vector>

#include "core/vecmath.h"

namespace finray::render {

struct Image {
  int width = 0;               // pixels
  int height = 0;              // pixels
  std::vector<Vec3f> pixels;   // row-major from the top-left, linear Rec.709/sRGB primaries

  Vec3f& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const Vec3f& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

inline Image make_image(int width, int height) {
  return {width, height, std::vector<Vec3f>(std::size_t(width) * std::size_t(height))};
}

}  // namespace finray::render
