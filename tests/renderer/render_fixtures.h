// Small analytic scenes for the renderer tests.
#pragma once

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>

#include "core/mesh.h"
#include "renderer/renderer.h"
#include "renderer/scene.h"

namespace finray::render::testing {

inline Mesh make_sphere(Vec3f centre, float radius, int rings, std::uint32_t material = 0) {
  Mesh m = make_uv_sphere(centre, radius, rings, 0);
  m.parts = {{"sphere", material}};
  return m;
}

// Square in the plane y = height, facing +y, side 2 * half; u runs along +x
// and v along +z, from 0 to 1 across it.
inline Mesh make_floor(float height, float half, std::uint32_t material = 0) {
  Mesh m;
  m.positions = {{-half, height, -half}, {half, height, -half}, {half, height, half}, {-half, height, half}};
  m.normals.assign(4, {0, 1, 0});
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  m.triangle_part = {0, 0};
  m.parts = {{"floor", material}};
  return m;
}

// An orthographic camera at height y looking straight down at the origin,
// `span` metres of the world tall, its image's up along -z.
inline Camera looking_down(float span, float y = 3) {
  return {.position = {0, y, 0.001f},
          .look_at = {0, 0, 0},
          .up = {0, 0, -1},
          .projection = Projection::orthographic,
          .ortho_height = span};
}

// A grey Lambertian material of this albedo, with no specular layer.
inline Material lambert(float albedo) {
  Material m;
  m.base_color = {albedo, albedo, albedo};
  m.specular = 0;
  return m;
}

// A renderer holding one sphere at the origin, committed.
inline std::unique_ptr<Renderer> one_sphere(const Material& m, float radius, int rings) {
  auto r = std::make_unique<Renderer>();
  r->set_materials({m});
  r->add_mesh(make_sphere({0, 0, 0}, radius, rings), false);
  r->commit();
  return r;
}

// A sky of one radiance all round.
inline Lights uniform_sky(float radiance) {
  Lights lights;
  lights.sky = {{radiance, radiance, radiance}, {radiance, radiance, radiance}, {radiance, radiance, radiance}};
  return lights;
}

inline double mean_of(const Image& img, int channel = 1) {
  double sum = 0;
  for (const Vec3f& p : img.pixels) sum += p[channel];
  return sum / double(img.pixels.size());
}

// `render()`, an image, is the same pixel for pixel on one thread as on every core.
template <class Render>
void expect_same_on_one_thread(Render render) {
  const Image many = render();
  Image one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = render();
  }
  ASSERT_EQ(one.pixels.size(), many.pixels.size());
  for (std::size_t i = 0; i < one.pixels.size(); ++i) ASSERT_EQ(one.pixels[i], many.pixels[i]) << "pixel " << i;
}

}  // namespace finray::render::testing
