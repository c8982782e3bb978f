// The lights and the water, piece by piece: the suns' cones, the emissive
// triangles' sampling, environment sampling, the phase function, Fresnel and
// Snell's window, the caustic pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "renderer/caustics.h"
#include "renderer/environment.h"
#include "renderer/lights.h"
#include "renderer/medium.h"
#include "renderer/world.h"

namespace finray::render {
namespace {

Vec3f uniform_sphere(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  const float z = 2 * u(rng) - 1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u(rng);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A sun of 10 degrees: prepare_lights gives its cone (unit axis, basis,
// solid angle 2 pi (1 - cos r)); sample_cone's directions lie in it, uniform
// in solid angle (their mean cosine to the axis (1 + cos r) / 2, their mean
// direction the axis); escaped_light finds the sun's radiance inside the
// disc and nothing outside it.
TEST(Lights, ASunsConeIsSampledUniformlyAndFoundByEscapingRays) {
  Lights scene_lights;
  scene_lights.suns.push_back({.direction = {1, 2, 2}, .irradiance = {3, 3, 3}, .angular_diameter_deg = 10});
  const PreparedLights lights = prepare_lights(scene_lights, std::nullopt);
  ASSERT_EQ(lights.suns.size(), 1u);
  const SunCone& sun = lights.suns[0];
  const float cos_r = std::cos(radians(5.0f));
  EXPECT_NEAR(length(sun.axis), 1, 1e-6);
  EXPECT_NEAR(dot(sun.axis, Vec3f{1, 2, 2} / 3.0f), 1, 1e-6);
  EXPECT_NEAR(dot(sun.tangent, sun.axis), 0, 1e-6);
  EXPECT_NEAR(dot(sun.bitangent, sun.axis), 0, 1e-6);
  EXPECT_NEAR(sun.cos_max, cos_r, 1e-6);
  EXPECT_NEAR(sun.solid_angle, 2 * kPi * (1 - cos_r), 1e-6);
  const int n = 256;
  double mean_cos = 0;
  Vec3d mean_dir;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3f d = sample_cone(sun, {(float(i) + 0.5f) / n, (float(j) + 0.5f) / n});
      ASSERT_NEAR(length(d), 1, 1e-5);
      ASSERT_GE(dot(d, sun.axis), sun.cos_max - 1e-6f);
      mean_cos += dot(d, sun.axis) / (n * n), mean_dir += to_double(d) / double(n * n);
    }
  EXPECT_NEAR(mean_cos, (1 + cos_r) / 2, 1e-6);
  EXPECT_NEAR(length(normalize(mean_dir) - to_double(sun.axis)), 0, 1e-5);
  const auto unweighted = [](auto) { return 1.0f; };
  const Vec3f inside = sample_cone(sun, {0.9f, 0.3f}), outside = normalize(sun.axis + sun.tangent * 0.2f);
  EXPECT_NEAR(escaped_light(lights, {}, inside, false, unweighted).lights.x, 3 / sun.solid_angle, 1e-3);
  EXPECT_EQ(escaped_light(lights, {}, outside, false, unweighted).lights.x, 0);
}

// Two emissive triangles, the second of twice the area and three times the
// radiance: sample_emitter picks each by its power (1 : 6), spreads its
// points uniformly (their mean the centroid), on the triangle's plane;
// emission_at is the material's; and emitter_pdf at a ray's hit is the
// density by area turned into solid angle, d^2 / |cos|.
TEST(Lights, EmissiveTrianglesAreSampledByPowerAndUniformlyOnEach) {
  World world(1);
  world.materials = {Material{.emission = {1, 1, 1}}, Material{.emission = {3, 3, 3}}};
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 1}, {4, 0, 1}, {2, 1, 1}};
  mesh.indices = {0, 1, 2, 3, 4, 5};
  mesh.triangle_part = {0, 1};
  mesh.parts = {{"dim", 0}, {"bright", 1}};
  world.rays.add_mesh(mesh.positions, mesh.indices, false, false);
  world.meshes.push_back({.mesh = mesh});
  world.rays.commit();
  world.emitters = make_emitters(world);
  ASSERT_EQ(world.emitters.triangles.size(), 2u);
  EXPECT_NEAR(world.emitters.probability(0), 1.0 / 7, 1e-6);
  EXPECT_NEAR(world.emitters.density(1), 6.0 / 7 / 1.0, 1e-6);  // the bright one's area is 1
  const int n = 160000;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  int on_bright = 0;
  Vec3d centroid[2];
  for (int i = 0; i < n; ++i) {
    const float pick = u(rng);
    const EmitterPoint p = sample_emitter(world, pick, {u(rng), u(rng)});
    on_bright += p.triangle == 1;
    centroid[p.triangle] += to_double(p.p);
    ASSERT_NEAR(p.normal.z, 1, 1e-6) << "the winding's normal";
    ASSERT_NEAR(p.p.z, p.triangle == 0 ? 0 : 1, 1e-6);
    ASSERT_GE(std::min(p.barycentrics.x, p.barycentrics.y), 0);
    ASSERT_LE(p.barycentrics.x + p.barycentrics.y, 1 + 1e-6f);
    ASSERT_EQ(emission_at(world, p).x, p.triangle == 0 ? 1 : 3);
  }
  EXPECT_NEAR(double(on_bright) / n, 6.0 / 7, 3e-3);
  const Vec3d mean_dim = centroid[0] / double(n - on_bright), mean_bright = centroid[1] / double(on_bright);
  EXPECT_NEAR(length(mean_dim - Vec3d{1.0 / 3, 1.0 / 3, 0}), 0, 0.01);
  EXPECT_NEAR(length(mean_bright - Vec3d{8.0 / 3, 1.0 / 3, 1}), 0, 0.01);
  // A ray from below the bright triangle, slanted, meets it at distance d.
  const Vec3f origin{2.5f, 0.25f, -1}, target{2.6f, 0.3f, 1}, dir = normalize(target - origin);
  Hit hit;
  ASSERT_TRUE(world.rays.intersect(origin, dir, 0, 10, 0, hit));
  const float cos = std::abs(dir.z);
  EXPECT_NEAR(emitter_pdf(world, hit, dir), world.emitters.density(1) * hit.t * hit.t / cos, 1e-5);
  EXPECT_NEAR(hit.t, length(target - origin), 1e-5);
}

TEST(Environment, LatLongRoundTrips) {
  for (float rot : {0.0f, 37.0f})
    for (Vec3f d :
         {Vec3f{0, 0, -1}, Vec3f{1, 0, 0}, normalize(Vec3f{0.3f, 0.8f, -0.2f}), normalize(Vec3f{-1, -2, 1})}) {
      const Vec3f back = latlong_to_direction(direction_to_latlong(d, rot), rot);
      EXPECT_LT(distance(back, d), 1e-5f);
    }
  const Vec2f centre = direction_to_latlong({0, 0, -1}, 0);  // the image centre looks along -z
  EXPECT_NEAR(centre.x, 0.5f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.5f, 1e-6f);
}

// For the sky and for a map with a small bright spot: the sampling density
// integrates to 1 over the sphere, sample() returns the density pdf() gives
// for its direction, and E[L / pdf] is the integral of the radiance.
TEST(Environment, SamplingDensityMatchesAndIsUnbiased) {
  auto map = std::make_shared<Image>(make_image(32, 16));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) map->at(x, y) = {0.1f, 0.2f, 0.3f};
  map->at(20, 4) = {500, 400, 300};
  const Sky sky;
  for (const EnvironmentLight& env :
       {EnvironmentLight(sky, std::nullopt), EnvironmentLight(sky, EnvironmentMap{map, 2, 30}),
        EnvironmentLight(sky, std::nullopt, /*under_water=*/true)}) {
    ASSERT_TRUE(env.emits());
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0, 1);
    const int n = 400000;
    double pdf_integral = 0, reference = 0, estimate = 0;
    int mismatched = 0;  // a sample on a texel edge may be looked up in its neighbour, by rounding
    // The integrals by the midpoint rule on a grid much finer than the map.
    const int gw = 1024, gh = 512;
    for (int y = 0; y < gh; ++y)
      for (int x = 0; x < gw; ++x) {
        const Vec2f uv{(float(x) + 0.5f) / gw, (float(y) + 0.5f) / gh};
        const Vec3f d = latlong_to_direction(uv, 0);
        const double dw = 2 * kPi * kPi * std::sin(kPi * uv.y) / (double(gw) * gh);
        pdf_integral += env.pdf(d) * dw;
        reference += luminance(env.radiance(d)) * dw;
      }
    for (int i = 0; i < n; ++i) {
      float pdf = 0;
      const Vec3f s = env.sample({u(rng), u(rng)}, pdf);
      ASSERT_GT(pdf, 0);
      mismatched += std::abs(env.pdf(s) - pdf) > 1e-3f * pdf;
      estimate += luminance(env.radiance(s)) / pdf / n;
    }
    EXPECT_NEAR(pdf_integral, 1.0, 0.01);
    EXPECT_NEAR(estimate, reference, 0.02 * reference);
    EXPECT_LT(mismatched, n / 1000);
  }
}

