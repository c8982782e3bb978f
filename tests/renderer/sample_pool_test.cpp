// A frame's samples pooled with its neighbours': on frames made by hand,
// whose every pixel's answer is known, and on a real render whose noise
// must fall as the samples pooled grow.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "renderer/render_fixtures.h"
#include "renderer/sample_pool.h"

namespace finray::render {
namespace {

constexpr int kW = 24, kH = 16;

std::size_t at(int x, int y) { return std::size_t(y) * kW + std::size_t(x); }

// A frame of a floor (mesh 0) at 2 m seen face on: `smooth` and `sharp`
// light per pixel, each with the variance of its mean `variance`.
struct HandFrame {
  RenderedFrame frame;
  std::vector<SurfaceSeen> seen;
  FrameSamples samples() const { return {&frame, seen}; }
};

template <class Smooth>
HandFrame hand_frame(Smooth smooth, Vec3f sharp = {}, Vec3f variance = {}) {
  HandFrame f;
  const std::size_t n = std::size_t(kW) * kH;
  f.frame.image = make_image(kW, kH);
  f.frame.split = {make_image(kW, kH), make_image(kW, kH), make_image(kW, kH)};
  f.frame.layers = {std::vector<float>(n, 1.0f), make_image(kW, kH),          make_image(kW, kH),
                    std::vector<float>(n, 2.0f), std::vector<float>(n, 0.0f), {}};
  f.seen.assign(n, SurfaceSeen{.mesh = 0, .distance = 2});
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Vec3f s = smooth(x, y);
      f.frame.split.smooth.at(x, y) = s;
      f.frame.image.at(x, y) = s + sharp;
      f.frame.split.sharp_variance.at(x, y) = variance;
      f.frame.split.smooth_variance.at(x, y) = variance;
      f.frame.layers.normal.at(x, y) = {0, 0, 1};
    }
  return f;
}

HandFrame flat_frame(Vec3f smooth, Vec3f sharp = {}, Vec3f variance = {}) {
  return hand_frame([&](int, int) { return smooth; }, sharp, variance);
}

// Each pixel's point `shift` pixels away in the neighbour, at 2 m.
std::vector<PixelThen> shifted(float dx, float dy) {
  std::vector<PixelThen> points;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Vec2f now{float(x) + 0.5f, float(y) + 0.5f};
      points.push_back({now, {now.x + dx, now.y + dy}, 2.0f});
    }
  return points;
}

// Two frames of two samples each, 1 and 3 then 2 and 6: pooled, the four
// samples' mean 3 and its variance (14/3) / 4 (an agreement wide enough to
// take them). The sharp light stays the frame's own.
TEST(SamplePool, ThePoolOfTwoFramesIsThePoolOfTheirSamples) {
  const HandFrame a = flat_frame({2, 2, 2}, {2, 2, 2}, {1, 1, 1}), b = flat_frame({4, 4, 4}, {4, 4, 4}, {4, 4, 4});
  const std::vector<PixelThen> still = shifted(0, 0);
  const NeighbourSamples around[] = {{b.samples(), still}};
  PoolStats stats;
  const RenderedFrame p = pool_samples(a.samples(), around, 2, {.light_share = 1.0f}, &stats);
  EXPECT_DOUBLE_EQ(stats.taken, 1.0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      EXPECT_NEAR(p.split.smooth.at(x, y).x, 3, 1e-6);
      EXPECT_NEAR(p.image.at(x, y).y, 5, 1e-6);
      EXPECT_NEAR(p.split.smooth_variance.at(x, y).z, 14.0 / 12, 1e-5);
      EXPECT_FLOAT_EQ(p.split.sharp_variance.at(x, y).x, 1);
    }
  EXPECT_EQ(p.layers.depth, a.frame.layers.depth);  // the frame's own features
}

