// The denoiser on images whose truth is known: noise of a known variance
// added to flat and edged images.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>

#include "renderer/denoise.h"

namespace finray::render {
namespace {

// Gaussian noise of standard deviation sigma from a fixed hash: the same
// every run, different at every pixel and channel.
float noise(std::uint32_t i, float sigma) {
  auto unit = [](std::uint32_t x) {
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return (float(x >> 8) + 0.5f) / 16777216.0f;
  };
  const float u1 = unit(2 * i + 1), u2 = unit(2 * i + 2);
  return sigma * std::sqrt(-2 * std::log(u1)) * std::cos(6.2831853f * u2);
}

struct Noisy {
  Image truth, beauty, variance;
  Layers layers;
};

// A w x h image: left of `edge` colour a on a surface (alpha 1, albedo a),
// right of it colour b on open water (alpha 0, no features); noise of
// standard deviation sigma, with its variance reported truthfully.
Noisy make_noisy(int w, int h, int edge, Vec3f a, Vec3f b, float sigma) {
  Noisy n{make_image(w, h), make_image(w, h), make_image(w, h), {}};
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  n.layers = {std::vector<float>(pixels),
              make_image(w, h),
              make_image(w, h),
              std::vector<float>(pixels),
              std::vector<float>(pixels, -1.0f),
              {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const bool surface = x < edge;
      n.truth.at(x, y) = surface ? a : b;
      for (int c = 0; c < 3; ++c) n.beauty.at(x, y)[c] = n.truth.at(x, y)[c] + noise(std::uint32_t(3 * i) + c, sigma);
      n.variance.at(x, y) = Vec3f{1, 1, 1} * (sigma * sigma);
      if (surface) {
        n.layers.alpha[i] = 1;
        n.layers.albedo.at(x, y) = a;
        n.layers.normal.at(x, y) = {0, 0, 1};
        n.layers.depth[i] = 2;
      }
    }
  return n;
}

double rmse(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      sum += double(a.pixels[i][c] - b.pixels[i][c]) * double(a.pixels[i][c] - b.pixels[i][c]);
  return std::sqrt(sum / double(3 * a.pixels.size()));
}

TEST(Denoise, FlatNoiseFallsSeveralFold) {
  const Noisy n = make_noisy(64, 48, 0, {}, {0.2f, 0.4f, 0.5f}, 0.05f);
  const Image out = denoise(n.beauty, n.variance, n.layers);
  const double before = rmse(n.beauty, n.truth), after = rmse(out, n.truth);
  EXPECT_NEAR(before, 0.05, 0.005);
  EXPECT_LT(after, before / 4) << before << " -> " << after;
}

// Where the features say the surface ends, nothing of the water crosses:
// next to the edge both sides keep their own colour, though the noise is as
// large as the step between them.
TEST(Denoise, KeepsAFeatureEdgeSharp) {
  // The columns beside the edge, averaged over 256 rows: the mean of the
  // noisy column is within 0.006 (one standard error) of the truth, and a
  // denoiser that let the other side's pixels in by half would be 0.05 off.
  const int h = 256;
  const Vec3f fish{0.30f, 0.30f, 0.30f}, water{0.40f, 0.45f, 0.50f};
  const Noisy n = make_noisy(64, h, 32, fish, water, 0.1f);
  const Image out = denoise(n.beauty, n.variance, n.layers);
  for (int x : {31, 32}) {
    Vec3f mean;
    for (int y = 0; y < h; ++y) mean += out.at(x, y) / float(h);
    const Vec3f expect = x < 32 ? fish : water;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], expect[c], 0.02f) << "column " << x << " channel " << c;
  }
  EXPECT_LT(rmse(out, n.truth), rmse(n.beauty, n.truth) / 3);
}

// A noise-free image (zero variance) is left as it is, step and all.
TEST(Denoise, LeavesANoiseFreeImageAlone) {
  const Noisy n = make_noisy(40, 30, 0, {}, {}, 0);
  Noisy stepped = n;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      stepped.beauty.at(x, y) = Vec3f{1, 1, 1} * (x < 20 ? 0.2f : 0.3f) + Vec3f{0, 0, float(y) * 0.01f};
  const Image out = denoise(stepped.beauty, stepped.variance, stepped.layers);
  EXPECT_LT(rmse(out, stepped.beauty), 1e-6);
}

TEST(Denoise, IsTheSameWhateverTheThreadCount) {
  const Noisy n = make_noisy(70, 45, 30, {0.2f, 0.1f, 0.1f}, {0.1f, 0.3f, 0.4f}, 0.05f);
  const Image all = denoise(n.beauty, n.variance, n.layers);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Image single = denoise(n.beauty, n.variance, n.layers);
  EXPECT_EQ(rmse(all, single), 0.0);
}

TEST(Denoise, RejectsMismatchedInputs) {
  const Noisy n = make_noisy(8, 8, 4, {}, {}, 0.1f);
  EXPECT_THROW(denoise(n.beauty, make_image(4, 4), n.layers), std::invalid_argument);
  EXPECT_THROW(denoise(n.beauty, n.variance, n.layers, {.strength = 0}), std::invalid_argument);
}

// The light split (FrameExtras::split): a frame whose direct light is sharp
// and nearly noise-free (the shafts' stripes, 8 pixels wide) and whose
// indirect light is smooth but noisy (a gradient under noise four times the
// stripes' step), on open water left of `edge` and a surface right of it,
// where the indirect light is brighter.
struct SplitNoisy {
  Noisy n;
  LightSplit split;
  Image direct_truth, indirect_truth;
};

SplitNoisy make_split_noisy(int w, int h, int edge) {
  SplitNoisy s{make_noisy(w, h, 0, {}, {}, 0),
               {make_image(w, h), make_image(w, h), make_image(w, h)},
               make_image(w, h),
               make_image(w, h)};
  const float direct_sigma = 0.005f, indirect_sigma = 0.2f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const bool surface = x >= edge;
      const Vec3f direct = Vec3f{0.02f, 0.05f, 0.05f} * ((x / 8) % 2 == 0 ? 1.0f : 2.0f);
      const Vec3f indirect = Vec3f{0.02f, 0.1f, 0.09f} * (1 + float(y) / float(h)) * (surface ? 2.0f : 1.0f);
      s.direct_truth.at(x, y) = direct, s.indirect_truth.at(x, y) = indirect;
      s.n.truth.at(x, y) = direct + indirect;
      for (int c = 0; c < 3; ++c) {
        const float d = direct[c] + noise(std::uint32_t(6 * i) + c, direct_sigma);
        const float ind = indirect[c] + noise(std::uint32_t(6 * i + 3) + c, indirect_sigma * indirect[c] / 0.1f);
        s.split.smooth.at(x, y)[c] = ind;
        s.n.beauty.at(x, y)[c] = d + ind;
        s.split.sharp_variance.at(x, y)[c] = direct_sigma * direct_sigma;
        s.split.smooth_variance.at(x, y)[c] = std::pow(indirect_sigma * indirect[c] / 0.1f, 2.0f);
        s.n.variance.at(x, y)[c] = s.split.sharp_variance.at(x, y)[c] + s.split.smooth_variance.at(x, y)[c];
      }
      if (surface) {
        s.n.layers.alpha[i] = 1;
        s.n.layers.albedo.at(x, y) = {0.5f, 0.5f, 0.5f};
        s.n.layers.normal.at(x, y) = {0, 0, 1};
        s.n.layers.depth[i] = 2;
      }
    }
  return s;
}