// Distribution2D inverts its CDFs exactly: each u lands in the cell whose
// cumulative weight holds it, worked out here by summing the weights in
// order (rows first, then the row's columns), with rows and columns of no
// weight, which nothing may land in, and u on the guide table's own steps.
// A soft environment (EnvironmentLight::soft) has no direction brighter
// than kSoftPeak times its mean: the procedural sky, above the water or
// through Snell's window, and an even map are; a map holding a sun is not.
TEST(Environment, SoftWithoutAConcentratedLight) {
  const Sky sky;
  EXPECT_TRUE(EnvironmentLight(sky, std::nullopt).soft());
  EXPECT_TRUE(EnvironmentLight(sky, std::nullopt, /*under_water=*/true).soft());
  auto map = std::make_shared<Image>(make_image(64, 32));
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) map->at(x, y) = Vec3f{0.2f, 0.3f, 0.4f} * (1 + float(y) / 32);
  EXPECT_TRUE(EnvironmentLight(sky, EnvironmentMap{map, 2, 0}).soft());
  map->at(40, 6) = {2000, 1800, 1500};
  EXPECT_FALSE(EnvironmentLight(sky, EnvironmentMap{map, 2, 0}).soft());
  EXPECT_FALSE(EnvironmentLight(Sky{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, std::nullopt).soft());  // no light at all
}

