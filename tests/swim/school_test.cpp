#include "swim/school.h"

#include "fish/species.h"
#include "swim/school_space.h"
#include "swim/school_swim.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>

namespace finray::swim {
namespace {

// A school of n fish of length 1 m (radius 0.1 m, a tuna's half-width with
// its tail's sway), started in a box that gives each about 1.5 BL³.
SchoolSpec cruising_school(int n, double length = 1) {
  SchoolSpec s;
  s.bodies.assign(std::size_t(n), {length, 0.12 * length});
  const double side = std::cbrt(1.5 * n) * length;
  s.start.size = {side, side * 0.5, side};
  s.seed = 7;
  return s;
}

double angle_between(Vec3f a, Vec3f b) { return std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0)); }

TEST(School, SameSeedSameSchoolWhateverTheThreadCount) {
  const SchoolSpec spec = cruising_school(150);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return simulate_school(spec, 1.0);
  };
  const SchoolTracks one = run(1), four = run(4);
  ASSERT_EQ(one.steps(), four.steps());
  for (std::size_t step = 0; step < one.steps(); ++step)
    ASSERT_EQ(0, std::memcmp(one.step_samples(step).data(), four.step_samples(step).data(),
                             one.fish_count() * sizeof(SchoolFish)))
        << "step " << step;
  SchoolSpec other = spec;
  other.seed = 8;
  const SchoolTracks changed = simulate_school(other, 1.0);
  EXPECT_NE(0, std::memcmp(one.step_samples(0).data(), changed.step_samples(0).data(),
                           one.fish_count() * sizeof(SchoolFish)));
}

TEST(School, ACruisingSchoolIsPolarisedSpacedAsRealSchoolsAndNeverInterpenetrates) {
  const SchoolSpec spec = cruising_school(300);
  const SchoolTracks tracks = simulate_school(spec, 4.0);
  double worst_gap = std::numeric_limits<double>::infinity();
  for (std::size_t step = 0; step < tracks.steps(); ++step)
    worst_gap = std::min(worst_gap, school_stats(spec, tracks, step).capsule_gap_min);
  const SchoolStats end = school_stats(spec, tracks, tracks.steps() - 1);
  EXPECT_GT(end.polarisation, 0.9);
  // Pitcher & Partridge 1979: 0.7-1.4 BL³ of water per fish, about 0.5-1.2 BL between neighbours.
  EXPECT_GT(end.nearest_mean_bl, 0.5);
  EXPECT_LT(end.nearest_mean_bl, 1.2);
  // Capsules may touch by a few millimetres within a step, never more.
  EXPECT_GT(worst_gap, -0.01) << "capsules overlap";
  EXPECT_NEAR(end.mean_speed, spec.behaviour.speed, 0.15 * spec.behaviour.speed);
  EXPECT_GT(end.group_speed, 0.8 * end.mean_speed);
}

TEST(School, HeadingsTurnNoFasterThanTheTurnRateAndStayNearLevel) {
  SchoolSpec spec = cruising_school(100);
  spec.behaviour.turn_rate_deg = 60;
  spec.behaviour.max_pitch_deg = 20;
  const SchoolTracks tracks = simulate_school(spec, 2.0);
  const double max_turn = 60 * std::numbers::pi / 180 * spec.step;
  for (std::size_t step = 1; step < tracks.steps(); ++step)
    for (std::size_t i = 0; i < tracks.fish_count(); ++i) {
      const SchoolFish &a = tracks.at(i, step - 1), &b = tracks.at(i, step);
      ASSERT_LE(angle_between(a.heading, b.heading), max_turn + 1e-5);
      ASSERT_LE(std::abs(std::asin(b.heading.y)), 20 * std::numbers::pi / 180 + 1e-5);
    }
}

TEST(School, ANarrowOrientationZoneMakesASwarmNotASchool) {
  SchoolSpec spec = cruising_school(200);
  spec.behaviour.orientation = spec.behaviour.repulsion;  // Couzin's swarm: no alignment
  spec.start.heading_spread_deg = 180;
  spec.behaviour.noise_deg = 20;
  const SchoolTracks tracks = simulate_school(spec, 2.0);
  EXPECT_LT(school_stats(spec, tracks, tracks.steps() - 1).polarisation, 0.5);
}

