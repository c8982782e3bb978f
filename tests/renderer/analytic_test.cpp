// Renders whose exact answer is known (pbrt's integrator-test practice).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using testing::make_floor;
using testing::make_sphere;

Material lambert(float albedo) {
  Material m;
  m.base_color = {albedo, albedo, albedo};
  m.specular = 0;
  return m;
}

// White furnace: a convex Lambertian sphere under a uniform sky of radiance 1
// reflects exactly its albedo; every escaping ray sees 1.
TEST(Analytic, WhiteFurnace) {
  Renderer r;
  r.set_materials({lambert(0.7f)});
  r.add_mesh(make_sphere({0, 0, 0}, 0.5f, 48), false);
  r.commit();
  Lights lights;
  lights.sky = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  const RenderSettings s{.width = 48, .height = 48, .spp = 8, .max_depth = 4};
  const Image img = r.render({.position = {0, 0, 3}, .look_at = {0, 0, 0}, .fov_deg = 30}, lights, s, 0);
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
  EXPECT_NEAR(sphere / n, 0.7, 0.002);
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
  lights.suns.push_back({.direction = {std::sin(theta), std::cos(theta), 0}, .irradiance = {2, 2, 2},
                         .angular_diameter_deg = 0.5f});
  const RenderSettings s{.width = 64, .height = 64, .spp = 4, .max_depth = 1};  // direct light only
  const Camera cam{.position = {0, 6, 0.01f}, .look_at = {0, 0, 0}, .up = {0, 0, -1}, .fov_deg = 60};
  const Image img = r.render(cam, lights, s, 0);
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
    return r.render({.position = {0, 1, 3}}, lights, {.width = 40, .height = 30, .spp = 4, .seed = 11}, 3);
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
  const Image before = r.render(cam, lights, s, 0);
  for (Vec3f& p : sphere.positions) p.x += 2;
  r.update_mesh(id, sphere.positions, sphere.normals);
  r.commit();
  const Image after = r.render(cam, lights, s, 0);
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
  EXPECT_THROW(r.render({}, {}, {}, 0), std::logic_error);  // not committed
}

}  // namespace
}  // namespace finray::render
