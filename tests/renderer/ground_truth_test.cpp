// What each pixel's centre sees, and its motion to another time, against
// answers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "renderer/renderer.h"
#include "renderer/render_fixtures.h"

namespace finray::render {
namespace {

using testing::looking_down;
using testing::make_floor;
using testing::make_sphere;

const RenderSettings kSize{.width = 64, .height = 48, .spp = 1};

std::size_t at(int x, int y) { return std::size_t(y) * std::size_t(kSize.width) + std::size_t(x); }

// A floor seen from above by a parallel camera 2 m tall: 24 pixels a metre.
// The floor moves 0.1 m along +x (the image's right) and 0.05 m along +z
// (the image's down): 2.4 and 1.2 pixels, everywhere it is seen.
TEST(GroundTruth, AFloorMovedUnderAParallelCameraMovesByItsDistanceInPixels) {
  Renderer r;
  r.set_materials({Material{}});
  const Mesh floor = make_floor(0, 10);
  const std::uint32_t id = r.add_mesh(floor, true);
  r.commit();
  const Camera camera = looking_down(2);
  const std::vector<SurfaceSeen> seen = r.surfaces_seen(camera, kSize);
  ASSERT_EQ(seen.size(), at(0, kSize.height));
  for (const SurfaceSeen& s : seen) {
    EXPECT_EQ(s.mesh, id);
    EXPECT_EQ(s.instance, kNoInstance);
    EXPECT_NEAR(s.distance, 3, 1e-3);  // the camera leans 1 mm off the vertical
  }
  SceneThen then{.camera = camera, .positions = {floor.positions}};
  for (Vec3f& p : then.positions[id]) p += Vec3f{0.1f, 0, 0.05f};
  for (const Vec2f m : r.motion_to(seen, camera, then, kSize)) {
    EXPECT_NEAR(m.x, 2.4f, 1e-3);
    EXPECT_NEAR(m.y, 1.2f, 1e-3);
  }
  // Nothing moves: no motion.
  for (const Vec2f m : r.motion_to(seen, camera, {.camera = camera}, kSize)) {
    EXPECT_EQ(m.x, 0);
    EXPECT_EQ(m.y, 0);
  }
}

// A pinhole camera moved 0.1 m sideways (and its target with it): the
// sphere's nearest point, 2.5 m away, moves against the camera by
// 0.1 / 2.5 / tan(fov / 2) of half the image's height; the open sky, points
// at infinity, does not move at all.
TEST(GroundTruth, ACameraMovedSidewaysMovesNearThingsMoreThanFarOnes) {
  Renderer r;
  r.set_materials({Material{}});
  r.add_mesh(make_sphere({0, 0, 0}, 0.5f, 48), false);
  r.commit();
  const Camera now{.position = {0, 0, 3}, .look_at = {0, 0, 0}, .fov_deg = 30};
  Camera moved = now;
  moved.position.x += 0.1f, moved.look_at.x += 0.1f;
  const std::vector<SurfaceSeen> seen = r.surfaces_seen(now, kSize);
  const std::vector<Vec2f> m = r.motion_to(seen, now, {.camera = moved}, kSize);
  const float expected = -0.1f / 2.5f / std::tan(15 * kPi / 180) * 24;
  // The pixels beside the centre see the sphere at 2.5 m within 0.1 %.
  ASSERT_NE(seen[at(32, 24)].mesh, kNoMesh);
  EXPECT_NEAR(seen[at(32, 24)].distance, 2.5f, 2e-3);
  EXPECT_NEAR(m[at(32, 24)].x, expected, 0.01);
  EXPECT_NEAR(m[at(32, 24)].y, 0, 1e-3);
  EXPECT_EQ(seen[at(1, 1)].mesh, kNoMesh);
  EXPECT_NEAR(m[at(1, 1)].x, 0, 1e-3);
  EXPECT_NEAR(m[at(1, 1)].y, 0, 1e-3);
  // Turned 2 degrees to the left (its target moved): the sky moves right by
  // the change of tan across the image.
  Camera turned = now;
  turned.look_at = now.position + Vec3f{-std::sin(2 * kPi / 180), 0, -std::cos(2 * kPi / 180)} * 3;
  const std::vector<Vec2f> t = r.motion_to(seen, now, {.camera = turned}, kSize);
  EXPECT_NEAR(t[at(32, 1)].x, std::tan(2 * kPi / 180) / std::tan(15 * kPi / 180) * 24, 0.05);
}

// A school's fish is an instance: its placement then moves what it shows.
TEST(GroundTruth, AnInstanceMovesWithItsPlacementThen) {
  Renderer r;
  r.set_materials({Material{}});
  const std::uint32_t mesh = r.add_instanced_mesh(make_floor(0, 0.3f), false);
  Instance left, right;
  left.placement.mesh = right.placement.mesh = mesh;
  left.placement.open.offset = {-0.5f, 0, 0}, right.placement.open.offset = {0.5f, 0, 0};
  r.set_instances({left, right});
  r.commit();
  const Camera camera = looking_down(2);
  const std::vector<SurfaceSeen> seen = r.surfaces_seen(camera, kSize);
  // 24 pixels a metre about the centre (32, 24): x = -0.5 m is pixel 20, 0.5 m pixel 44.
  // (Pixel 43, off the quad's diagonal: the rays that run exactly along the
  // edge between an instanced quad's triangles can pass between them, as
  // Embree's quads are not watertight outside its robust mode.)
  EXPECT_EQ(seen[at(20, 24)].instance, 0u);
  EXPECT_EQ(seen[at(43, 24)].instance, 1u);
  EXPECT_EQ(seen[at(32, 24)].mesh, kNoMesh);
  EXPECT_EQ(seen[at(20, 24)].mesh, mesh);
  SceneThen then{.camera = camera, .placements = {left.placement.open, right.placement.open}};
  then.placements[1].offset.z -= 0.25f;  // up the image by 6 pixels
  const std::vector<Vec2f> m = r.motion_to(seen, camera, then, kSize);
  EXPECT_NEAR(m[at(20, 24)].x, 0, 1e-4);
  EXPECT_NEAR(m[at(20, 24)].y, 0, 1e-4);
  EXPECT_NEAR(m[at(43, 24)].x, 0, 1e-4);
  EXPECT_NEAR(m[at(43, 24)].y, -6, 1e-3);
  // A parallel camera has no motion for what it does not see.
  EXPECT_TRUE(std::isnan(m[at(32, 24)].x));
}

}  // namespace
}  // namespace finray::render