TEST(Environment, TableSamplingInvertsTheCumulativeWeights) {
  const int w = 7, h = 5;
  std::vector<float> weights(w * h);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) weights[y * w + x] = (y == 2 || x == 0 || x == 4 || x == 6) ? 0 : 0.1f + u(rng);
  const Distribution2D table(weights, w, h);
  auto cell_of = [&](float v, auto weight, int n) {  // the interval of the normalised running sum holding v
    double total = 0, sum = 0;
    for (int i = 0; i < n; ++i) total += weight(i);
    for (int i = 0; i < n; ++i)
      if (weight(i) > 0 && v < (sum += weight(i)) / total) return i;
    return n - 1;
  };
  std::vector<Vec2f> us;
  for (int i = 0; i < 20000; ++i) us.push_back({u(rng), u(rng)});
  for (int k = 0; k < 7 * 5; ++k) us.push_back({float(k % 7) / 7, float(k % 5) / 5});
  for (const Vec2f v : us) {
    const auto row_weight = [&](int y) {
      double s = 0;
      for (int x = 0; x < w; ++x) s += weights[y * w + x];
      return s;
    };
    const int y = cell_of(v.y, row_weight, h);
    const int x = cell_of(
        v.x, [&](int i) { return double(weights[y * w + i]); }, w);
    float pdf = 0;
    const Vec2f p = table.sample(v, pdf);
    EXPECT_EQ(int(p.y * h), y) << v.x << " " << v.y;
    EXPECT_EQ(int(p.x * w), x) << v.x << " " << v.y;
    EXPECT_GT(pdf, 0);
  }
}

