#include "renderer/sampler.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace finray::render {
namespace {

// A sampler that owns its pixel's seed (the base before it, so built first).
struct OwnSeed {
  PixelSeed seed;
};
struct PixelSampler : OwnSeed, Sampler {
  PixelSampler(std::uint64_t seed, std::uint32_t frame, std::uint32_t pixel, std::uint32_t sample)
      : OwnSeed{PixelSeed(seed, frame, pixel)}, Sampler(OwnSeed::seed, sample) {}
  PixelSampler(const PixelSampler&) = delete;  // the copy would point at this one's seed
};

TEST(Sampler, DeterministicPerPixelSampleAndDimension) {
  PixelSampler a(1, 2, 3, 4), b(1, 2, 3, 4), c(1, 2, 3, 5), d(1, 2, 4, 4), e(2, 2, 3, 4);
  const Vec2f va = a.next2(), vb = b.next2();
  EXPECT_EQ(va.x, vb.x);
  EXPECT_EQ(va.y, vb.y);
  EXPECT_NE(va.x, c.next2().x);
  EXPECT_NE(va.x, d.next2().x);
  EXPECT_NE(va.x, e.next2().x);
  EXPECT_NE(a.next2().x, va.x);  // the next dimension differs
}

TEST(Sampler, NextIsTheFirstCoordinateOfNext2) {
  for (std::uint32_t s = 0; s < 64; ++s) {
    PixelSampler a(9, 4, 1234, s), b(9, 4, 1234, s);
    for (int d = 0; d < 20; ++d) {
      if (d % 3 == 1) {  // mixed with whole pairs, which stay in step
        const Vec2f u = a.next2(), v = b.next2();
        EXPECT_EQ(u.x, v.x);
        EXPECT_EQ(u.y, v.y);
      } else {
        EXPECT_EQ(a.next(), b.next2().x) << s << " " << d;
      }
    }
  }
}

// A row's positions drawn at once are each pixel's first pair, bit for bit,
// and its sampler goes on from the second.
TEST(Sampler, PixelPositionsAreEachPixelsFirstPair) {
  std::vector<PixelSeed> row;
  for (std::uint32_t p = 0; p < 13; ++p) row.emplace_back(4, 2, 1000 + p);
  const PixelPositions positions(row);
  for (std::uint32_t s = 0; s < 40; ++s) {
    float u[PixelPositions::kMax], v[PixelPositions::kMax];
    positions.draw(s, u, v);
    for (std::size_t i = 0; i < row.size(); ++i) {
      Sampler one(row[i], s), rest(row[i], s, 1);
      const Vec2f first = one.next2();
      EXPECT_EQ(u[i], first.x) << s << " " << i;
      EXPECT_EQ(v[i], first.y) << s << " " << i;
      const Vec2f second = one.next2(), from_rest = rest.next2();
      EXPECT_EQ(second.x, from_rest.x);
      EXPECT_EQ(second.y, from_rest.y);
    }
  }
}

TEST(Sampler, SamplesOfAPixelAreStratified) {
  // (0,2)-sequence: 16 samples put exactly one point in each 4x4 cell and in
  // each 1x16 and 16x1 elementary interval, in every dimension pair.
  for (std::uint32_t pixel : {0u, 17u, 12345u})
    for (int dim = 0; dim < 4; ++dim) {
      std::set<int> cells, rows, cols;
      for (std::uint32_t s = 0; s < 16; ++s) {
        PixelSampler sm(7, 1, pixel, s);
        Vec2f u;
        for (int k = 0; k <= dim; ++k) u = sm.next2();
        ASSERT_GE(u.x, 0.0f);
        ASSERT_LT(u.x, 1.0f);
        cells.insert(int(u.x * 4) * 4 + int(u.y * 4));
        rows.insert(int(u.y * 16));
        cols.insert(int(u.x * 16));
      }
      EXPECT_EQ(cells.size(), 16u);
      EXPECT_EQ(rows.size(), 16u);
      EXPECT_EQ(cols.size(), 16u);
    }
}

// Each pair of dimensions has its own shuffle of the sample order, and the
// first pair (the position in the pixel) is set apart by the others'. Without
// the shuffles, two dimensions would be nested scrambles of one sequence:
// samples in the same half, quarter... of one would share the half, quarter...
// of the other, and 16 samples would fill only 4 of the 4x4 cells of the pair.
// Shuffled, they fill about 10.3 (16 points thrown at random into 16 cells).
TEST(Sampler, DimensionPairsAreDecorrelated) {
  const int pixels = 200;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 4; ++b) {
      double filled = 0;
      for (std::uint32_t pixel = 0; pixel < pixels; ++pixel) {
        std::set<int> cells;
        for (std::uint32_t s = 0; s < 16; ++s) {
          PixelSampler sm(5, 2, pixel, s);
          float u[4];
          for (float& v : u) v = sm.next2().x;
          cells.insert(int(u[a] * 4) * 4 + int(u[b] * 4));
        }
        filled += double(cells.size()) / pixels;
      }
      EXPECT_GT(filled, 9.0) << a << " " << b;
      EXPECT_LT(filled, 12.0) << a << " " << b;
    }
}

TEST(Sampler, MeanIsUniform) {
  double sum = 0;
  const int n = 1 << 14;
  for (int p = 0; p < n; ++p) sum += PixelSampler(3, 0, std::uint32_t(p), 0).next();
  EXPECT_NEAR(sum / n, 0.5, 0.01);
}

}  // namespace
}  // namespace finray::render
