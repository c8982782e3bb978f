// Renders whose exact answer is known (pbrt's integrator-test practice).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <limits>
#include <memory>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using testing::looking_down;
using testing::make_floor;
using testing::make_sphere;

Material lambert(float albedo) {
  Material m;
  m.base_color = {albedo, albedo, albedo};
  m.specular = 0;
  return m;
}

// A renderer holding one sphere at the origin, committed.
std::unique_ptr<Renderer> one_sphere(const Material& m, float radius, int rings) {
  auto r = std::make_unique<Renderer>();
  r->set_materials({m});
  r->add_mesh(make_sphere({0, 0, 0}, radius, rings), false);
  r->commit();
  return r;
}

// White furnace: a convex Lambertian sphere under a uniform sky of radiance 1
// reflects exactly its albedo; every escaping ray sees 1.
TEST(Analytic, WhiteFurnace) {
  const auto renderer = one_sphere(lambert(0.7f), 0.5f, 48);
  const Renderer& r = *renderer;
  Lights lights;
  lights.sky = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const RenderSettings s{.width = 48, .height = 48, .spp = 64, .max_depth = 4};
  const Image img = r.render({.position = {0, 0, 3}, .look_at = {0, 0, 0}, .fov_deg = 30}, lights, s, 0).image;
  double sphere = 0;
  int n = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const float dx = float(x) + 0.5f - 24, dy = float(y) + 0.5f - 24;
      const float v = img.at(x, y).y;
      if (dx * dx + dy * dy < 12 * 12) {  // well inside the disc
        sphere += v;
        ++n;
      } else if (dx * dx + dy * dy > 22 * 22) {  // background
        EXPECT_FLOAT_EQ(v, 1.0f);
      }
    }
  EXPECT_NEAR(sphere / n, 0.7, 0.004);  // MIS of the sky: noisy per pixel, not biased
}

// A Lambertian floor lit by the sun alone: L = albedo / π · E · cos θ.
TEST(Analytic, SunOnLambertianFloorAndItsShadow) {
  Renderer r;
  r.set_materials({lambert(0.6f)});
  r.add_mesh(make_floor(0, 10), false);
  r.add_mesh(make_sphere({0, 1, 0}, 0.3f, 24), false);  // casts a shadow straight down under a zenith sun
  r.commit();
  Lights lights;
  lights.sky = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const float theta = radians(30);
  lights.suns.push_back(
      {.direction = {std::sin(theta), std::cos(theta), 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 0.5f});
  const RenderSettings s{.width = 64, .height = 64, .spp = 4, .max_depth = 1};  // direct light only
  const Camera cam{.position = {0, 6, 0.01f}, .look_at = {0, 0, 0}, .up = {0, 0, -1}, .fov_deg = 60};
  const Image img = r.render(cam, lights, s, 0).image;
  const float expect = 0.6f / kPi * 2 * std::cos(theta);
  // The floor far from the sphere's shadow (which falls toward -x) is uniformly lit.
  // Per pixel within the noise of sampling the sun's disc (cos θ varies by
  // ±0.25 % across it); their mean within 0.05 %.
  double sum = 0;
  int lit = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 48; x < s.width; ++x, ++lit) {
      EXPECT_NEAR(img.at(x, y).x, expect, 5e-3f * expect) << x << "," << y;
      sum += img.at(x, y).x;
    }
  EXPECT_NEAR(sum / lit, expect, 5e-4 * expect);
  // The shadow: beyond the sphere from the sun, the floor is black.
  const float shadow_x = -1.0f * std::tan(theta);  // floor point under the sphere's centre along the sun ray
  // Project to the image: the camera looks straight down, image x = world x.
  const int px = int((shadow_x / (6 * std::tan(radians(30))) + 1) * 0.5f * float(s.width));
  EXPECT_LT(img.at(px, s.height / 2).x, 1e-6f);
}

// The summed absolute difference of two images' red and blue, over the
// first's summed red and blue.
double red_blue_difference(const Image& one, const Image& two) {
  double differ = 0, total = 0;
  for (int y = 0; y < one.height; ++y)
    for (int x = 0; x < one.width; ++x) {
      differ += std::abs(one.at(x, y).x - two.at(x, y).x) + std::abs(one.at(x, y).z - two.at(x, y).z);
      total += one.at(x, y).x + one.at(x, y).z;
    }
  return differ / total;
}

