// Renders whose exact answer is known (pbrt's integrator-test practice).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using namespace testing;  // render_fixtures.h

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
  expect_same_on_one_thread(render);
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
  expect_same_on_one_thread(render);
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