// The neighbour's content moved 3 pixels right (a ramp): each pixel takes
// the neighbour's pixel its point moved to, so the ramp pools to itself.
TEST(SamplePool, EachPixelTakesThePixelItsPointMovedTo) {
  const auto ramp = [](float offset) {
    return [offset](int x, int) { return Vec3f{1, 1, 1} * (0.5f + 0.01f * (float(x) - offset)); };
  };
  const HandFrame now = hand_frame(ramp(0)), then = hand_frame(ramp(3));
  const std::vector<PixelThen> moved = shifted(3, 0);
  const NeighbourSamples around[] = {{then.samples(), moved}};
  PoolStats stats;
  const RenderedFrame p = pool_samples(now.samples(), around, 2, {}, &stats);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) EXPECT_NEAR(p.image.at(x, y).x, now.frame.image.at(x, y).x, 1e-6) << x << "," << y;
  // The three columns whose points left the picture took nothing.
  EXPECT_NEAR(stats.taken, double(kW - 3) / kW, 1e-9);
}

// Where the neighbour's pixel saw another mesh, another instance, the same
// mesh nearer (a fin over the body), another coverage (of 64 samples: more
// than their noise) or a turned surface, the frame keeps its own samples there.
TEST(SamplePool, ANeighbourThatSawAnotherSurfaceGivesNothing) {
  const HandFrame now = flat_frame({1, 1, 1});
  HandFrame then = flat_frame({1.01f, 1.01f, 1.01f});
  then.seen[at(1, 1)].mesh = 7;
  then.seen[at(2, 1)].instance = 3;
  then.seen[at(3, 1)].distance = 1.8f;
  then.frame.layers.alpha[at(4, 1)] = 0.5f;
  then.frame.layers.normal.at(5, 1) = {0, 0.9f, 0.43589f};  // turned 64 degrees
  const std::vector<PixelThen> still = shifted(0, 0);
  const NeighbourSamples around[] = {{then.samples(), still}};
  const RenderedFrame p = pool_samples(now.samples(), around, 64);
  for (int x = 1; x <= 5; ++x) EXPECT_FLOAT_EQ(p.image.at(x, 1).x, 1.0f) << x;
  EXPECT_FLOAT_EQ(p.image.at(6, 1).x, 1.005f);
  EXPECT_FLOAT_EQ(p.image.at(3, 3).x, 1.005f);
}

// Light that changed (a fish's shadow moved): where the neighbour's light
// is brighter than the noise of both allows, the frame keeps its own.
TEST(SamplePool, LightThatChangedIsNotTaken) {
  const HandFrame now = flat_frame({1, 1, 1}, {0.5f, 0.5f, 0.5f}, {0.001f, 0.001f, 0.001f});
  const HandFrame then = hand_frame(
      [](int x, int y) {
        return x >= 8 && x < 13 && y >= 5 && y < 10 ? Vec3f{2, 2, 2} : Vec3f{1, 1, 1};
      },
      {0.5f, 0.5f, 0.5f}, {0.001f, 0.001f, 0.001f});
  const std::vector<PixelThen> still = shifted(0, 0);
  const NeighbourSamples around[] = {{then.samples(), still}};
  const RenderedFrame p = pool_samples(now.samples(), around, 2);
  EXPECT_FLOAT_EQ(p.split.smooth.at(10, 7).x, 1.0f);  // inside the bright patch: the frame's own
  EXPECT_FLOAT_EQ(p.split.smooth.at(2, 2).x, 1.0f);   // away from it: pooled (with the same light)
  // Four samples of the same mean: the two frames' spread, 2 x (2 - 1) x 0.002,
  // over the four less one, and over four.
  EXPECT_NEAR(p.split.smooth_variance.at(2, 2).x, 0.004 / 3 / 4, 1e-7);
  EXPECT_NEAR(p.split.smooth_variance.at(10, 7).x, 0.001, 1e-6);  // its own two
  EXPECT_FLOAT_EQ(p.image.at(10, 7).x, 1.5f);
}

