#include "swim/school_swim.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace finray::swim {

Vec3d body_middle(const Rig& rig) { return to_double(rig.model.axis_start + rig.model.axis_end) * 0.5; }

SwimState school_state(const Rig& rig, const SchoolTracks& tracks, const SchoolSwimmer& fish, double time) {
  const GaitPreset& gait = rig.spec.swim.gait;
  const SchoolFish now = tracks.at_time(fish.track, time);
  const double length = rig.model.length * fish.scale;
  // f = St U / A_pp is proportional to the speed: the phase grows with the body lengths swum.
  const double phase = fish.phase + 2 * std::numbers::pi * frequency_for_speed(gait, 1) * now.distance / length;
  SwimState s = steady_state(rig.spec.swim, phase);
  s.time = time;
  s.speed = now.speed / length;
  s.frequency = frequency_for_speed(gait, s.speed);
  s.wave.gain_from = s.wave.gain_to = body_recruitment(gait, s.speed);
  return s;
}

void pose_school_fish(const Rig& rig, const SchoolTracks& tracks, const SchoolSwimmer& fish, double time,
                      FishPose& pose, bool on_track) {
  // The body is laid along its track's points out to 0.75 of its length
  // each way from its middle (past its head and tail, which lie 0.5 away),
  // 0.08 of a length apart (about 12 points under the body); our choice.
  constexpr double kTrackSpacing = 0.08, kTrackReach = 0.75;
  const double length = rig.model.length * fish.scale, spacing = kTrackSpacing * length, reach = kTrackReach * length;
  const SchoolFish now = tracks.at_time(fish.track, time);
  const Vec3d middle = to_double(now.position);
  // The track's points around the moment, about `spacing` apart, out to `reach` behind and ahead.
  const long steps = long(tracks.steps());
  const long here = std::clamp(long(std::floor((time - tracks.time_of(0)) / tracks.step())), 0l, steps - 1);
  auto gather = [&](long from, long by) {
    std::vector<Vec3d> out;
    Vec3d last = middle;
    double swum = 0;
    for (long k = from; k >= 0 && k < steps && swum < reach; k += by) {
      const Vec3d p = to_double(tracks.at(fish.track, std::size_t(k)).position);
      const double d = distance(p, last);
      if (d < spacing) continue;
      out.push_back(p), swum += d, last = p;
    }
    return out;
  };
  std::vector<Vec3d> behind = gather(here, -1), ahead = gather(here + 1, 1);
  if (behind.empty()) behind.push_back(middle - to_double(now.heading) * spacing);  // a fish that has not moved
  if (ahead.empty()) ahead.push_back(middle + to_double(now.heading) * spacing);
  std::vector<Vec3d> knots(behind.rbegin(), behind.rend());
  const std::size_t centre = knots.size();
  knots.push_back(middle);
  knots.insert(knots.end(), ahead.begin(), ahead.end());
  // Posed at the rig's size along the track shrunk by the fish's scale, then grown back.
  for (Vec3d& k : knots) k = k / fish.scale;
  const SwimPath path(std::move(knots), false);
  const Vec3d front = rig.rest_axis.points.front();
  const double middle_behind_front =
      dot(body_middle(rig) - front, normalize(to_double(rig.model.axis_end - rig.model.axis_start)));
  const SwimState state = school_state(rig, tracks, fish, time);
  std::vector<Vec3d> points = axis_on_path(rig, state, &path, path.point_distance(centre) + middle_behind_front);
  if (on_track) {  // the spine's middle, at its rest parameter, moved onto the track
    const double t = distance(front, body_middle(rig)) / distance(front, rig.rest_axis.points.back());
    const Vec3d shift = middle / fish.scale - deform::eval_curve(rig.rest_axis.basis, points, t).position;
    for (Vec3d& p : points) p += shift;
  }
  pose_into(rig, state, std::move(points), pose);
  if (fish.scale != 1)
    for (Vec3f& p : pose.positions) p = p * float(fish.scale);
}

SchoolBody school_body(const Rig& rig) {
  std::vector<float> off;
  off.reserve(rig.binding.vertices.size());
  for (const deform::BoundVertex& b : rig.binding.vertices) off.push_back(std::hypot(b.u, b.v));
  float radius = 0;
  if (!off.empty()) {
    const auto p95 = off.begin() + std::ptrdiff_t(0.95 * double(off.size() - 1));
    std::nth_element(off.begin(), p95, off.end());
    radius = *p95;
  }
  return {rig.model.length, radius + 0.5 * rig.spec.swim.gait.wave.tail_amplitude * rig.model.length};
}

}  // namespace finray::swim