// Each part gets the filter it needs: the noisy smooth light is averaged far
// more widely than non-local means alone dares on the whole frame, and the
// direct light's stripes are not blurred by it.
TEST(DenoiseSplit, AveragesTheIndirectLightWidelyAndKeepsTheDirectSharp) {
  const SplitNoisy s = make_split_noisy(96, 64, 96);
  const Image split = denoise(s.n.beauty, s.n.layers, s.split);
  const Image whole = denoise(s.n.beauty, s.n.variance, s.n.layers);
  const double before = rmse(s.n.beauty, s.n.truth), after = rmse(split, s.n.truth);
  EXPECT_LT(after, before / 8) << before << " -> " << after;
  EXPECT_LT(after, rmse(whole, s.n.truth) / 2);
  // The stripes' step (0.05 in green) survives: the mean of a bright column
  // less that of its dark neighbour, over the rows.
  double step = 0;
  for (int y = 0; y < 64; ++y) step += double(split.at(12, y).y - split.at(4, y).y) / 64;
  EXPECT_NEAR(step, 0.05, 0.01);
}

// The indirect light's filter reaches far but not across a feature edge: the
// surface's brighter indirect light does not leak onto the water beside it.
TEST(DenoiseSplit, KeepsTheIndirectLightOnItsSideOfAFeatureEdge) {
  const int h = 128;
  const SplitNoisy s = make_split_noisy(64, h, 32);
  const Image out = denoise(s.n.beauty, s.n.layers, s.split);
  for (int x : {31, 32}) {
    double got = 0, want = 0;
    for (int y = 0; y < h; ++y) got += double(out.at(x, y).y) / h, want += double(s.n.truth.at(x, y).y) / h;
    EXPECT_NEAR(got, want, 0.1 * want) << "column " << x;
  }
}