// An instanced mesh is seen where its placement puts it, as the same mesh
// moved there by hand is: a rotated, scaled and moved ball with a tint, and
// a second instance of it, render the image of the two balls made in place
// (up to rounding in the last bits), shadows, normals and colour included.
TEST(Analytic, InstancesRenderAsTheMeshMovedByHand) {
  Lights lights;
  lights.suns.push_back({.direction = {0.4f, 1, 0.3f}, .irradiance = {2, 2, 2}});
  const RenderSettings s{.width = 48, .height = 48, .spp = 4, .max_depth = 3};
  const Camera cam{.position = {0, 5, 0.01f}, .look_at = {0, 0, 0}, .up = {0, 0, -1}, .fov_deg = 50};
  const float angle = radians(40), scale = 1.5f;
  const Affine a{{scale * std::cos(angle), 0, -scale * std::sin(angle)},
                 {0, scale, 0},
                 {scale * std::sin(angle), 0, scale * std::cos(angle)},
                 {0.8f, 0.5f, 0.2f}};
  const Affine b{{0.5f, 0, 0}, {0, 0.5f, 0}, {0, 0, 0.5f}, {-1, 0.3f, -0.6f}};
  const Vec3f tint = {1, 0.5f, 0.25f};
  Mesh ball = make_sphere({0, 0, 0}, 0.4f, 12);
  ball.colors.assign(ball.positions.size(), {0.9f, 0.9f, 0.9f});

  Renderer by_hand;
  by_hand.set_materials({lambert(0.8f)});
  by_hand.add_mesh(make_floor(0, 4), false);
  for (const Affine* t : {&a, &b}) {
    Mesh moved = ball;
    for (Vec3f& p : moved.positions) p = t->point(p);
    for (Vec3f& n : moved.normals) n = normalize(t->vector(n));
    if (t == &a)
      for (Vec3f& c : moved.colors) c *= tint;
    by_hand.add_mesh(std::move(moved), false);
  }
  by_hand.commit();

  Renderer instanced;
  instanced.set_materials({lambert(0.8f)});
  instanced.add_mesh(make_floor(0, 4), false);
  const std::uint32_t mesh = instanced.add_instanced_mesh(ball, /*deformable=*/true);
  instanced.set_instances({{{mesh, a, a, false}, tint}, {{mesh, b, b, false}, {1, 1, 1}}});
  instanced.commit();

  const Image one = by_hand.render(cam, lights, s, 0).image, two = instanced.render(cam, lights, s, 0).image;
  EXPECT_LT(red_blue_difference(one, two), 2e-3);
  // The tinted ball is there: its disc (about 110 pixels) is redder than blue.
  int red = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) red += two.at(x, y).x > 1.5f * two.at(x, y).z;
  EXPECT_GT(red, 60);
  // Placements that are not similarities are refused.
  Affine skew = a;
  skew.y = {0.3f, 1.5f, 0};
  EXPECT_THROW(instanced.set_instances({{{mesh, skew, skew, false}, tint}}), std::invalid_argument);
  EXPECT_THROW(instanced.set_instances({{{0, a, a, false}, tint}}),
               std::invalid_argument);  // the floor is not instanced
}

