// Surfaces whose rendering is known exactly (pbrt's integrator-test
// practice): textures filtered by the ray's footprint, material and normal
// maps, patterns, clear refracting bodies, alpha cut-outs.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using namespace testing;  // render_fixtures.h

// A floor under a uniform sky of radiance 1 shows its albedo. Textured with a
// checker of one-texel squares, 16 texels to a pixel, each pixel is the
// checker's mean, 0.5, from a single sample: the ray cone picks the mip level
// that averages them, instead of aliasing to 0 or 1.
TEST(Analytic, TexturesAreFilteredByTheRayFootprint) {
  const int n = 512;
  std::vector<Vec3f> texels(std::size_t(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) texels[std::size_t(y * n + x)] = Vec3f{1, 1, 1} * float((x + y) % 2);
  Material m = lambert(1);
  m.base_color_texture = std::make_shared<Texture>(n, n, std::move(texels));
  Renderer r;
  r.set_materials({m});
  const Mesh floor = make_floor(0, 1);
  r.add_mesh(floor, false);
  r.commit();
  const Camera cam = looking_down(2);
  // BSDF sampling alone: under a uniform sky it has no variance, so what is
  // left is the texture's.
  const RenderSettings s{
      .width = 32, .height = 32, .spp = 1, .max_depth = 1, .light_sampling = LightSampling::bsdf_only};
  const Image img = r.render(cam, uniform_sky(1), s, 0).image;
  for (int y = 2; y < 30; ++y)
    for (int x = 2; x < 30; ++x) EXPECT_NEAR(img.at(x, y).x, 0.5f, 0.02f) << x << "," << y;
  // Close up, one texel to a pixel, the squares are resolved.
  const Camera near = looking_down(2.0f / 16);
  const Image close = r.render(near, uniform_sky(1), s, 0).image;
  float lo = 1, hi = 0;
  for (const Vec3f& p : close.pixels) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
  EXPECT_GT(hi - lo, 0.5f);
}

// A metallic-roughness texture whose left half is dielectric (blue 0) and
// right half metal (blue 1), on a white base of factor metallic 1: under a
// uniform sky the left renders the Lambertian albedo, the right a rough
// metal that loses some light. An emissive texture half black halves what a
// glowing sheet emits.
TEST(Analytic, MetallicRoughnessAndEmissiveTexturesVaryTheMaterial) {
  Material m = lambert(0.5f);
  m.metallic = 1;
  m.roughness = 1;
  // Eight texels across, so that bilinear filtering blends halves only near their edges.
  auto halves = [](Vec3f left, Vec3f right) {
    std::vector<Vec3f> t(8, left);
    std::fill(t.begin() + 4, t.end(), right);
    return std::make_shared<Texture>(8, 1, t);
  };
  m.metallic_roughness_texture = halves({0, 1, 0}, {0, 1, 1});
  Material glow = lambert(0);
  glow.emission = {2, 2, 2};
  glow.emission_texture = halves({1, 1, 1}, {0, 0, 0});
  for (bool emissive : {false, true}) {
    Renderer r;
    r.set_materials({emissive ? glow : m});
    const Mesh floor = make_floor(0, 1);
    r.add_mesh(floor, false);
    r.commit();
    const Camera cam = looking_down(2);
    const RenderSettings s{
        .width = 32, .height = 32, .spp = 16, .max_depth = 1, .light_sampling = LightSampling::bsdf_only};
    const Image img = r.render(cam, uniform_sky(emissive ? 0.0f : 1.0f), s, 0).image;
    double left = 0, right = 0;
    for (int y = 4; y < 28; ++y)
      for (int x = 2; x < 12; ++x) left += img.at(x, y).x / 240, right += img.at(31 - x, y).x / 240;
    if (emissive) {
      EXPECT_NEAR(left, 2.0, 0.01);
      EXPECT_NEAR(right, 0.0, 0.01);
    } else {
      EXPECT_NEAR(left, 0.5, 0.01);  // dielectric, no specular: Lambert
      EXPECT_LT(right, 0.4);         // a rough metal of F0 = 0.5: single-scattering GGX at roughness 1 loses much
      EXPECT_GT(right, 0.1);
    }
  }
}

// A normal map that tilts every normal by 30 degrees, toward +u (+x on this
// floor) or toward the map's +y (decreasing v: -z here). A sun straight up
// then lights it by cos 30; a sun tilted the same way, fully.
TEST(Analytic, NormalMapsTiltTheShadingNormalTheGltfWay) {
  const float tilt = radians(30);
  for (int axis : {0, 1}) {
    const Vec3f texel = axis == 0 ? Vec3f{0.5f + 0.5f * std::sin(tilt), 0.5f, 0.5f + 0.5f * std::cos(tilt)}
                                  : Vec3f{0.5f, 0.5f + 0.5f * std::sin(tilt), 0.5f + 0.5f * std::cos(tilt)};
    Material m = lambert(0.6f);
    m.normal_texture = std::make_shared<Texture>(4, 4, std::vector<Vec3f>(16, texel));
    Renderer r;
    r.set_materials({m});
    const Mesh floor = make_floor(0, 10);
    r.add_mesh(floor, false);
    r.commit();
    const Camera cam = looking_down(2);
    const Vec3f toward =
        axis == 0 ? Vec3f{std::sin(tilt), std::cos(tilt), 0} : Vec3f{0, std::cos(tilt), -std::sin(tilt)};
    for (auto [sun, expect] : {std::pair{Vec3f{0, 1, 0}, std::cos(tilt)}, std::pair{toward, 1.0f}}) {
      Lights lights = uniform_sky(0);
      lights.suns.push_back({.direction = sun, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
      const Image img = r.render(cam, lights, {.width = 8, .height = 8, .spp = 4, .max_depth = 1}, 0).image;
      EXPECT_NEAR(mean_of(img, 0), 0.6 / kPi * 2 * expect, 0.01 * 0.6 / kPi * 2) << "axis " << axis;
    }
  }
}

// A surface pattern paints where the ray hits: a constant one of colour 0.5
// whose height rises at 30 degrees along +u (+x on this floor), along +v
// (+z), or along the second uv set's +u (which runs along +z here) tilts the
// normal away from the rise. A sun straight up then lights it by 0.5 cos 30;
// a sun tilted the same way as the normal, by 0.5.
TEST(Analytic, PatternsPaintAndTiltTheShadingNormal) {
  struct Tilt final : SurfacePattern {
    Vec2f slope, slope2;
    PatternSample at(Vec2f, float, Vec2f, float) const override {
      PatternSample p;
      p.color = {0.5f, 0.5f, 0.5f};
      p.slope = slope, p.slope2 = slope2;
      return p;
    }
  };
  const float tilt = radians(30), rise = std::tan(tilt);
  const Vec3f minus_x{-std::sin(tilt), std::cos(tilt), 0}, minus_z{0, std::cos(tilt), -std::sin(tilt)};
  for (int axis : {0, 1, 2}) {
    auto pattern = std::make_shared<Tilt>();
    (axis == 0 ? pattern->slope.x : axis == 1 ? pattern->slope.y : pattern->slope2.x) = rise;
    Material m = lambert(0.6f);
    m.pattern = pattern;
    Renderer r;
    r.set_materials({m});
    Mesh floor = make_floor(0, 10);
    floor.uvs2 = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};  // u2 along +z, v2 along +x
    r.add_mesh(floor, false);
    r.commit();
    const Camera cam = looking_down(2);
    for (auto [sun, expect] :
         {std::pair{Vec3f{0, 1, 0}, std::cos(tilt)}, std::pair{axis == 0 ? minus_x : minus_z, 1.0f}}) {
      Lights lights = uniform_sky(0);
      lights.suns.push_back({.direction = sun, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
      const Image img = r.render(cam, lights, {.width = 8, .height = 8, .spp = 4, .max_depth = 1}, 0).image;
      EXPECT_NEAR(mean_of(img, 0), 0.3 / kPi * 2 * expect, 0.01 * 0.3 / kPi * 2) << "axis " << axis;
    }
  }
}

// A clear refracting ball (an eye's cornea) over a lit floor, under a sun
// at 45 degrees: the floor where its shadow would fall is lit as if it were
// not there (its light and shadow rays pass through the ball once a path has
// met anything else: it casts no shadow and focuses no caustic), and looked
// down on through the ball's middle, the floor is seen through it, dimmed
// only by the Fresnel reflection of its two crossings.
TEST(Analytic, AClearRefractingBodyIsSeenButCastsNoShadow) {
  Material clear{.base_color = {1, 1, 1}, .roughness = 0.05f, .refraction_ior = 1.37f};
  for (bool refracting : {true, false}) {
    Renderer r;
    Material ball = clear;
    if (!refracting) ball = lambert(0.5f);
    r.set_materials({lambert(0.5f), ball});
    r.add_mesh(make_floor(0, 10), false);
    r.add_mesh(make_sphere({0, 0.6f, 0}, 0.3f, 48, 1), false);
    r.commit();
    Lights lights = uniform_sky(0);
    lights.suns.push_back({.direction = {1, 1, 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
    const RenderSettings s{.width = 16, .height = 16, .spp = 64, .max_depth = 6};
    const double lit = 0.5 / kPi * 2 * std::sqrt(0.5);  // a Lambert floor of 0.5, irradiance 2 at 45 degrees
    // Where the ball's shadow falls, round (-0.6, 0, 0).
    Camera shadow = looking_down(0.2f);
    shadow.position.x = shadow.look_at.x = -0.6f;
    const double shade = mean_of(r.render(shadow, lights, s, 0).image, 0);
    if (!refracting) {
      EXPECT_LT(shade, 0.1 * lit);  // an opaque ball's shadow: the test sees one
      continue;
    }
    EXPECT_NEAR(shade, lit, 0.01 * lit);
    const double through = mean_of(r.render(looking_down(0.1f), lights, s, 0).image, 0);
    EXPECT_GT(through, 0.88 * lit);
    EXPECT_LT(through, 0.99 * lit);
  }
}

// The layers see through a clear refracting body, as the denoiser needs
// behind an eye's cornea: looking down through a clear ball onto a green
// floor, the centre pixel's albedo and normal are the floor's, its depth and
// part the ball's; with a matte ball they are the ball's own. Every sample
// gets them by the same straight refraction, so the albedo has no speckles
// of the ball's white from the samples its rough boundary reflects.
TEST(Analytic, TheLayersSeeThroughAClearBody) {
  for (bool clear : {true, false}) {
    Renderer r;
    Material floor = lambert(1);
    floor.base_color = {0.2f, 0.6f, 0.3f};
    const Material ball =
        clear ? Material{.base_color = {1, 1, 1}, .roughness = 0.05f, .refraction_ior = 1.37f} : lambert(0.5f);
    r.set_materials({floor, ball});
    r.add_mesh(make_floor(0, 10), false);
    r.add_mesh(make_sphere({0, 0.6f, 0}, 0.3f, 48, 1), false);
    r.commit();
    const RenderSettings s{.width = 9, .height = 9, .spp = 16, .max_depth = 4};
    const Layers layers = r.render(looking_down(0.1f), uniform_sky(1), s, 0, {.layers = true}).layers;
    const std::size_t centre = 4 * 9 + 4;
    EXPECT_NEAR(layers.depth[centre], 3 - 0.9f, 2e-3f) << clear;
    EXPECT_EQ(layers.part[centre], 1.0f) << clear;
    EXPECT_EQ(layers.alpha[centre], 1.0f) << clear;
    const Vec3f expect = clear ? floor.base_color : ball.base_color;
    for (const Vec3f& albedo : layers.albedo.pixels)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo[c], expect[c], 1e-5f) << clear;
    EXPECT_GT(layers.normal.pixels[centre].y, 0.999f) << clear;
  }
}

// An alpha-masked quad, half of its texels cut away (a 2x2 checker of
// alpha), or a blended one of alpha 0.25: a camera sees the sky through it
// in the share it lets through, and under a zenith sun the floor below it
// gets that share of the light.
TEST(Analytic, AlphaCutOutsLetRaysAndShadowsThrough) {
  for (AlphaMode mode : {AlphaMode::mask, AlphaMode::blend}) {
    Material sheet = lambert(0);
    sheet.alpha_mode = mode;
    if (mode == AlphaMode::mask)
      sheet.alpha_texture =
          std::make_shared<Texture>(2, 2, std::vector<Vec3f>{{1, 1, 1}, {0, 0, 0}, {0, 0, 0}, {1, 1, 1}});
    else sheet.alpha = 0.25f;
    const float through = mode == AlphaMode::mask ? 0.5f : 0.75f;
    const Mesh quad = make_floor(1, 0.5f, 0);  // 1 m square at y = 1
    const RenderSettings s{.width = 32, .height = 32, .spp = 16, .max_depth = 1};
    const Camera down = looking_down(0.9f);
    {
      Renderer r;
      r.set_materials({sheet});
      r.add_mesh(quad, false);
      r.commit();
      EXPECT_NEAR(mean_of(r.render(down, uniform_sky(1), s, 0).image), through, 0.02) << int(mode);
    }
    Renderer r;
    r.set_materials({sheet, lambert(0.6f)});
    r.add_mesh(quad, false);
    r.add_mesh(make_floor(0, 20, 1), false);
    r.commit();
    Lights lights = uniform_sky(0);
    lights.suns.push_back({.direction = {0, 1, 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
    Camera under = down;  // between the sheet and the floor: it sees the floor alone
    under.position.y = 0.5f;
    EXPECT_NEAR(mean_of(r.render(under, lights, s, 0).image, 0), 0.6 / kPi * 2 * through, 0.02 * 0.6 / kPi * 2)
        << int(mode);
  }
}

}  // namespace
}  // namespace finray::render