// The indirect light a curved body reflects follows its normal and albedo;
// the filter fits a model linear in them (and in the pixel's position), so
// such light comes through unblurred where a weighted mean of neighbours
// would flatten it: here a sphere-like body whose normal turns across the
// frame, its albedo striped, lit more from above, over a gradient, and
// brighter where the caustic pattern of the sun's share is (as on a floor
// under water).
TEST(DenoiseSplit, KeepsIndirectLightThatIsLinearInTheFeatures) {
  const int w = 80, h = 60;
  SplitNoisy s = make_split_noisy(w, h, 0);
  s.n.layers.sun.resize(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const float nx = (float(x) - 40) / 50, ny = (30 - float(y)) / 40;
      const Vec3f normal = normalize(Vec3f{nx, ny, 1});
      const float albedo = (x / 5) % 2 == 0 ? 0.3f : 0.6f;
      // A caustic pattern, finer than any window.
      const float sun = 1 + 0.6f * std::sin(0.9f * float(x)) * std::sin(1.3f * float(y));
      s.n.layers.normal.at(x, y) = normal, s.n.layers.albedo.at(x, y) = {albedo, albedo, albedo};
      s.n.layers.depth[i] = 2 + 0.01f * float(x), s.n.layers.sun[i] = sun;
      const Vec3f light =
          Vec3f{0.02f, 0.1f, 0.09f} * (1 + 0.8f * normal.y + 0.5f * albedo + 0.4f * sun + 0.002f * float(y));
      s.split.smooth.at(x, y) = light, s.split.smooth_variance.at(x, y) = {};
      s.n.beauty.at(x, y) = s.direct_truth.at(x, y) + light;
      s.split.sharp_variance.at(x, y) = {};
      s.n.truth.at(x, y) = s.n.beauty.at(x, y);
    }
  for (int radius : {0, 4, 16}) {
    const Image out = denoise(s.n.beauty, s.n.layers, s.split, {.smooth_radius = radius});
    EXPECT_LT(rmse(out, s.n.truth), 1e-4) << "radius " << radius;
  }
}

// Under water, where the camera rays meet no surface, the direct light (the
// water's single scattering) is smooth and, at few samples, noisier than
// the non-local means' window can average: with open_water it is fitted by
// planes over windows as wide as its noise asks, and a bright surface beside
// it stays out of the fit (each pixel counts by its share of open water).
TEST(DenoiseSplit, FitsTheOpenWatersDirectLightByPlanes) {
  const int w = 96, h = 64, edge = 24;  // x < edge: a surface; beyond it, open water
  SplitNoisy s = make_split_noisy(w, h, w);
  const float sigma = 0.02f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      const bool surface = x < edge;
      const Vec3f direct = surface ? Vec3f{0.5f, 0.5f, 0.5f} : Vec3f{0.02f, 0.05f, 0.05f} * (1 + float(x) / float(w));
      s.direct_truth.at(x, y) = direct, s.n.truth.at(x, y) = direct;
      for (int c = 0; c < 3; ++c) s.n.beauty.at(x, y)[c] = direct[c] + noise(std::uint32_t(5 * i) + c, sigma);
      s.split.sharp_variance.at(x, y) = Vec3f{1, 1, 1} * (sigma * sigma);
      s.split.smooth.at(x, y) = {}, s.split.smooth_variance.at(x, y) = {};
      s.n.layers.alpha[i] = surface ? 1.0f : 0.0f;
      s.n.layers.albedo.at(x, y) = surface ? Vec3f{0.5f, 0.5f, 0.5f} : Vec3f{};
      s.n.layers.normal.at(x, y) = surface ? Vec3f{0, 0, 1} : Vec3f{};
      s.n.layers.depth[i] = surface ? 2.0f : 0.0f;
    }
  auto water_error = [&](const Image& out, int x0, int x1, bool signed_mean) {
    double sum = 0;
    int count = 0;
    for (int y = 0; y < h; ++y)
      for (int x = x0; x < x1; ++x, ++count) {
        const double d = double(out.at(x, y).y) - double(s.n.truth.at(x, y).y);
        sum += signed_mean ? d : d * d;
      }
    return signed_mean ? sum / count : std::sqrt(sum / count);
  };
  const Image plain = denoise(s.n.beauty, s.n.layers, s.split);
  const Image fitted = denoise(s.n.beauty, s.n.layers, s.split, {.open_water = true});
  EXPECT_LT(water_error(fitted, edge, w, false), 0.5 * water_error(plain, edge, w, false));
  EXPECT_LT(std::abs(water_error(fitted, edge, edge + 4, true)), 0.002);  // no light of the surface beside it
  EXPECT_LT(water_error(fitted, 0, edge, false), 1.2 * water_error(plain, 0, edge, false));  // the surface as before
}