// One sample a pixel: where the pool took nothing the pixel has no spread
// of its own, and takes its neighbours' one-sample variance; its sharp
// light, its own, takes its spread from the pool's samples.
TEST(SamplePool, APixelLeftWithOneSampleTakesItsNeighboursSpread) {
  const HandFrame now = flat_frame({1, 1, 1}, {0.5f, 0.5f, 0.5f});
  HandFrame then = flat_frame({1.01f, 1.01f, 1.01f}, {0.51f, 0.51f, 0.51f});
  then.seen[at(10, 8)].mesh = 7;
  const std::vector<PixelThen> still = shifted(0, 0);
  const NeighbourSamples around[] = {{then.samples(), still}};
  const RenderedFrame p = pool_samples(now.samples(), around, 1);
  // Two samples, 1 and 1.01: a sample variance of 0.00005, 0.000025 for their mean.
  EXPECT_NEAR(p.split.smooth_variance.at(2, 2).x, 0.000025, 1e-7);
  EXPECT_NEAR(p.split.smooth_variance.at(10, 8).x, 0.00005, 1e-7);
  // The sharp light's one sample, 0.5, stays; its variance that of one sample of spread 0.00005.
  EXPECT_FLOAT_EQ(p.image.at(2, 2).x - p.split.smooth.at(2, 2).x, 0.5f);
  EXPECT_NEAR(p.split.sharp_variance.at(2, 2).x, 0.00005, 1e-7);
  EXPECT_EQ(p.split.sharp_variance.at(10, 8).x, 0);  // nothing pooled there: its own, none
}

TEST(SamplePool, RejectsFramesItCannotPool) {
  const HandFrame now = flat_frame({1, 1, 1});
  HandFrame bare = now;
  bare.frame.layers = {};
  const std::vector<PixelThen> still = shifted(0, 0), few(10);
  EXPECT_THROW(pool_samples(bare.samples(), {}, 2), std::invalid_argument);
  const NeighbourSamples wrong[] = {{now.samples(), few}};
  EXPECT_THROW(pool_samples(now.samples(), wrong, 2), std::invalid_argument);
}

// A real render: a still, lit sphere on a floor. Frame 2 pooled with frames
// 0, 1, 3 and 4 (each its own samples) has about a fifth of its own squared
// error against a reference, and the same whatever the thread count.
TEST(SamplePool, FiveFramesOfAStillSceneHaveAFifthOfTheSquaredError) {
  using testing::make_floor;
  using testing::make_sphere;
  Renderer r;
  r.set_materials({Material{}});
  r.add_mesh(make_floor(0, 3), false);
  r.add_mesh(make_sphere({0, 0.5f, 0}, 0.5f, 32), false);
  r.commit();
  const Camera camera{.position = {0, 2, 3}, .look_at = {0, 0.3f, 0}, .fov_deg = 40};
  Lights lights;
  lights.suns.push_back({.direction = normalize(Vec3f{0.4f, 1, 0.3f}), .irradiance = {2, 2, 2}});
  const RenderSettings s{.width = 48, .height = 32, .spp = 2, .max_depth = 3};
  const FrameExtras extras{.layers = true, .split = true};
  std::vector<RenderedFrame> frames;
  for (std::uint32_t f = 0; f < 5; ++f) frames.push_back(r.render(camera, lights, s, f, extras));
  const std::vector<SurfaceSeen> seen = r.surfaces_seen(camera, s);
  const std::vector<PixelThen> still = r.follow(seen, camera, {.camera = camera}, s);
  std::vector<NeighbourSamples> around;
  for (std::size_t f : {0u, 1u, 3u, 4u}) around.push_back({{&frames[f], seen}, still});
  PoolStats stats;
  const RenderedFrame pooled = pool_samples({&frames[2], seen}, around, s.spp, {}, &stats);
  EXPECT_GT(stats.taken, 0.9);

  RenderSettings fine = s;
  fine.spp = 512;
  const Image reference = r.render(camera, lights, fine, 99).image;
  auto squared_error = [&](const Image& a) {
    double sum = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      const Vec3f d = a.pixels[i] - reference.pixels[i];
      sum += double(dot(d, d));
    }
    return sum;
  };
  const double ratio = squared_error(pooled.image) / squared_error(frames[2].image);
  EXPECT_LT(ratio, 0.32);
  EXPECT_GT(ratio, 0.12);

  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const RenderedFrame alone = pool_samples({&frames[2], seen}, around, s.spp);
  EXPECT_EQ(alone.image.pixels, pooled.image.pixels);
  EXPECT_EQ(alone.split.smooth_variance.pixels, pooled.split.smooth_variance.pixels);
}

}  // namespace
}  // namespace finray::render
