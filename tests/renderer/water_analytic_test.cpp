// Renders under water whose exact answer is known (pbrt's integrator-test
// practice): absorption, the water as a furnace, single scattering of the
// sun and the sky, the smooth light's split, the sun layer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using namespace testing;  // render_fixtures.h

// Beer-Lambert: looking through a slab of absorbing water of thickness d at a
// uniform sky of radiance 1, each channel sees exp(-sigma_a d).
TEST(Analytic, BeerLambertThroughAnAbsorbingSlab) {
  Renderer r;
  r.set_materials({lambert(0.5f)});
  r.add_mesh(make_sphere({0, 50, 0}, 0.1f, 8), false);  // far out of view: the scene needs a mesh
  Medium water;
  water.absorption = {0.5f, 1, 2};
  const float d = 0.7f;
  const float inf = std::numeric_limits<float>::infinity();
  water.region = {{-inf, -inf, -0.5f * d}, {inf, inf, 0.5f * d}};
  r.set_medium(water);
  r.commit();
  const Camera cam{.position = {0, 0, 2}, .look_at = {0, 0, 0}, .projection = Projection::orthographic};
  Lights lights = uniform_sky(1);
  const Image img = r.render(cam, lights, {.width = 8, .height = 8, .spp = 4}, 0).image;
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(mean_of(img, c), std::exp(-water.absorption[c] * d), 0.01 * std::exp(-water.absorption[c] * d));
}

// A furnace in water: a column of water that scatters and absorbs nothing,
// holding a white Lambertian ball, under a uniform sky of radiance 1 is 1
// everywhere, whatever the scattering, so every order of it is weighed here:
// the camera's split segment, the later segments (both vertices lit, the
// path going on from one) and surfaces in the water. Each channel scatters
// at its own rate, and the camera looks from outside the column through it.
// With `max_depth` 64 the light of deeper paths is negligible (their chance
// falls by the survival of each scattering).
TEST(Analytic, WaterThatAbsorbsNothingIsAFurnaceAtEveryOrder) {
  Renderer r;
  r.set_materials({lambert(1.0f)});
  r.add_mesh(make_sphere({0, 0, 0}, 0.3f, 32), false);
  Medium water;
  water.scattering = {0.5f, 1.0f, 2.0f};
  water.anisotropy = 0.7f;
  water.region = {{-1, -1, -1}, {1, std::numeric_limits<float>::infinity(), 1}};  // no surface: the sky plain
  r.set_medium(water);
  r.commit();
  for (LightSampling mode : {LightSampling::mis, LightSampling::lights_only, LightSampling::bsdf_only}) {
    const RenderSettings s{.width = 16, .height = 16, .spp = 1024, .max_depth = 64, .light_sampling = mode};
    const Image img = r.render({.position = {0, 0, 2.5f}, .fov_deg = 50}, uniform_sky(1), s, 0).image;
    // Sampling the sky alone is noisy in thick water (a direction drawn
    // over the whole sphere, weighted by the phase function): seeds of
    // 1024 spp spread over 1 %.
    const double tolerance = mode == LightSampling::lights_only ? 0.03 : 0.005;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mean_of(img, c), 1.0, tolerance) << "mode " << int(mode) << ", channel " << c;
  }
}

