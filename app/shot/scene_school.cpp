#include "app/shot/scene_school.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "app/shot/scene_fish.h"
#include "swim/track.h"

namespace finray::app {
namespace {

// Each kind's count from its share: the largest remainders get the fish left over.
std::vector<int> kind_counts(const SchoolDesc& d) {
  if (d.kinds.empty()) return {d.count};
  double total = 0;
  for (const SchoolKind& k : d.kinds) total += k.share;
  std::vector<int> counts;
  std::vector<std::pair<double, std::size_t>> rest;
  int given = 0;
  for (std::size_t i = 0; i < d.kinds.size(); ++i) {
    const double exact = d.count * d.kinds[i].share / total;
    counts.push_back(int(std::floor(exact)));
    given += counts.back();
    rest.push_back({-(exact - std::floor(exact)), i});
  }
  std::sort(rest.begin(), rest.end());
  for (int i = 0; given < d.count; ++i, ++given) ++counts[rest[std::size_t(i) % rest.size()].second];
  return counts;
}

}  // namespace

SceneSchool make_scene_school(const Scene& scene, const swim::Rig& fish) {
  const SchoolDesc& d = *scene.school;
  SceneSchool s;
  if (d.kinds.empty()) s.rigs.push_back(fish), s.names.push_back(fish_name(scene.fish));
  for (const SchoolKind& k : d.kinds) s.rigs.push_back(make_scene_fish(k.fish).rig), s.names.push_back(fish_name(k.fish));
  const std::vector<int> counts = kind_counts(d);
  for (std::size_t k = 0; k < counts.size(); ++k) s.kind.insert(s.kind.end(), std::size_t(counts[k]), k);
  std::mt19937_64 rng(d.spec.seed);
  std::shuffle(s.kind.begin(), s.kind.end(), rng);  // the kinds mixed through the school
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 2 * std::numbers::pi);
  s.spec = d.spec;
  std::vector<swim::SchoolBody> kind_body;  // each kind's capsule, at its rig's size
  for (const swim::Rig& rig : s.rigs) kind_body.push_back(swim::school_body(rig));
  for (std::size_t i = 0; i < s.kind.size(); ++i) {
    const double scale = std::clamp(1 + d.length_spread * normal(rng), 0.5, 1.5);
    s.swimmers.push_back({i, scale, uniform(rng)});
    Vec3f tint;
    for (int c = 0; c < 3; ++c) tint[c] = float(std::clamp(1 + d.colour_spread * normal(rng), 0.5, 1.5));
    s.tints.push_back(tint);
    swim::SchoolBody body = kind_body[s.kind[i]];
    body.length *= scale, body.radius *= scale;
    s.spec.bodies.push_back(body);
  }
  s.spec.step = 1 / (2 * scene.frame_rate);  // two steps a frame
  const double end = (scene.frame_count + 1) / scene.frame_rate;
  if (d.track) {  // swum as tracked, from a frame's shutter before the first
    std::vector<swim::TrackReport> reports;
    s.tracks = swim::trajectory_tracks(d.tracked, -1 / scene.frame_rate, end, s.spec.step, d.track->options, reports);
    s.tracked = true;
    return s;
  }
  s.tracks = swim::simulate_school(s.spec, end);
  // Obstacles drawn as fish: a kind each, untinted, on tracks of their own.
  std::vector<std::size_t> drawn;
  for (std::size_t o = 0; o < d.obstacle_fish.size(); ++o) {
    if (!d.obstacle_fish[o]) continue;
    drawn.push_back(o);
    s.rigs.push_back(make_scene_fish(*d.obstacle_fish[o]).rig);
    s.names.push_back(fish_name(*d.obstacle_fish[o]));
    s.kind.push_back(s.rigs.size() - 1);
    s.swimmers.push_back({s.kind.size() - 1, 1.0, uniform(rng)});
    s.tints.push_back({1, 1, 1});
  }
  if (!drawn.empty()) s.tracks = swim::with_obstacle_tracks(s.spec, s.tracks, drawn);
  return s;
}

void pose_school_fish(const SceneSchool& school, std::size_t i, double time, swim::FishPose& pose) {
  swim::pose_school_fish(school.rigs[school.kind[i]], school.tracks, school.swimmers[i], time, pose, school.tracked);
}

Vec3f school_centre(const SceneSchool& school, double time) {
  Vec3d sum;
  for (std::size_t i = 0; i < school.schooling(); ++i) sum += to_double(school.tracks.at_time(i, time).position);
  return to_float(sum / double(school.schooling()));
}

render::Affine school_placement(const SceneSchool& school, std::size_t i, double time) {
  const swim::Rig& rig = school.rigs[school.kind[i]];
  const swim::SchoolFish f = school.tracks.at_time(i, time);
  const float scale = float(school.swimmers[i].scale);
  const Vec3f forward = f.heading, up = normalize(Vec3f{0, 1, 0} - forward * forward.y);
  // The rest fish heads -x: +x goes to the fish's back, +y to its up.
  const Vec3f x = -forward, y = up, z = cross(x, y);
  render::Affine a{x * scale, y * scale, z * scale, {}};
  a.offset = f.position - a.vector(to_float(swim::body_middle(rig)));
  return a;
}

int nearest_variant(const SceneSchool& school, std::size_t i, double time, int variants) {
  const swim::SwimState s = swim::school_state(school.rigs[school.kind[i]], school.tracks, school.swimmers[i], time);
  const double turns = s.phase / (2 * std::numbers::pi);
  return int(std::lround((turns - std::floor(turns)) * variants)) % variants;
}

}  // namespace finray::app