// A mill's polarisation after 4 s varies from seed to seed (0.13 to 0.52
// over ten seeds): the mean over four is asked for, not one seed's.
TEST(School, AMillingSchoolCirclesItsCentre) {
  SchoolSpec spec = cruising_school(200);
  spec.start.shape = SchoolShape::ring;
  spec.start.size = {8, 1.5, 0};
  spec.mill.push_back({.centre = {0, 0, 0}, .radius = 4, .strength = 0.6});
  double milling = 0, polarisation = 0;
  for (const std::uint64_t seed : {1, 2, 3, 4}) {
    spec.seed = seed;
    const SchoolTracks tracks = simulate_school(spec, 4.0);
    const SchoolStats end = school_stats(spec, tracks, tracks.steps() - 1);
    EXPECT_GT(end.milling, 0.6) << "seed " << seed;
    milling += end.milling / 4, polarisation += end.polarisation / 4;
  }
  EXPECT_GT(milling, 0.7);
  EXPECT_LT(polarisation, 0.4);
}

TEST(School, FishFleeAPredatorAndRegroupAfterIt) {
  SchoolSpec spec = cruising_school(200);
  spec.warmup = 4;
  // The school swims toward -x at 1.2 m/s; the predator crosses its path from the side.
  SchoolObstacle predator;
  predator.path = {{-2, 0, 12}, {-2, 0, -12}};
  predator.speed = 4;
  predator.radius = 0.5;
  predator.predator = true;
  spec.obstacles.push_back(predator);
  const SchoolTracks tracks = simulate_school(spec, 6.0);
  double closest = std::numeric_limits<double>::infinity();
  double fastest = 0;
  for (std::size_t step = 0; step < tracks.steps(); ++step) {
    const Vec3d p = predator.position(tracks.time_of(step));
    for (const SchoolFish& f : tracks.step_samples(step)) {
      closest = std::min(closest, distance(to_double(f.position), p));
      fastest = std::max(fastest, double(f.speed));
    }
  }
  EXPECT_GT(closest, predator.radius) << "a fish swam into the predator";
  EXPECT_GT(fastest, 2.5) << "nobody fled";
  EXPECT_GT(school_stats(spec, tracks, tracks.steps() - 1).polarisation, 0.8) << "the school did not regroup";
}

// An obstacle drawn as a fish gets a track of its own after the school's:
// where the obstacle is, heading along its path at its speed; the school's
// tracks and stats are as they were.
TEST(School, AnObstacleTrackFollowsItsPathAfterTheSchoolsFish) {
  SchoolSpec spec = cruising_school(30);
  spec.warmup = 0.5;
  SchoolObstacle predator;
  predator.path = {{-3, 0, 4}, {-3, 0, -4}, {3, 0, -4}};
  predator.speed = 2;
  predator.predator = true;
  spec.obstacles.push_back(predator);
  const SchoolTracks tracks = simulate_school(spec, 5.0);
  const std::size_t drawn[] = {0};
  const SchoolTracks with = with_obstacle_tracks(spec, tracks, drawn);
  ASSERT_EQ(with.fish_count(), 31u);
  ASSERT_EQ(with.steps(), tracks.steps());
  for (std::size_t step = 0; step < with.steps(); ++step) {
    ASSERT_EQ(0,
              std::memcmp(with.step_samples(step).data(), tracks.step_samples(step).data(), 30 * sizeof(SchoolFish)));
    const double t = with.time_of(step);
    const SchoolFish& p = with.at(30, step);
    EXPECT_LT(distance(to_double(p.position), predator.position(t)), 1e-5) << t;
    EXPECT_NEAR(length(p.heading), 1.0, 1e-5);
    if (t > 0.1 && t < 3.9) {  // the first leg: toward -z at 2 m/s
      EXPECT_NEAR(p.heading.z, -1.0, 1e-5) << t;
    }
    if (t > 4.1 && t < 6.9) {  // the second: toward +x
      EXPECT_NEAR(p.heading.x, 1.0, 1e-5) << t;
      EXPECT_NEAR(p.speed, 2.0, 1e-4) << t;
    }
  }
  const SchoolStats a = school_stats(spec, tracks, 20), b = school_stats(spec, with, 20);
  EXPECT_EQ(a.polarisation, b.polarisation);
  EXPECT_EQ(a.nearest_min_bl, b.nearest_min_bl);
}