// A Lambertian floor at depth h under the water surface, lit by a zenith sun
// and seen from straight above inside the water: the light goes down h and
// back up the camera's height: L = albedo / pi * E * exp(-sigma (h + h_cam)).
TEST(Analytic, SunlightIsAttenuatedByTheWaterAboveAPoint) {
  Renderer r;
  r.set_materials({lambert(0.6f)});
  r.add_mesh(make_floor(0, 20), false);
  Medium water;
  water.absorption = {0.2f, 0.4f, 0.8f};
  water.region.hi.y = 1.5f;  // the surface
  r.set_medium(water);
  r.commit();
  Lights lights = uniform_sky(0);
  lights.suns.push_back({.direction = {0, 1, 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
  const Camera cam = looking_down(1, 1.0f);
  const Image img = r.render(cam, lights, {.width = 8, .height = 8, .spp = 4, .max_depth = 1}, 0).image;
  for (int c = 0; c < 3; ++c) {
    const double expect = 0.6 / kPi * 2 * std::exp(-water.absorption[c] * (1.5 + 1.0));
    EXPECT_NEAR(mean_of(img, c), expect, 0.01 * expect) << c;
  }
}

// Water below a flat surface at height `surface`, each channel of its own
// extinction, scattering forward (g = 0.7), set in `r` and committed; the
// scene's one mesh out of view far below.
Medium water_below(Renderer& r, float surface) {
  r.set_materials({lambert(0.5f)});
  r.add_mesh(make_sphere({0, -50, 0}, 0.1f, 8), false);
  Medium water;
  water.absorption = {0.45f, 0.12f, 0.05f};
  water.scattering = {0.2f, 0.2f, 0.2f};
  water.anisotropy = 0.7f;
  water.region.hi.y = surface;
  r.set_medium(water);
  r.commit();
  return water;
}

// The sun's single scattering along a camera ray under a flat surface at
// height H, in water of extinction sigma_t and scattering sigma_s, the ray
// leaving depth h along d, the sun's direction a (the ray meets nothing):
//   L = sigma_s p(d . a) E exp(-sigma_t h / a_y) integral_0^T exp(-r t) dt,
// r = sigma_t (1 - d_y / a_y), T the ray's length to the surface (endless
// for a level ray; for a ray climbing more steeply than the sun r < 0, the
// case line_scattering samples from the far end). Each channel has its own
// extinction, so the per-channel densities and their MIS weights are tested.
TEST(Analytic, SunlightScatteredOnceAlongARayUnderTheSurface) {
  const float surface = 1.0f, depth = 1.5f;
  Renderer r;
  const Medium water = water_below(r, surface);
  Lights lights = uniform_sky(0);
  const Vec3f toward_sun = normalize(Vec3f{0.4f, 1, 0});
  lights.suns.push_back({.direction = toward_sun, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.2f});
  for (const Vec3f dir : {Vec3f{0, 0, -1}, normalize(Vec3f{-0.2f, 1, -0.1f})}) {
    const Camera cam{.position = {0, surface - depth, 0},
                     .look_at = Vec3f{0, surface - depth, 0} + dir,
                     .up = std::abs(dir.y) > 0.9f ? Vec3f{0, 0, -1} : Vec3f{0, 1, 0},
                     .projection = Projection::orthographic,
                     .ortho_height = 0.01f};
    const Image img = r.render(cam, lights, {.width = 4, .height = 4, .spp = 256, .max_depth = 1}, 0).image;
    const float cos_theta = dot(dir, toward_sun);
    const float phase = (1 - 0.49f) / (4 * kPi * std::pow(1 + 0.49f - 1.4f * cos_theta, 1.5f));
    for (int c = 0; c < 3; ++c) {
      const double sigma_t = water.absorption[c] + water.scattering[c];
      const double rate = sigma_t * (1 - dir.y / toward_sun.y);
      const double length = dir.y > 0 ? depth / dir.y : std::numeric_limits<double>::infinity();
      const double integral = std::isfinite(length) ? -std::expm1(-rate * length) / rate : 1 / rate;
      const double expect = 0.2 * phase * 2 * std::exp(-sigma_t * depth / toward_sun.y) * integral;
      EXPECT_NEAR(mean_of(img, c), expect, 0.01 * expect) << "channel " << c << ", ray " << dir.y;
    }
  }
}

// The sky's single scattering along a camera ray under a flat surface: a
// uniform sky of radiance L0 seen from below through Snell's window (L0 n^2
// times the Fresnel transmittance, nothing outside the window), scattered
// once by Henyey-Greenstein water, the ray leaving depth h along d:
//   L = sigma_s integral_0^T exp(-sigma_t t)
//         integral_window p(d . w) L_w(w) exp(-sigma_t depth(t) / w_y) dw dt,
// with depth(t) = h - t d_y, worked out here by quadrature. It checks the
// line's points for the environment and their weights against the
// scattering point's own phase sampling (max_depth 1: both find it).
TEST(Analytic, SkylightScatteredOnceAlongARayThroughSnellsWindow) {
  const float surface = 1.0f, depth = 1.5f, sky = 0.8f;
  Renderer r;
  const Medium water = water_below(r, surface);
  const float g = water.anisotropy;
  const double n = 1.333, cos_rim = std::sqrt(1 - 1 / (n * n));
  auto window = [&](double cos_w) {  // the sky's radiance seen from below at cos_w from the zenith
    const double sin_a = n * std::sqrt(1 - cos_w * cos_w), cos_a = std::sqrt(1 - sin_a * sin_a);
    const double sin_t = sin_a / n, cos_t = std::sqrt(1 - sin_t * sin_t);  // air -> water
    const double rs = (cos_a - n * cos_t) / (cos_a + n * cos_t), rp = (n * cos_a - cos_t) / (n * cos_a + cos_t);
    return sky * (1 - 0.5 * (rs * rs + rp * rp)) * n * n;
  };
  for (const Vec3f dir : {Vec3f{0, 0, -1}, normalize(Vec3f{0, 0.4f, -1})}) {
    const Camera cam{.position = {0, surface - depth, 0},
                     .look_at = Vec3f{0, surface - depth, 0} + dir,
                     .up = {0, 1, 0},
                     .projection = Projection::orthographic,
                     .ortho_height = 0.01f};
    const RenderedFrame f =
        r.render(cam, uniform_sky(sky), {.width = 4, .height = 4, .spp = 1024, .max_depth = 1}, 0, {.split = true});
    const Image& img = f.image;
    for (int c = 0; c < 3; ++c) {
      const double sigma_t = water.absorption[c] + water.scattering[c];
      const double length = dir.y > 0 ? depth / dir.y : 40 / sigma_t;  // endless: 40 mean free paths
      constexpr int kT = 200, kTheta = 200, kPhi = 200;
      double sum = 0;
      for (int i = 0; i < kT; ++i) {
        const double t = (i + 0.5) / kT * length, at_depth = depth - t * dir.y;
        double inner = 0;
        for (int j = 0; j < kTheta; ++j) {
          const double cos_w = 1 - (j + 0.5) / kTheta * (1 - cos_rim), sin_w = std::sqrt(1 - cos_w * cos_w);
          const double light = window(cos_w) * std::exp(-sigma_t * at_depth / cos_w);
          for (int k = 0; k < kPhi; ++k) {
            const double phi = 2 * kPi * (k + 0.5) / kPhi;
            const double cos_theta = dir.x * sin_w * std::cos(phi) + dir.y * cos_w + dir.z * sin_w * std::sin(phi);
            const double phase = (1 - g * g) / (4 * kPi * std::pow(1 + g * g - 2 * g * cos_theta, 1.5));
            inner += phase * light;
          }
        }
        sum += std::exp(-sigma_t * t) * inner * ((1 - cos_rim) / kTheta) * (2 * kPi / kPhi);
      }
      const double expect = water.scattering[c] * sum * (length / kT);
      EXPECT_NEAR(mean_of(img, c), expect, 0.02 * expect) << "channel " << c << ", ray " << dir.y;
      // The sky's light scattered once is smooth (LightSplit): all of it.
      EXPECT_EQ(mean_of(f.split.smooth, c), mean_of(img, c)) << "channel " << c << ", ray " << dir.y;
    }
  }
}

// The light split for the denoiser (LightSplit), direct light only: on a
// matte floor under a uniform sky and a sun, the smooth part is the sky's
// light, albedo x radiance (BSDF sampling finds the uniform sky without
// variance), and the sharp part the sun's, albedo / pi E cos; a polished
// coat's reflection of the sky is sharp (about its Fresnel, 0.035 to 0.06
// from straight above), a rough coat's smooth; a map holding a sun is no
// soft environment, and all its light is sharp. The parts add up to the
// beauty.
TEST(Analytic, TheSmoothLightIsTheSoftEnvironmentThroughBlurringLobes) {
  const float albedo = 0.6f, sky = 0.5f, theta = radians(30);
  auto render = [&](const Material& m, const Lights& lights) {
    Renderer r;
    r.set_materials({m});
    r.add_mesh(make_floor(0, 10), false);
    r.commit();
    const Camera cam{.position = {0, 6, 0.01f}, .look_at = {0, 0, 0}, .up = {0, 0, -1}, .fov_deg = 40};
    RenderedFrame f = r.render(cam, lights, {.width = 16, .height = 16, .spp = 64, .max_depth = 1}, 0, {.split = true});
    for (std::size_t i = 0; i < f.image.pixels.size(); ++i)
      EXPECT_LE(max_component(f.split.smooth.pixels[i]), max_component(f.image.pixels[i]) * (1 + 1e-5f));
    return f;
  };
  Lights sun_and_sky = uniform_sky(sky);
  sun_and_sky.suns.push_back(
      {.direction = {std::sin(theta), std::cos(theta), 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
  const RenderedFrame matte = render(lambert(albedo), sun_and_sky);
  EXPECT_NEAR(mean_of(matte.split.smooth), albedo * sky, 1e-4);
  EXPECT_NEAR(mean_of(matte.image) - mean_of(matte.split.smooth), albedo / kPi * 2 * std::cos(theta), 2e-3);

  auto coated = [&](float coat_roughness) {
    Material m = lambert(albedo);
    m.coat = 1, m.coat_roughness = coat_roughness;
    return m;
  };
  const RenderedFrame polished = render(coated(0.05f), uniform_sky(sky));
  const double polished_sharp = mean_of(polished.image) - mean_of(polished.split.smooth);
  EXPECT_GT(polished_sharp, 0.035 * sky);
  EXPECT_LT(polished_sharp, 0.06 * sky);
  const RenderedFrame rough = render(coated(0.5f), uniform_sky(sky));
  EXPECT_NEAR(mean_of(rough.image) - mean_of(rough.split.smooth), 0, 1e-6);

  Lights map = uniform_sky(0);
  auto texels = std::make_shared<Image>(make_image(64, 32));
  for (Vec3f& p : texels->pixels) p = {sky, sky, sky};
  texels->at(10, 6) = {3000, 3000, 3000};  // a sun in the map
  map.environment = EnvironmentMap{texels};
  const RenderedFrame hdri = render(lambert(albedo), map);
  EXPECT_GT(mean_of(hdri.image), 0.9 * albedo * sky);
  EXPECT_EQ(mean_of(hdri.split.smooth), 0);
}

// The sun layer (Layers::sun): the share of the sun's irradiance a floor
// receives is the cosine of the sun's angle to it, and under water times the
// transmittance of the water the sunlight crossed, exp(-sigma_t d / cos),
// its luminance; under a caustic pattern (of mean 1) it varies about that.
// The frame says whether the camera is in the water.
TEST(Analytic, SunLayerIsTheCosineTimesTheWatersTransmittance) {
  const float cos_sun = 0.8f, depth = 2;
  Medium water;
  water.absorption = {0.3f, 0.1f, 0.05f};
  water.scattering = {0.1f, 0.1f, 0.1f};
  water.region.hi.y = depth;
  const Vec3f sigma_t = water.absorption + water.scattering;
  const float through = luminance({std::exp(-sigma_t.x * depth / cos_sun), std::exp(-sigma_t.y * depth / cos_sun),
                                   std::exp(-sigma_t.z * depth / cos_sun)});
  for (int wet = 0; wet < 3; ++wet) {
    Renderer r;
    r.set_materials({lambert(0.5f)});
    r.add_mesh(make_floor(0, 8), false);
    if (wet) r.set_medium(water);
    r.commit();
    Lights lights = uniform_sky(0);
    lights.suns.push_back({.direction = {0.6f, cos_sun, 0}});
    if (wet == 2) lights.suns.back().caustics = Caustics{.surface_height = depth, .focus_depth = 1};
    const RenderSettings s{.width = 32, .height = 32, .spp = 2, .max_depth = 1};
    const RenderedFrame frame = r.render(looking_down(4, 1), lights, s, 0, {.layers = true});
    const Layers& layers = frame.layers;
    EXPECT_EQ(frame.camera_in_medium, wet > 0);  // the camera at y = 1, under the surface
    EXPECT_FALSE(r.render(looking_down(4, 3), lights, s, 0).camera_in_medium);  // above it
    const float want = cos_sun * (wet ? through : 1.0f);
    double sum = 0, spread = 0;
    for (float v : layers.sun) sum += v;
    const double mean = sum / double(layers.sun.size());
    for (float v : layers.sun) spread = std::max(spread, std::abs(double(v) - want));
    if (wet < 2) {
      EXPECT_LT(spread, 1e-5 + 1e-5 * want) << "wet " << wet;
    } else {
      EXPECT_NEAR(mean, want, 0.1 * want);
      EXPECT_GT(spread, 0.3 * want);  // the pattern
    }
  }
}

}  // namespace
}  // namespace finray::render
