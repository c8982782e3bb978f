#include "core/texture.h"

#include <gtest/gtest.h>

namespace finray {
namespace {

Texture checker(int n) {
  std::vector<Vec3f> t(std::size_t(n) * std::size_t(n));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) t[std::size_t(y * n + x)] = Vec3f{1, 1, 1} * float((x + y) % 2);
  return Texture(n, n, std::move(t));
}

TEST(Texture, BilinearAtTexelCentresAndBetween) {
  const Texture t(2, 1, {{0, 0, 0}, {1, 2, 3}});
  EXPECT_EQ(t.sample({0.25f, 0.5f}).y, 0.0f);            // the first texel's centre
  EXPECT_EQ(t.sample({0.75f, 0.5f}).y, 2.0f);            // the second's
  EXPECT_NEAR(t.sample({0.5f, 0.5f}).y, 1.0f, 1e-6f);    // half way
  EXPECT_NEAR(t.sample({1.25f, -0.5f}).y, 0.0f, 1e-6f);  // wraps
}

TEST(Texture, MipPyramidAveragesDownToTheMean) {
  const Texture t = checker(64);
  EXPECT_EQ(t.level_count(), 7);  // 64, 32, ..., 1
  for (float lod : {1.0f, 3.5f, 6.0f, 99.0f}) EXPECT_NEAR(t.sample({0.3f, 0.7f}, lod).x, 0.5f, 1e-5f) << lod;
  EXPECT_EQ(Texture::lod_for(8), 3.0f);
  EXPECT_EQ(Texture::lod_for(0.5f), 0.0f);
  const Texture odd(3, 1, {{3, 3, 3}, {0, 0, 0}, {0, 0, 0}});  // an odd edge keeps the pyramid defined
  EXPECT_EQ(odd.level_count(), 2);
  EXPECT_THROW(Texture(2, 2, {{0, 0, 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace finray
