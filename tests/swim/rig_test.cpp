#include "swim/rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>

#include "fish/species.h"
#include "swim/measure.h"
#include "swim/pose.h"

namespace finray::swim {
namespace {

// A coarse 1 m tuna rigged with its own fins.
Rig coarse(const RigSpec& spec = {}) {
  fish::FishModel model = fish::find_species("tuna")->make({1.0f, 48, 16});
  std::vector<fish::FinAxis> fins = model.fins;
  return make_rig(std::move(model), std::move(fins), spec);
}

// Lateral (z) excursion of the vertices near a station x, over a swim cycle.
double sweep_near(const Rig& rig, const std::vector<FishPose>& poses, float x) {
  double lo = 1e9, hi = -1e9;
  for (const FishPose& p : poses)
    for (std::size_t i = 0; i < p.positions.size(); ++i)
      if (std::abs(rig.model.mesh.positions[i].x - x) < 0.02f && std::abs(rig.model.mesh.positions[i].z) < 0.01f) {
        lo = std::min(lo, double(p.positions[i].z));
        hi = std::max(hi, double(p.positions[i].z));
      }
  return hi - lo;
}

// A pose buffer reused for another rig (a school's batches mix kinds) gives
// what a fresh one does: nothing of the first rig's fins stays in it.
TEST(Rig, APoseReusedForAnotherRigIsPosedAfresh) {
  const Rig tuna = coarse();
  const Rig other = make_rig(fish::find_species("horse_mackerel")->make({0.3f, 40, 16}),
                             fish::find_species("horse_mackerel")->make({0.3f, 40, 16}).fins, {});
  const SwimState state = steady_state(tuna.spec.swim, 0.3);
  FishPose reused;
  pose_into(tuna, state, reused);
  pose_into(other, steady_state(other.spec.swim, 0.3), reused);
  const FishPose fresh = pose_at(other, steady_state(other.spec.swim, 0.3));
  ASSERT_EQ(reused.positions.size(), fresh.positions.size());
  EXPECT_TRUE(std::equal(reused.positions.begin(), reused.positions.end(), fresh.positions.begin(),
                         [](Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }));
  pose_into(tuna, state, reused);  // and back
  const FishPose tuna_fresh = pose_at(tuna, state);
  EXPECT_TRUE(std::equal(reused.positions.begin(), reused.positions.end(), tuna_fresh.positions.begin(),
                         [](Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; }));
}

TEST(Rig, BindsEveryVertexInsideTheAxis) {
  const Rig rig = coarse();
  EXPECT_TRUE(rig.binding.outside.empty());
  EXPECT_EQ(rig.rest_axis.points.size(), 5u);
  EXPECT_NEAR(axis_length(rig.rest_axis), 1.02, 1e-6);  // snout lead 0.02 L + body 1 L (float model)
}

TEST(Rig, TailSweepsMoreThanHeadAndBodyKeepsItsLength) {
  const Rig rig = coarse();
  std::vector<FishPose> poses;
  for (int k = 0; k < 16; ++k) poses.push_back(pose_at_phase(rig, 2 * std::numbers::pi * k / 16));
  const double head = sweep_near(rig, poses, -0.45f), tail = sweep_near(rig, poses, 0.45f);
  EXPECT_GT(tail, 3 * head);
  EXPECT_GT(tail, 0.1);  // peak-to-peak ~0.2 L at the tail
  const double rest = axis_length(rig.rest_axis);
  for (const FishPose& p : poses) {
    for (std::size_t j = 0; j + 1 < p.axis.points.size(); ++j)
      EXPECT_NEAR(distance(p.axis.points[j], p.axis.points[j + 1]) /
                      distance(rig.rest_axis.points[j], rig.rest_axis.points[j + 1]),
                  1, 1e-6);
    EXPECT_LT(axis_length(p.axis) / rest, 1 + 1e-3);  // a curve is never longer than its kept polygon
  }
}

// Length of the body's dorsal ridge (the body vertices on the midplane above
// the spine, snout to peduncle), measured on the mesh itself.
double ridge_length(const Rig& rig, const std::vector<Vec3f>& positions) {
  const Mesh& m = rig.model.mesh;
  std::vector<std::pair<float, std::uint32_t>> ridge;
  for (std::size_t t = 0; t < m.triangle_part.size(); ++t)
    if (m.parts[m.triangle_part[t]].name == "body")
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = m.indices[3 * t + std::size_t(k)];
        if (std::abs(m.positions[i].z) < 1e-6f && m.positions[i].y > 0) ridge.emplace_back(m.positions[i].x, i);
      }
  std::sort(ridge.begin(), ridge.end());
  ridge.erase(std::unique(ridge.begin(), ridge.end()), ridge.end());
  double length = 0;
  for (std::size_t k = 1; k < ridge.size(); ++k)
    length += distance(positions[ridge[k].second], positions[ridge[k - 1].second]);
  return length;
}

// Issue 3: with arc-length preservation the tuna keeps its length within
// 0.5 % over a whole swim cycle, measured on the spine and on the mesh.
TEST(Rig, BodyLengthOverASwimCycleByPreservationMode) {
  double worst[3] = {0, 0, 0};
  const LengthPreservation modes[3] = {LengthPreservation::arc_length, LengthPreservation::control_edges,
                                       LengthPreservation::none};
  for (int m = 0; m < 3; ++m) {
    const Rig rig = coarse({.preserve_length = modes[m]});
    const double rest_ridge = ridge_length(rig, rig.model.mesh.positions);
    const auto edges = unique_edges(rig.model.mesh);
    for (int k = 0; k < 16; ++k) {
      const FishPose pose = pose_at_phase(rig, 2 * std::numbers::pi * k / 16);
      const PoseStats s = measure_pose(rig, pose, edges);
      const double spine = s.body_length / s.rest_body_length - 1;
      const double ridge = ridge_length(rig, pose.positions) / rest_ridge - 1;
      if (modes[m] != LengthPreservation::none) {
        EXPECT_LT(s.control_edge_error_max, 1e-6);
      }
      worst[m] = std::max({worst[m], std::abs(spine), std::abs(ridge)});
    }
  }
  EXPECT_LT(worst[0], 0.005);     // arc length: within 0.5 %
  EXPECT_GT(worst[1], worst[0]);  // the thesis' control edges alone: about 1 % short
  EXPECT_GT(worst[2], 0.01);      // no preservation: more than 1 % long
  std::printf("body length change, worst over a cycle: arc_length %.3f%%, control_edges %.3f%%, none %.3f%%\n",
              100 * worst[0], 100 * worst[1], 100 * worst[2]);
}

// docs/method.md §5: the fin deforms on its own axis, and its root, held by the
// fixed control points, moves exactly with the body: the fin never tears off.
TEST(Rig, PectoralFinsRowWithoutLeavingTheBody) {
  RigSpec rowing;
  rowing.swim.gait.fins.row_deg = 20;
  const Rig a = coarse(), b = coarse(rowing);
  ASSERT_EQ(b.fins.size(), 2u);
  EXPECT_TRUE(a.fins.empty());
  FishPose pose_b;  // reused across phases, as a render loop does
  for (int k = 0; k < 8; ++k) {
    const double phase = 2 * std::numbers::pi * k / 8;
    const FishPose pa = pose_at_phase(a, phase);
    pose_into(b, steady_state(b.spec.swim, phase), pose_b);
    for (const FinRig& fin : b.fins) {
      const double fin_length = distance(fin.axis.root, fin.axis.tip);
      std::size_t roots = 0;
      double tip_move = 0;
      for (std::size_t j = 0; j < fin.vertices.size(); ++j) {
        const std::uint32_t i = fin.vertices[j];
        const double d = distance(pa.positions[i], pose_b.positions[i]);
        if (fin.binding.vertices[j].station < 1e-3 * fin_length) {
          ++roots;
          EXPECT_LT(d, 1e-5) << fin.axis.part << " root vertex " << i << " moved off the body";
        }
        tip_move = std::max(tip_move, d);
      }
      EXPECT_GT(roots, 2u);
      // Away from the beat's zero crossings the tip is well away from where the still fin is.
      if (std::abs(std::sin(phase + std::numbers::pi / 2)) > 0.5) {
        EXPECT_GT(tip_move, 0.2 * fin_length * std::sin(20 * std::numbers::pi / 180));
      }
    }
    for (const Vec3f& p : pose_b.positions) ASSERT_TRUE(isfinite(p));
  }
}

// Issue 4: each preset's measured tail amplitude (the body's tail over a
// cycle, in the wave's plane: PoseStats::tail_offset) is within 5 % of the
// preset's, with the default length preservation (AxisWalk::reach_tail).
TEST(Rig, PresetTailAmplitudeIsMeasuredOnTheSwimmingBody) {
  for (int m = 0; m <= int(SwimMode::dorsoventral); ++m) {
    const GaitPreset g = gait_preset(SwimMode(m));
    RigSpec spec;
    spec.swim.gait = g;
    spec.swim.speed = std::max(1.0, g.recruit_to);  // fin swimmers' bodies join in above their transition
    const Rig rig = coarse(spec);
    const auto edges = unique_edges(rig.model.mesh);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 32; ++k) {
      const PoseStats s = measure_pose(rig, pose_at_phase(rig, 2 * std::numbers::pi * k / 32), edges);
      lo = std::min(lo, s.tail_offset), hi = std::max(hi, s.tail_offset);
    }
    EXPECT_NEAR(0.5 * (hi - lo), g.wave.tail_amplitude, 0.05 * g.wave.tail_amplitude) << "mode " << m;
  }
}