TEST(School, StatsNearestNeighbourAgreesWithAllPairs) {
  const SchoolSpec spec = cruising_school(120);
  const SchoolTracks tracks = simulate_school(spec, 0.5);
  const std::size_t last = tracks.steps() - 1;
  const SchoolStats s = school_stats(spec, tracks, last);
  double mean = 0, gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < tracks.fish_count(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    Vec3d a0, a1, b0, b1;
    capsule_ends(tracks.at(i, last), spec.bodies[i], a0, a1);
    for (std::size_t j = 0; j < tracks.fish_count(); ++j) {
      if (j == i) continue;
      nearest = std::min(nearest, double(distance(tracks.at(i, last).position, tracks.at(j, last).position)));
      capsule_ends(tracks.at(j, last), spec.bodies[j], b0, b1);
      gap = std::min(gap, segment_distance(a0, a1, b0, b1) - spec.bodies[i].radius - spec.bodies[j].radius);
    }
    mean += nearest / tracks.fish_count();
  }
  EXPECT_NEAR(s.nearest_mean_bl, mean, 1e-5);
  EXPECT_NEAR(s.capsule_gap_min, gap, 1e-9);
}

TEST(School, SegmentDistanceMatchesKnownCases) {
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), 1, 1e-12);       // parallel
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {0.5, 2, -1}, {0.5, 2, 1}), 2, 1e-12);  // crossed
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {4, 0, 0}), 2, 1e-12);       // in line
  EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 0}, {1, 1, 0}, {1, -1, 0}), 1, 1e-12);      // a point
}

// The float lanes' closest points (school_space.h, for the bodies' pushes)
// give the scalar one's distance between two segments, over random pairs:
// crossing, skew, and parallel or nearly so, as fish in a school are. Floats
// cannot tell apart from parallel two segments less than about 3e-4 rad
// apart, which the lanes then take as parallel: their distance may be off
// by that angle times the length, 2e-4 m for these 0.76 m axes.
TEST(School, LanesClosestPointsGiveTheScalarDistance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3d d1 = Vec3d{0.76, 0, 0} + Vec3d{u(rng), u(rng), u(rng)} * 0.2;
    float bx[4], by[4], bz[4], ex[4], ey[4], ez[4];
    Vec3d b0[4], b1[4];
    for (int l = 0; l < 4; ++l) {
      const double bend = trial % 3 == 0 ? 1e-4 : 0.5;  // a third of them (nearly) parallel
      b0[l] = Vec3d{u(rng), u(rng), u(rng)} * 1.2;
      b1[l] = b0[l] + (trial % 3 == 0 ? d1 : Vec3d{0.76, 0, 0}) + Vec3d{u(rng), u(rng), u(rng)} * bend;
      bx[l] = float(b0[l].x), by[l] = float(b0[l].y), bz[l] = float(b0[l].z);
      ex[l] = float(b1[l].x - b0[l].x), ey[l] = float(b1[l].y - b0[l].y), ez[l] = float(b1[l].z - b0[l].z);
    }
    using namespace lanes;
    Floats s, t;
    school_space::closest_parameters(to_float(d1), {load(bx), load(by), load(bz)}, {load(ex), load(ey), load(ez)}, s,
                                     t);
    for (int l = 0; l < 4; ++l) {
      ASSERT_TRUE(s[l] >= 0 && s[l] <= 1 && t[l] >= 0 && t[l] <= 1) << s[l] << " " << t[l];
      const double lanes_distance = distance(d1 * double(s[l]), lerp(b0[l], b1[l], double(t[l])));
      ASSERT_NEAR(lanes_distance, segment_distance({}, d1, b0[l], b1[l]), trial % 3 == 0 ? 2e-4 : 1e-5)
          << trial << " lane " << l;
    }
  }
}

TEST(School, BadSpecsAreRejected) {
  SchoolSpec none;
  EXPECT_THROW(simulate_school(none, 1), std::invalid_argument);
  SchoolSpec inside = cruising_school(10);
  inside.behaviour.orientation = 0.1;
  EXPECT_THROW(simulate_school(inside, 1), std::invalid_argument);
}