// A copy (add_instanced_copy) shares its mesh's triangles, parts and
// colours and has positions of its own: moved by update_mesh, it renders as
// a mesh of those positions does, while the mesh it copies stays put.
TEST(Analytic, AnInstancedCopyRendersAsAMeshOfItsOwnPositions) {
  Lights lights;
  lights.suns.push_back({.direction = {0.4f, 1, 0.3f}, .irradiance = {2, 2, 2}});
  const RenderSettings s{.width = 48, .height = 48, .spp = 4, .max_depth = 3};
  const Camera cam{.position = {0, 5, 0.01f}, .look_at = {0, 0, 0}, .up = {0, 0, -1}, .fov_deg = 50};
  Mesh ball = make_sphere({0, 0, 0}, 0.4f, 12);
  ball.colors.assign(ball.positions.size(), {0.9f, 0.6f, 0.3f});
  Mesh squashed = ball;  // flattened into a lens and turned on its side
  for (Vec3f& p : squashed.positions) p = {p.y, 0.4f * p.x, 1.3f * p.z};
  squashed.normals = compute_normals(squashed.positions, squashed.indices);
  const Affine left{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-0.9f, 0.4f, 0}},
      right{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.9f, 0.4f, 0}};

  Renderer separate, copied;
  for (Renderer* r : {&separate, &copied}) {
    r->set_materials({lambert(0.8f)});
    r->add_mesh(make_floor(0, 4), false);
  }
  const std::uint32_t a = separate.add_instanced_mesh(ball, false), b = separate.add_instanced_mesh(squashed, false);
  separate.set_instances({{{a, left, left, false}, {1, 1, 1}}, {{b, right, right, false}, {1, 1, 1}}});
  separate.commit();
  const std::uint32_t original = copied.add_instanced_mesh(ball, true),
                      copy = copied.add_instanced_copy(original, true);
  copied.update_mesh(copy, squashed.positions, squashed.normals);
  copied.set_instances({{{original, left, left, false}, {1, 1, 1}}, {{copy, right, right, false}, {1, 1, 1}}});
  copied.commit();
  EXPECT_THROW(copied.add_instanced_copy(0, true), std::invalid_argument);  // the floor is not instanced

  const Image one = separate.render(cam, lights, s, 0).image, two = copied.render(cam, lights, s, 0).image;
  EXPECT_LT(red_blue_difference(one, two), 1e-4);
}

TEST(Analytic, SameImageWhateverTheThreadCount) {
  auto render = [] {
    Renderer r;
    Material glossy = lambert(0.5f);
    glossy.specular = 0.8f;
    glossy.roughness = 0.3f;
    r.set_materials({glossy});
    r.add_mesh(make_sphere({0, 0, 0}, 0.5f, 16), false);
    r.add_mesh(make_floor(-0.5f, 3), false);
    r.commit();
    Lights lights;
    lights.suns.push_back({});
    return r.render({.position = {0, 1, 3}}, lights, {.width = 40, .height = 30, .spp = 4, .seed = 11}, 3).image;
  };
  const Image many = render();
  Image one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = render();
  }
  ASSERT_EQ(one.pixels.size(), many.pixels.size());
  for (std::size_t i = 0; i < one.pixels.size(); ++i) ASSERT_EQ(one.pixels[i], many.pixels[i]) << "pixel " << i;
}

// Rows whose samples cannot reach the scene's bounds are not traced. A sphere
// in a corner of the view, with a wide filter spreading samples past its
// silhouette, renders the same as when a speck behind the camera stretches
// the bounds over the whole view (so that every row is traced): the culling
// never drops a ray that would have met something.
TEST(Analytic, RowsOutsideTheSceneAreSkippedWithoutChangingTheImage) {
  auto render = [](bool speck_behind) {
    Renderer r;
    r.set_materials({lambert(0.7f)});
    r.add_mesh(make_sphere({0.9f, 0.55f, 0}, 0.25f, 16), false);
    if (speck_behind) r.add_mesh(make_sphere({0, 0, 6}, 0.01f, 4), false);
    r.commit();
    Lights lights;
    lights.suns.push_back({});
    lights.sky = {{0.2f, 0.2f, 0.2f}, {0.2f, 0.2f, 0.2f}, {0.2f, 0.2f, 0.2f}};  // one value off the sphere
    const RenderSettings s{.width = 48, .height = 32, .spp = 16, .seed = 5};
    RenderedFrame f = r.render({.position = {0, 0, 3}, .look_at = {0, 0, 0}, .fov_deg = 45}, lights, s, 0);
    return std::pair{std::move(f.image), f.stats.rays};
  };
  const auto [culled, culled_rays] = render(false);
  const auto [full, full_rays] = render(true);
  int covered = 0;
  for (std::size_t i = 0; i < culled.pixels.size(); ++i) {
    EXPECT_NEAR(culled.pixels[i].x, full.pixels[i].x, 1e-5f) << "pixel " << i;
    covered += culled.pixels[i].x != full.pixels[0].x;
  }
  EXPECT_GT(covered, 20);                             // the sphere is in view
  EXPECT_LT(covered, int(culled.pixels.size()) / 4);  // in a corner
  EXPECT_LT(culled_rays, full_rays * 3 / 4);          // and most rows were skipped
}

