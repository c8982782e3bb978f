#include "renderer/pixel_filter.h"

#include <algorithm>
#include <cmath>

namespace finray::render {
namespace {

class GaussianTable {
 public:
  static constexpr int kSize = 512;
  static constexpr float kSigma = 0.5f;  // pixels
  GaussianTable() {
    // Inverse of the truncated normal CDF by bisection on erf.
    const double lo = std::erf(-3 / std::sqrt(2.0)), hi = -lo;
    for (int i = 0; i <= kSize; ++i) {
      const double target = lo + (hi - lo) * i / kSize;
      double a = -3, b = 3;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (a + b);
        (std::erf(m / std::sqrt(2.0)) < target ? a : b) = m;
      }
      inverse_[i] = float(0.5 * (a + b)) * kSigma;
    }
  }
  float offset(float u) const {
    const float x = u * kSize;
    const int i = std::min(int(x), kSize - 1);
    return lerp(inverse_[i], inverse_[i + 1], x - float(i));
  }

 private:
  float inverse_[kSize + 1];
};

}  // namespace

Vec2f filter_sample(PixelFilter filter, Vec2f u) {
  if (filter == PixelFilter::box) return u;
  static const GaussianTable table;
  return {0.5f + table.offset(u.x), 0.5f + table.offset(u.y)};
}

}  // namespace finray::render