Rig school_tuna() {
  fish::FishModel model = fish::find_species("tuna")->make({1.0f, 48, 16});
  RigSpec spec;
  spec.control_points = 9;
  spec.swim.gait = gait_preset(SwimMode::thunniform);
  spec.swim.gait.wave.frequency = frequency_for_speed(spec.swim.gait, 1);
  std::vector<fish::FinAxis> fins = model.fins;
  return make_rig(std::move(model), std::move(fins), spec);
}

// Tracks of one fish swimming at `speed` m/s along a circle of radius R
// about the origin (R = 0: straight along -x), counter-clockwise from above.
SchoolTracks circling(double speed, double R, double seconds) {
  const double dt = 1.0 / 48;
  SchoolTracks t(1, -2.0, dt);
  for (double time = -2.0; time <= seconds + 1e-9; time += dt) {
    SchoolFish f;
    if (R > 0) {
      const double a = speed * (time + 2) / R;
      f.position = to_float(Vec3d{R * std::cos(a), 0, -R * std::sin(a)});
      f.heading = to_float(Vec3d{-std::sin(a), 0, -std::cos(a)});
    } else {
      f.position = to_float(Vec3d{-speed * time, 0, 0});
      f.heading = {-1, 0, 0};
    }
    f.speed = float(speed), f.distance = float(speed * (time + 2));
    t.append({&f, 1});
  }
  return t;
}

TEST(SchoolSwim, AFishIsPosedWhereItsTrackIsAtItsOwnSizeAlongItsHeading) {
  const Rig rig = school_tuna();
  const SchoolTracks straight = circling(1.2, 0, 2);
  for (double scale : {1.0, 0.5}) {
    FishPose pose;
    pose_school_fish(rig, straight, {0, scale, 0}, 1.0, pose);
    const Bounds3f b = compute_bounds(pose.positions);
    const Vec3f middle = straight.at_time(0, 1.0).position;
    EXPECT_NEAR(b.hi.x - b.lo.x, scale * rig.model.length, 0.04 * scale);  // along the heading, the whole length
    EXPECT_NEAR(0.5f * (b.hi.x + b.lo.x), middle.x, 0.03 * scale);         // centred on the track
    EXPECT_LT(b.hi.z - b.lo.z, 0.45 * scale);                              // narrow across it, tail beat included
  }
}

TEST(SchoolSwim, ABodyBendsIntoItsTurnAndItsTailBeatsWithItsSpeed) {
  const Rig rig = school_tuna();
  // On a circle of 1.5 body lengths the body's snout and tail lie on the circle, its middle too.
  const SchoolTracks turning = circling(1.0, 1.5, 2);
  FishPose pose;
  pose_school_fish(rig, turning, {0, 1, 0}, 1.0, pose);
  double worst = 0;
  for (const Vec3d& p : pose.axis.points) worst = std::max(worst, std::abs(std::hypot(p.x, p.z) - 1.5));
  EXPECT_LT(worst, 0.12) << "the body axis leaves the track";
  // Twice the speed: twice the phase swum in the same time (Strouhal).
  const SchoolTracks slow = circling(0.6, 0, 2), fast = circling(1.2, 0, 2);
  const SchoolSwimmer fish{0, 1, 0.3};
  const double slow_phase = school_state(rig, slow, fish, 1).phase - school_state(rig, slow, fish, 0).phase;
  const double fast_phase = school_state(rig, fast, fish, 1).phase - school_state(rig, fast, fish, 0).phase;
  EXPECT_NEAR(fast_phase, 2 * slow_phase, 1e-3 * slow_phase);
  EXPECT_NEAR(slow_phase, 2 * std::numbers::pi * frequency_for_speed(rig.spec.swim.gait, 0.6), 1e-3);
  EXPECT_NEAR(school_state(rig, fast, fish, 1).frequency, frequency_for_speed(rig.spec.swim.gait, 1.2), 1e-6);
}

TEST(SchoolSwim, TheCapsuleHoldsTheBody) {
  const Rig rig = school_tuna();
  const SchoolBody body = school_body(rig);
  EXPECT_DOUBLE_EQ(body.length, rig.model.length);
  EXPECT_GT(body.radius, 0.05);
  EXPECT_LT(body.radius, 0.25);
}

}  // namespace
}  // namespace finray::swim
