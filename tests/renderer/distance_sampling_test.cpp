// Distances drawn along a segment: each density integrates to one over its
// segment, its samples are its inverse CDF (the share of the density before
// a sample is the uniform number that drew it), and the channel mixture is
// the mean of its channels' densities, each channel drawn by its share.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "renderer/distance_sampling.h"

namespace finray::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The integral of f over [a, b] by Simpson's rule on n intervals.
template <class F>
double integral(F f, double a, double b, int n = 20000) {
  const double step = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * step);
  return sum * step / 3;
}

struct Case {
  float t0, length, rate;
};
// Falling (water), rising (sampled from the far end), nearly flat (uniform),
// steep, and an endless segment.
const Case kCases[] = {{0.5f, 3, 0.8f}, {1, 2, -1.5f}, {0, 4, 1e-6f}, {2, 1, 25}, {0, kInf, 0.6f}};

TEST(DistanceSampling, ATruncatedExponentialIntegratesToOneOverItsSegment) {
  for (const Case& c : kCases) {
    const TruncatedExponential d(c.t0, c.length, c.rate);
    ASSERT_TRUE(d.valid());
    const double end = std::isfinite(c.length) ? c.t0 + c.length : c.t0 + 40 / c.rate;  // the tail past it is e^-40
    EXPECT_NEAR(integral([&](double t) { return d.pdf(float(t)); }, c.t0, end), 1.0, 1e-4) << c.rate;
  }
}

TEST(DistanceSampling, ASampleIsTheInverseOfItsCumulativeDensity) {
  for (const Case& c : kCases) {
    const TruncatedExponential d(c.t0, c.length, c.rate);
    for (const float u : {0.01f, 0.2f, 0.5f, 0.77f, 0.99f}) {
      const float t = d.sample(u);
      EXPECT_GE(t, c.t0);
      if (std::isfinite(c.length)) {
        EXPECT_LE(t, c.t0 + c.length * (1 + 1e-6f));
      }
      // A rising density is drawn from its far end: the share after t is u.
      const double before = integral([&](double s) { return d.pdf(float(s)); }, c.t0, t);
      EXPECT_NEAR(c.rate < 0 ? 1 - before : before, u, 2e-4) << "rate " << c.rate << ", u " << u;
    }
  }
}

TEST(DistanceSampling, NoDensityWhereTheSegmentHasNone) {
  EXPECT_FALSE(TruncatedExponential(0, kInf, 0).valid());   // endless and flat
  EXPECT_FALSE(TruncatedExponential(0, kInf, -1).valid());  // endless and rising
  EXPECT_FALSE(TruncatedExponential(1, 0, 0.5f).valid());   // no length
  EXPECT_TRUE(TruncatedExponential(0, 2, 0).valid());       // a finite flat one is uniform
  EXPECT_FLOAT_EQ(TruncatedExponential(0, 2, 0).pdf(1.3f), 0.5f);
}

TEST(DistanceSampling, TheChannelMixtureIsTheMeanOfItsChannelsAndDrawsEachByItsShare) {
  const Vec3f rates{0.2f, 0.9f, 3.0f};
  const ChannelMixture m(0.5f, 4.5f, rates);
  ASSERT_EQ(m.count(), 3);
  for (const float t : {0.6f, 1.5f, 3.9f}) {
    float mean = 0;
    for (int c = 0; c < 3; ++c) mean += TruncatedExponential(0.5f, 4, rates[c]).pdf(t) / 3;
    EXPECT_FLOAT_EQ(m.pdf(t), mean);
  }
  EXPECT_NEAR(integral([&](double t) { return m.pdf(float(t)); }, 0.5, 4.5), 1.0, 1e-4);
  // u_channel in [c/3, (c+1)/3) draws from channel c.
  for (int c = 0; c < 3; ++c) EXPECT_EQ(m.sample((float(c) + 0.5f) / 3, 0.4f), m.part(c).sample(0.4f));
  EXPECT_EQ(m.sample(1.0f, 0.4f), m.part(2).sample(0.4f));  // the end of the range stays in the last
  // Samples spread as the density: a histogram of 60,000 against it.
  constexpr int kBins = 8, kSamples = 60000;
  std::vector<int> bins(kBins);
  for (int i = 0; i < kSamples; ++i) {
    const float u1 = (float(i % 300) + 0.5f) / 300, u2 = (float(i / 300) + 0.5f) / 200;
    bins[std::size_t(std::min(kBins - 1, int((m.sample(u1, u2) - 0.5f) / 4 * kBins)))]++;
  }
  for (int b = 0; b < kBins; ++b) {
    const double lo = 0.5 + 4.0 * b / kBins,
                 expected = integral([&](double t) { return m.pdf(float(t)); }, lo, lo + 0.5);
    EXPECT_NEAR(double(bins[std::size_t(b)]) / kSamples, expected, 0.01) << "bin " << b;
  }
}

TEST(DistanceSampling, AChannelWithNoDensityIsLeftOut) {
  const ChannelMixture endless(0, kInf, {0.5f, 0, 2});  // green neither absorbed nor scattered
  EXPECT_EQ(endless.count(), 2);
  EXPECT_FLOAT_EQ(endless.pdf(1),
                  (TruncatedExponential(0, kInf, 0.5f).pdf(1) + TruncatedExponential(0, kInf, 2).pdf(1)) / 2);
  EXPECT_EQ(ChannelMixture(0, kInf, {0, 0, 0}).count(), 0);
  EXPECT_EQ(ChannelMixture(0, kInf, {0, 0, 0}).pdf(1), 0);
}

}  // namespace
}  // namespace finray::render