TEST(Analytic, RefitAfterDeformationMovesTheObject) {
  Renderer r;
  r.set_materials({lambert(0.5f)});
  Mesh sphere = make_sphere({-1, 0, 0}, 0.4f, 16);
  const std::uint32_t id = r.add_mesh(sphere, true);
  r.commit();
  Lights lights;
  lights.sky = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const Camera cam{.position = {0, 0, 4}, .fov_deg = 60};
  const RenderSettings s{.width = 32, .height = 16, .spp = 1};
  const Image before = r.render(cam, lights, s, 0).image;
  for (Vec3f& p : sphere.positions) p.x += 2;
  r.update_mesh(id, sphere.positions, sphere.normals);
  r.commit();
  const Image after = r.render(cam, lights, s, 0).image;
  // World x = -1 and +1 fall on image columns 12 and 19.
  EXPECT_LT(before.at(12, 8).x, 0.9f);  // sphere on the left
  EXPECT_FLOAT_EQ(before.at(19, 8).x, 1.0f);
  EXPECT_FLOAT_EQ(after.at(12, 8).x, 1.0f);  // moved to the right
  EXPECT_LT(after.at(19, 8).x, 0.9f);
}

TEST(Analytic, ErrorsAreReported) {
  Renderer r;
  r.set_materials({lambert(0.5f)});
  Mesh bad = make_sphere({0, 0, 0}, 1, 4, /*material=*/3);
  EXPECT_THROW(r.add_mesh(bad, false), std::invalid_argument);
  EXPECT_THROW(r.render({}, {}, {}, 0).image, std::logic_error);  // not committed
}

Lights uniform_sky(float radiance) {
  Lights lights;
  lights.sky = {{radiance, radiance, radiance}, {radiance, radiance, radiance}, {radiance, radiance, radiance}};
  return lights;
}

double mean_of(const Image& img, int channel = 1) {
  double sum = 0;
  for (const Vec3f& p : img.pixels) sum += p[channel];
  return sum / double(img.pixels.size());
}

// A white Lambertian sphere in a uniform white environment is invisible: it
// renders 1 with every way of sampling the light. BSDF sampling alone has no
// variance at all here (its weight is the albedo); light sampling and MIS
// are noisy per pixel and 1 within 1 % over the disc.
TEST(Analytic, WhiteFurnaceIsOneInEverySamplingMode) {
  const auto renderer = one_sphere(lambert(1.0f), 0.5f, 48);
  const Renderer& r = *renderer;
  for (LightSampling mode : {LightSampling::mis, LightSampling::lights_only, LightSampling::bsdf_only}) {
    const RenderSettings s{.width = 32, .height = 32, .spp = 64, .max_depth = 8, .light_sampling = mode};
    const Image img = r.render({.position = {0, 0, 2}, .fov_deg = 40}, uniform_sky(1), s, 0).image;
    double sum = 0;
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x) {
        sum += img.at(x, y).y;
        // (A cosine-sampled direction that dips below the true surface of the
        // faceted sphere is dropped: at most a sample or two of 64.)
        if (mode == LightSampling::bsdf_only) {
          EXPECT_NEAR(img.at(x, y).y, 1.0f, 2.0f / 64) << x << "," << y;
        }
      }
    EXPECT_NEAR(sum / 256, 1.0, 0.01) << int(mode);
  }
}