TEST(Environment, SnellsWindow) {
  const Sky sky{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const EnvironmentLight below(sky, std::nullopt, true);
  const float critical = std::asin(1 / kWaterIor);  // 48.6 degrees from the zenith
  auto at = [&](float theta) { return below.radiance({std::sin(theta), std::cos(theta), 0}).x; };
  // Straight up: n^2 times what the surface lets through.
  const float f0 = std::pow((kWaterIor - 1) / (kWaterIor + 1), 2.0f);
  EXPECT_NEAR(at(0), kWaterIor * kWaterIor * (1 - f0), 1e-4f);
  EXPECT_GT(at(critical - 0.05f), 0);
  EXPECT_EQ(at(critical + 0.01f), 0);  // outside the window: total internal reflection
  EXPECT_EQ(below.radiance({0, -1, 0}).x, 0);
  // A sky that varies with elevation, through the window, as the looked-up
  // table has it: the sky refracted out and n^2 times the transmittance.
  const Sky blue{{0.3f, 0.6f, 0.9f}, {0.9f, 0.9f, 1.0f}, {0.1f, 0.1f, 0.2f}};
  const EnvironmentLight under(blue, std::nullopt, true);
  double worst = 0, worst_near_rim = 0;
  for (int k = 0; k < 20000; ++k) {
    const float theta = critical * float(k) / 20000;
    const float sin_air = kWaterIor * std::sin(theta), cos_air = std::sqrt(std::max(0.0f, 1 - sin_air * sin_air));
    const Vec3f exact =
        eval_sky(blue, {0, cos_air, 0}) * ((1 - fresnel_dielectric(cos_air, 1, kWaterIor)) * kWaterIor * kWaterIor);
    const Vec3f got = under.radiance({std::sin(theta), std::cos(theta), 0});
    const double error = std::abs(double(got.y) - double(exact.y));
    (theta < critical - 0.01f ? worst : worst_near_rim) =
        std::max(theta < critical - 0.01f ? worst : worst_near_rim, error);
  }
  const double zenith = under.radiance({0, 1, 0}).y;
  EXPECT_LT(worst, 1e-5 * zenith);
  EXPECT_LT(worst_near_rim, 1e-4 * zenith);
  std::printf("the window's table: within %.2g of the zenith's radiance, %.2g in the last half degree\n",
              worst / zenith, worst_near_rim / zenith);
  EXPECT_NEAR(fresnel_dielectric(1, 1, 1.5f), 0.04f, 1e-6f);
  EXPECT_EQ(fresnel_dielectric(0.3f, kWaterIor, 1), 1.0f);
}

TEST(Medium, HenyeyGreensteinIsNormalisedAndSampledWithMeanCosineG) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  const Vec3f dir = normalize(Vec3f{0.2f, -1, 0.4f});
  for (float g : {-0.5f, 0.0f, 0.5f, 0.9f}) {
    double integral = 0, mean_cos = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
      integral += hg_phase(g, dot(dir, uniform_sphere(rng))) * 4 * kPi / n;
      mean_cos += dot(dir, sample_hg(g, dir, {u(rng), u(rng)})) / n;
    }
    EXPECT_NEAR(integral, 1.0, g > 0.8f ? 0.03 : 0.01) << g;  // the g = 0.9 peak is hard for uniform sampling
    EXPECT_NEAR(mean_cos, g, 0.005) << g;
  }
}

TEST(Medium, ClipsRaysToItsRegionAndAttenuatesByBeerLambert) {
  Medium m;
  m.absorption = {0.5f, 1, 2};
  m.region.hi.y = 1;  // water below y = 1
  EXPECT_NEAR(length_in_medium(m, {0, 0, 0}, {0, 1, 0}, 1e30f), 1.0f, 1e-6f);
  EXPECT_NEAR(length_in_medium(m, {0, 0, 0}, normalize(Vec3f{1, 1, 0}), 1e30f), std::sqrt(2.0f), 1e-5f);
  EXPECT_NEAR(length_in_medium(m, {0, 0, 0}, {0, 1, 0}, 0.25f), 0.25f, 1e-6f);
  EXPECT_EQ(length_in_medium(m, {0, 2, 0}, {0, 1, 0}, 1e30f), 0.0f);  // above the water, going up
  EXPECT_TRUE(std::isinf(length_in_medium(m, {0, 0, 0}, {1, 0, 0}, 1e30f * 1e30f)));
  const Vec3f tr = transmittance(m, 0.7f);
  EXPECT_NEAR(tr.x, std::exp(-0.35f), 1e-6f);
  EXPECT_NEAR(tr.z, std::exp(-1.4f), 1e-6f);
}

TEST(Caustics, PatternHasMeanOneRepeatsAndFocuses) {
  Caustics c;
  c.surface_height = 2;
  const Vec3f sun = normalize(Vec3f{0.3f, 1, 0.1f});
  const CausticPattern pattern(c, sun, 0.5f);
  double sum = 0;
  float peak = 0, low = 1e9f;
  for (float v : pattern.texels()) {
    ASSERT_GE(v, 0);
    sum += v;
    peak = std::max(peak, v), low = std::min(low, v);
  }
  EXPECT_NEAR(sum / double(pattern.texels().size()), 1.0, 1e-4);
  EXPECT_GT(peak, 2.5f);  // bright focused lines
  EXPECT_LT(low, 0.5f);   // and dark cells between them
  const Vec3f p{0.37f, 2 - c.focus_depth, -1.2f};
  const float period = 2 * c.wavelength;
  EXPECT_NEAR(pattern.at(p), pattern.at(p + Vec3f{period, 0, 0}), 1e-3f);
  EXPECT_NEAR(pattern.at(p), pattern.at(p + Vec3f{0, 0, -3 * period}), 1e-3f);
  EXPECT_EQ(pattern.at({0, 2.5f, 0}), 1.0f);  // above the surface
  c.strength = 0;
  EXPECT_EQ(CausticPattern(c, sun, 0.5f).at(p), 1.0f);
  // The waves travel: a later time moves the pattern.
  EXPECT_NE(CausticPattern(Caustics{}, sun, 0.5f).at(p), CausticPattern(Caustics{}, sun, 0.9f).at(p));
}

}  // namespace
}  // namespace finray::render