// docs/method.md Figs. 4.2/4.3: with the same motion of the outer control points,
// clustered root points let more of the fin deform than even spacing.
TEST(Rig, ClusteredRootPointsDeformMoreOfTheFin) {
  const Rig rig = coarse();
  const fish::FinAxis& axis = rig.model.fins.at(0);
  double fraction[2];
  for (int k = 0; k < 2; ++k) {
    const FinRig fin = make_fin_rig(rig.model.mesh, axis, {1, 0, 0}, k == 0 ? FinSpacing::clustered : FinSpacing::even);
    const deform::SampledAxis moved = deform::sample_axis_like(fin.rest_samples, row_fin(fin, 0.35));
    std::vector<Vec3f> p(fin.vertices.size());
    deform::deform_positions(moved, fin.binding, fin.rest_positions, p);
    const double length = distance(axis.root, axis.tip);
    std::size_t n = 0;
    for (std::size_t j = 0; j < p.size(); ++j) n += distance(p[j], fin.rest_positions[j]) > 0.01 * length;
    fraction[k] = double(n) / double(p.size());
  }
  std::printf("fin_deformed_fraction: clustered %.3f, even %.3f\n", fraction[0], fraction[1]);
  EXPECT_GT(fraction[0], fraction[1]);
}

TEST(Rig, PhaseAccumulatesPerFrame) {
  Swim swim;
  swim.gait.wave.frequency = 2;
  swim.frame_rate = 24;
  EXPECT_DOUBLE_EQ(swim_state(swim, 1, 0).phase, 0);
  EXPECT_NEAR(swim_state(swim, 1, 12).phase, 2 * std::numbers::pi, 1e-12);  // half a second at 2 Hz: one cycle
}