// An emissive furnace: inside a sphere whose inner wall emits radiance 1
// (and the sky black), a white Lambertian ball is invisible again. Light
// sampling must find the emitter's triangles, BSDF sampling must find them by
// hitting them, and MIS must weight the two consistently.
TEST(Analytic, EmissiveEnclosureIsAFurnaceInEverySamplingMode) {
  Renderer r;
  Material wall = lambert(0);
  wall.emission = {1, 1, 1};
  r.set_materials({lambert(1.0f), wall});
  r.add_mesh(make_sphere({0, 0, 0}, 0.5f, 48, 0), false);
  r.add_mesh(make_sphere({0, 0, 0}, 6, 48, 1), false);
  r.commit();
  for (LightSampling mode : {LightSampling::mis, LightSampling::lights_only, LightSampling::bsdf_only}) {
    const RenderSettings s{.width = 32, .height = 32, .spp = 64, .max_depth = 8, .light_sampling = mode};
    const Image img = r.render({.position = {0, 0, 2}, .fov_deg = 40}, uniform_sky(0), s, 0).image;
    double sum = 0;
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x) sum += img.at(x, y).y;
    EXPECT_NEAR(sum / 256, 1.0, 0.015) << int(mode);
    EXPECT_NEAR(img.at(1, 1).y, 1.0f, 1e-5f);  // the wall itself, seen directly
  }
}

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

// Adaptive sampling: on a floor half in a wide sun's penumbra (the shadow of
// a sphere), the fully lit pixels, whose light varies only with the point
// drawn on the sun's disc, stop at min_spp, the penumbra's go on; the image
// is the full-spp image within both noises; and it does not depend on the
// thread count (each pixel's stop reads its own samples alone).
TEST(Analytic, AdaptiveSamplingStopsWhereTheImageIsSmoothAndStaysUnbiased) {
  Renderer r;
  r.set_materials({lambert(0.6f)});
  r.add_mesh(make_sphere({0.5f, 0.6f, 0}, 0.4f, 24), false);
  r.add_mesh(make_floor(0, 4), false);
  r.commit();
  Lights lights = uniform_sky(0);
  lights.suns.push_back({.direction = {0, 1, 0}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 30});
  const Camera cam = looking_down(3);
  RenderSettings s{.width = 48, .height = 48, .spp = 256, .max_depth = 1, .seed = 5};
  const RenderedFrame full_frame = r.render(cam, lights, s, 0, {.variance = true});
  const Image &full = full_frame.image, &full_var = full_frame.variance;
  const RenderStats& full_stats = full_frame.stats;
  s.adaptive = {.noise_threshold = 0.01f, .min_spp = 16};
  s.seed = 6;
  const RenderedFrame adaptive_frame = r.render(cam, lights, s, 0, {.variance = true, .layers = true});
  const Image &adaptive = adaptive_frame.image, &adaptive_var = adaptive_frame.variance;
  const Layers& layers = adaptive_frame.layers;
  const RenderStats& adaptive_stats = adaptive_frame.stats;
  int at_min = 0, at_max = 0, agree = 0;
  for (float n : layers.samples) at_min += n == 16, at_max += n == 256;
  EXPECT_GT(at_min, 48 * 48 / 4) << "the lit floor stops early";
  EXPECT_GT(at_max, 0) << "the penumbra goes on";
  EXPECT_LT(adaptive_stats.camera_paths, full_stats.camera_paths / 2);
  for (std::size_t i = 0; i < full.pixels.size(); ++i) {
    const float d = full.pixels[i].y - adaptive.pixels[i].y;
    agree += d * d <= 16 * (full_var.pixels[i].y + adaptive_var.pixels[i].y) + 1e-10f;
  }
  EXPECT_GE(agree, int(0.995 * double(full.pixels.size())));
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const Image single = r.render(cam, lights, s, 0).image;
  EXPECT_EQ(single.pixels, adaptive.pixels);
}