// Pixel (x, y) of s with the smooth light `light`, under Gaussian noise of
// standard deviation sigma (known to the denoiser), and a noise-free sharp light.
void set_smooth_light(SplitNoisy& s, int x, int y, Vec3f light, float sigma) {
  const auto i = std::uint32_t(y * s.n.beauty.width + x);
  const Vec3f noisy = light + Vec3f{noise(9 * i, sigma), noise(9 * i + 1, sigma), noise(9 * i + 2, sigma)};
  s.indirect_truth.at(x, y) = light;
  s.n.truth.at(x, y) = s.direct_truth.at(x, y) + light;
  s.n.beauty.at(x, y) = s.direct_truth.at(x, y) + noisy;
  s.split.smooth.at(x, y) = noisy, s.split.smooth_variance.at(x, y) = Vec3f{1, 1, 1} * (sigma * sigma);
  s.split.sharp_variance.at(x, y) = {};
}

// The windows' size follows the noise (Stein's unbiased risk estimate): a
// narrow bump of indirect light that no feature explains stays when the
// light is nearly noise-free, and is averaged away only when wide windows
// pay for themselves in noise.
TEST(DenoiseSplit, ChoosesItsWindowsByTheNoise) {
  const int w = 96, h = 64;
  auto bumped = [&](float sigma) {
    SplitNoisy s = make_split_noisy(w, h, 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float r2 = float((x - 48) * (x - 48) + (y - 32) * (y - 32));
        set_smooth_light(s, x, y, Vec3f{0.02f, 0.1f, 0.09f} * (1 + 2 * std::exp(-r2 / 18)), sigma);
      }
    return s;
  };
  const SplitNoisy clean = bumped(0.002f), noisy = bumped(0.1f);
  const double clean_auto = rmse(denoise(clean.n.beauty, clean.n.layers, clean.split), clean.n.truth);
  const double clean_wide =
      rmse(denoise(clean.n.beauty, clean.n.layers, clean.split, {.smooth_radius = 16}), clean.n.truth);
  EXPECT_LT(clean_auto, clean_wide / 4) << clean_auto << " against " << clean_wide;
  EXPECT_LT(clean_auto, 0.002);
  const double noisy_auto = rmse(denoise(noisy.n.beauty, noisy.n.layers, noisy.split), noisy.n.truth);
  const double noisy_narrow =
      rmse(denoise(noisy.n.beauty, noisy.n.layers, noisy.split, {.smooth_radius = 2}), noisy.n.truth);
  EXPECT_LT(noisy_auto, noisy_narrow / 1.5) << noisy_auto << " against " << noisy_narrow;
}

// The windows' size is chosen tile by tile: bumps of light on the left,
// nearly noise-free, want narrow windows; a flat, noisy right half wants wide
// ones. The frame filtered so is nearer the truth than at any one radius
// (0.0068 against 0.0087 at the best, 5 pixels).
TEST(DenoiseSplit, ChoosesItsWindowsTileByTile) {
  const int w = 256, h = 128;
  SplitNoisy s = make_split_noisy(w, h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool left = x < w / 2;
      const float dx = float(x % 32 - 16), dy = float(y % 32 - 16);
      const Vec3f light = Vec3f{0.02f, 0.1f, 0.09f} * (left ? 1 + 2 * std::exp(-(dx * dx + dy * dy) / 50) : 1.0f);
      set_smooth_light(s, x, y, light, left ? 0.004f : 0.1f);
    }
  const double tiled = rmse(denoise(s.n.beauty, s.n.layers, s.split), s.n.truth);
  for (int radius : {2, 5, 8, 11, 16, 22}) {
    const double one = rmse(denoise(s.n.beauty, s.n.layers, s.split, {.smooth_radius = radius}), s.n.truth);
    EXPECT_LT(tiled, 0.85 * one) << tiled << " against " << one << " at radius " << radius;
  }
}

TEST(DenoiseSplit, IsTheSameWhateverTheThreadCount) {
  const SplitNoisy s = make_split_noisy(70, 45, 30);
  const Image all = denoise(s.n.beauty, s.n.layers, s.split);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(rmse(all, denoise(s.n.beauty, s.n.layers, s.split)), 0.0);
}

TEST(DenoiseSplit, RejectsANegativeIndirectRadiusOrRegularisation) {
  const SplitNoisy s = make_split_noisy(8, 8, 4);
  EXPECT_THROW(denoise(s.n.beauty, s.n.layers, s.split, {.smooth_radius = -1}), std::invalid_argument);
  EXPECT_THROW(denoise(s.n.beauty, s.n.layers, s.split, {.smooth_eps = -1e-3f}), std::invalid_argument);
}

TEST(DenoiseSplit, RejectsASplitOfAnotherSize) {
  SplitNoisy s = make_split_noisy(8, 8, 4);
  s.split.smooth = make_image(4, 4);
  EXPECT_THROW(denoise(s.n.beauty, s.n.layers, s.split), std::invalid_argument);
}

}  // namespace
}  // namespace finray::render