TEST(Rig, HeadingTurnsTheFish) {
  const Rig rig = coarse({.position = {1, 2, 3}, .heading_deg = 90});
  // Heading 90 turns the -x swimming direction to +z... the snout end of the axis.
  EXPECT_NEAR(rig.rest_axis.points.front().x, 1, 1e-5);
  EXPECT_NEAR(std::abs(rig.rest_axis.points.front().z - 3), 0.52, 1e-5);
  EXPECT_NEAR(rig.rest_axis.points.front().y, 2, 1e-6);
}

// Five control points cannot carry a wave of one body length (the spine
// measures 1.86 L): the check says so and finds how many can; a rig that
// carries its wave, and one whose tail alone beats, pass.
TEST(Rig, AxisTooCoarseForTheWaveIsFound) {
  const std::optional<WaveMismatch> coarse_axis = wave_not_carried(coarse());
  ASSERT_TRUE(coarse_axis);
  EXPECT_EQ(coarse_axis->asked, 1.0);
  EXPECT_GT(coarse_axis->measured, 1.5);
  EXPECT_EQ(coarse_axis->control_points, 5);
  ASSERT_GT(coarse_axis->enough, 5);
  RigSpec enough;
  enough.control_points = coarse_axis->enough;
  EXPECT_FALSE(wave_not_carried(coarse(enough)));
  RigSpec tail_alone;
  tail_alone.swim.gait = gait_preset(SwimMode::ostraciiform);
  EXPECT_FALSE(wave_not_carried(coarse(tail_alone)));
}

}  // namespace
}  // namespace finray::swim