// Next-event estimation alone, BSDF and phase-function sampling alone, and
// their combination by MIS estimate the same integral: on glossy and rough
// surfaces (with a thin film and coloured diffuse transmission) under a wide
// sun and a sky, and in scattering water.
TEST(Analytic, LightSamplingBsdfSamplingAndMisAgree) {
  for (bool water : {false, true}) {
    Renderer r;
    Material glossy = lambert(0.6f);
    glossy.specular = 1;
    glossy.roughness = 0.35f;
    glossy.coat = 0.5f;
    glossy.transmission = 0.3f;
    glossy.transmission_color = {0.9f, 0.6f, 0.4f};
    glossy.iridescence = 0.7f;  // a thin film over the specular layer
    glossy.iridescence_ior = 1.4f;
    r.set_materials({glossy, lambert(0.5f)});
    r.add_mesh(make_sphere({0, 0, 0}, 0.5f, 24, 0), false);
    r.add_mesh(make_floor(-0.5f, 4, 1), false);
    if (water) {
      Medium m;
      m.absorption = {0.3f, 0.1f, 0.05f};
      m.scattering = {0.4f, 0.4f, 0.4f};
      m.anisotropy = 0.6f;
      m.region.hi.y = 1.5f;
      r.set_medium(m);
    }
    r.commit();
    Lights lights;
    lights.suns.push_back({.direction = {0.5f, 1, 0.3f}, .irradiance = {2, 2, 2}, .angular_diameter_deg = 20});
    const Camera cam{.position = {0, 0.8f, 2.5f}, .look_at = {0, -0.1f, 0}, .fov_deg = 45};
    double means[3];
    int k = 0;
    for (LightSampling mode : {LightSampling::mis, LightSampling::lights_only, LightSampling::bsdf_only}) {
      const RenderSettings s{.width = 24, .height = 16, .spp = 2048, .max_depth = 3, .seed = 3, .light_sampling = mode};
      means[k++] = mean_of(r.render(cam, lights, s, 0).image);
    }
    EXPECT_NEAR(means[1], means[0], 0.01 * means[0]) << "lights only, water " << water;
    EXPECT_NEAR(means[2], means[0], 0.01 * means[0]) << "BSDF only, water " << water;
  }
}

// Every feature that draws random numbers, at once: the image does not depend
// on how many threads render it.
TEST(Analytic, EveryFeatureIsDeterministicWhateverTheThreadCount) {
  auto render = [] {
    Renderer r;
    Material fin = lambert(0.5f);
    fin.transmission = 0.4f;
    fin.coat = 0.7f;
    r.set_materials({fin});
    Mesh ball = make_sphere({0, 0, 0}, 0.4f, 12);
    const std::uint32_t id = r.add_mesh(ball, true, /*moving=*/true);
    r.add_mesh(make_floor(-0.5f, 3), false);
    std::vector<Vec3f> moved = ball.positions;
    for (Vec3f& p : moved) p.x += 0.3f;
    r.update_mesh(id, ball.positions, ball.normals, moved, ball.normals);
    Medium m;
    m.absorption = {0.2f, 0.1f, 0.1f};
    m.scattering = {0.3f, 0.3f, 0.3f};
    m.region.hi.y = 1;
    r.set_medium(m);
    r.commit();
    Lights lights;
    lights.suns.push_back({.caustics = Caustics{.surface_height = 1}});
    lights.time = 0.3f;
    const Camera cam{.position = {0, 0.5f, 2.5f}, .aperture_radius = 0.05f, .shutter_travel = {0.1f, 0, 0}};
    Layers layers;
    RenderedFrame f = r.render(cam, lights, {.width = 24, .height = 16, .spp = 4, .seed = 5}, 2, {.layers = true});
    Image img = std::move(f.image);
    layers = std::move(f.layers);
    img.pixels.insert(img.pixels.end(), layers.albedo.pixels.begin(), layers.albedo.pixels.end());
    for (std::size_t i = 0; i < layers.depth.size(); ++i)
      img.pixels.push_back({layers.depth[i], layers.alpha[i], layers.part[i] + 10 * layers.sun[i]});
    return img;
  };
  const Image many = render();
  Image one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = render();
  }
  ASSERT_EQ(one.pixels.size(), many.pixels.size());
  for (std::size_t i = 0; i < one.pixels.size(); ++i) ASSERT_EQ(one.pixels[i], many.pixels[i]) << "pixel " << i;
}

