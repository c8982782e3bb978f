#include "renderer/ray_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "render_fixtures.h"

namespace finray::render {
namespace {

// A batch traced as one coherent stream answers every ray as the single-ray
// query does: the same hit or miss, the same triangle, the same distance and
// barycentrics up to rounding. The batch holds camera-like rays across a
// sphere's silhouette (hits and misses side by side), more than one of
// Embree's batches long, and a few rays that point away.
TEST(RayScene, CoherentBatchAnswersAsSingleRays) {
  RayScene scene(1);
  const Mesh ball = testing::make_sphere({0, 0, 0}, 0.5f, 16);
  scene.add_mesh(ball.positions, ball.indices, /*deformable=*/false);
  const Mesh floor = testing::make_floor(-0.6f, 2);
  scene.add_mesh(floor.positions, floor.indices, false);
  scene.commit();
  std::vector<RayQuery> rays;
  const Vec3f eye{0, 0.3f, 2};
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 17; ++x) {
      const Vec3f dir = normalize(Vec3f{-0.4f + 0.05f * float(x), 0.25f - 0.08f * float(y), -1});
      rays.push_back({eye, dir, 0.0f, std::numeric_limits<float>::infinity(), 0.0f});
    }
  rays.push_back({eye, {0, 1, 0}, 0.0f, std::numeric_limits<float>::infinity(), 0.0f});
  rays.push_back({eye, {0, 0, -1}, 0.0f, 1.0f, 0.0f});  // stops short of the ball
  std::vector<Hit> hits(rays.size());
  auto found = std::make_unique<bool[]>(rays.size());
  scene.intersect_coherent(rays, hits, {found.get(), rays.size()});
  int hit_count = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit single;
    const bool expect = scene.intersect(rays[i].origin, rays[i].dir, rays[i].tmin, rays[i].tmax, rays[i].time, single);
    ASSERT_EQ(found[i], expect) << i;
    if (!expect) continue;
    ++hit_count;
    EXPECT_EQ(hits[i].geometry, single.geometry) << i;
    EXPECT_EQ(hits[i].primitive, single.primitive) << i;
    EXPECT_NEAR(hits[i].t, single.t, 1e-5f) << i;
    EXPECT_NEAR(hits[i].u, single.u, 1e-4f) << i;
    EXPECT_NEAR(hits[i].v, single.v, 1e-4f) << i;
    EXPECT_NEAR(dot(normalize(hits[i].ng), normalize(single.ng)), 1.0f, 1e-5f) << i;
  }
  EXPECT_GT(hit_count, 40);
  EXPECT_LT(hit_count, int(rays.size()) - 2);
  std::vector<Hit> too_few(1);
  EXPECT_THROW(scene.intersect_coherent(rays, too_few, {found.get(), rays.size()}), std::invalid_argument);
}

}  // namespace
}  // namespace finray::render
