// core/lanes.h: each lane is the scalar arithmetic's, bit for bit, and the
// masks pick, reduce and test lane by lane.
#include "core/lanes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace finray::lanes {
namespace {

TEST(Lanes, EachLaneIsTheScalarArithmetic) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> any_size(-1e3f, 1e3f);
  for (int trial = 0; trial < 1000; ++trial) {
    float a[kWidth], b[kWidth];
    for (std::size_t l = 0; l < kWidth; ++l) a[l] = any_size(rng), b[l] = any_size(rng);
    const Floats va = load(a), vb = load(b);
    const Floats root = lanes::sqrt(va * va + vb), ratio = va / vb, most = lanes::max(va, vb),
                 least = lanes::min(va, vb);
    const Floats clamped = clamp01(va / 1e3f + 0.5f);
    for (std::size_t l = 0; l < kWidth; ++l) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(root[l]), std::bit_cast<std::uint32_t>(std::sqrt(a[l] * a[l] + b[l])));
      EXPECT_EQ(ratio[l], a[l] / b[l]);
      EXPECT_EQ(most[l], std::max(a[l], b[l]));
      EXPECT_EQ(least[l], std::min(a[l], b[l]));
      EXPECT_EQ(clamped[l], std::clamp(a[l] / 1e3f + 0.5f, 0.0f, 1.0f));
    }
  }
}

TEST(Lanes, MasksPickLaneByLaneAndAnySeesOneLane) {
  const Floats a{1, 2, 3, 4}, b{-1, -2, -3, -4};
  const Mask some = a > 2.5f;
  const Floats picked = pick(some, a, b);
  const float expected[kWidth] = {-1, -2, 3, 4};
  for (std::size_t l = 0; l < kWidth; ++l) EXPECT_EQ(picked[l], expected[l]);
  EXPECT_TRUE(any(some));
  EXPECT_FALSE(any(a > 4.0f));
  for (std::size_t l = 0; l < kWidth; ++l) {
    Mask one{};
    one[l] = -1;
    EXPECT_TRUE(any(one)) << l;
  }
  EXPECT_EQ(sum(a), 10.0f);
  EXPECT_EQ(splat(2.5f)[3], 2.5f);
}

}  // namespace
}  // namespace finray::lanes