double coverage(const Layers& layers) {
  double sum = 0;
  for (float a : layers.alpha) sum += a;
  return sum;
}
int partly_covered(const Layers& layers) {
  int n = 0;
  for (float a : layers.alpha) n += a > 0.02f && a < 0.98f;
  return n;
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

// Orthographic: a sphere of radius r covers pi r^2 of the ortho_height-high view,
// wherever it is along the view axis; the layers report its depth and normal.
TEST(Analytic, OrthographicCameraAndLayers) {
  const auto renderer = one_sphere(lambert(0.5f), 0.3f, 64);
  const Renderer& r = *renderer;
  const RenderSettings s{.width = 64, .height = 64, .spp = 16, .max_depth = 1};
  for (float z : {2.0f, 20.0f}) {
    const Camera cam{.position = {0, 0, z}, .projection = Projection::orthographic, .ortho_height = 1.2f};
    const Layers layers = r.render(cam, uniform_sky(1), s, 0, {.layers = true}).layers;
    const double area = coverage(layers) / (64.0 * 64.0) * 1.2 * 1.2;
    EXPECT_NEAR(area, kPi * 0.09, 0.01 * kPi * 0.09) << z;
    const std::size_t centre = 32 * 64 + 32;
    EXPECT_NEAR(layers.depth[centre], z - 0.3f, 2e-3f);
    EXPECT_GT(layers.normal.pixels[centre].z, 0.99f);
    EXPECT_EQ(layers.part[centre], 0.0f);
    EXPECT_EQ(layers.part[0], -1.0f);
    EXPECT_EQ(layers.depth[0], 0.0f);
  }
}

// Thin lens: a sphere in the focus plane is as sharp as through a pinhole;
// out of focus its edge spreads over more pixels. Either way it covers the
// same area: defocus moves light, it does not make or lose it.
TEST(Analytic, ThinLensBlursOutOfFocus) {
  const auto renderer = one_sphere(lambert(0.5f), 0.3f, 64);
  const Renderer& r = *renderer;
  const RenderSettings s{.width = 64, .height = 64, .spp = 64, .max_depth = 1};
  auto layers_for = [&](float aperture, float focus) {
    const Layers layers =
        r.render({.position = {0, 0, 3}, .fov_deg = 20, .aperture_radius = aperture, .focus_distance = focus},
                 uniform_sky(1), s, 0, {.layers = true})
            .layers;
    return layers;
  };
  const Layers pinhole = layers_for(0, 0), focused = layers_for(0.05f, 2.7f), blurred = layers_for(0.05f, 1.0f);
  EXPECT_NEAR(coverage(focused), coverage(pinhole), 0.01 * coverage(pinhole));
  EXPECT_NEAR(coverage(blurred), coverage(pinhole), 0.03 * coverage(pinhole));
  EXPECT_LE(partly_covered(focused), partly_covered(pinhole) * 1.3);
  EXPECT_GT(partly_covered(blurred), partly_covered(pinhole) * 2);
}

// Motion blur: a sphere moving 1 m across the shutter leaves a streak whose
// middle it covers for (2 r) / travel of the shutter time.
TEST(Analytic, MotionBlurSpreadsAMovingSphereOverItsPath) {
  Renderer r;
  r.set_materials({lambert(0.5f)});
  Mesh ball = make_sphere({-0.5f, 0, 0}, 0.1f, 32);
  const std::uint32_t id = r.add_mesh(ball, true, true);
  std::vector<Vec3f> moved = ball.positions;
  for (Vec3f& p : moved) p.x += 1.0f;
  r.update_mesh(id, ball.positions, ball.normals, moved, ball.normals);
  r.commit();
  const Camera cam{.position = {0, 0, 3}, .projection = Projection::orthographic, .ortho_height = 2};
  const Layers layers =
      r.render(cam, uniform_sky(1), {.width = 128, .height = 128, .spp = 256, .max_depth = 1}, 0, {.layers = true})
          .layers;
  EXPECT_NEAR(layers.alpha[64 * 128 + 64], 0.2f, 0.03f);  // the centre of the streak
  EXPECT_NEAR(layers.alpha[64 * 128 + 40], 0.2f, 0.03f);
  EXPECT_EQ(layers.alpha[64 * 128 + 2], 0.0f);                                   // beyond its ends
  EXPECT_NEAR(coverage(layers) / (64.0 * 64.0), kPi * 0.01, 0.02 * kPi * 0.01);  // the same area, spread
}

}  // namespace
}  // namespace finray::render
