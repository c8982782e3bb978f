#include "swim/path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace finray::swim {
namespace {

constexpr int kSamplesPerSpan = 128;

// Centripetal Catmull-Rom (Barry-Goldman pyramid, alpha = 1/2) between p1 and p2.
Vec3d catmull_rom(Vec3d p0, Vec3d p1, Vec3d p2, Vec3d p3, double u) {
  auto knot = [](double t, Vec3d a, Vec3d b) { return t + std::sqrt(std::max(distance(a, b), 1e-12)); };
  const double t0 = 0, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
  const double t = t1 + (t2 - t1) * u;
  auto mix = [](Vec3d a, Vec3d b, double ta, double tb, double t) {
    return a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta));
  };
  const Vec3d a1 = mix(p0, p1, t0, t1, t), a2 = mix(p1, p2, t1, t2, t), a3 = mix(p2, p3, t2, t3, t);
  const Vec3d b1 = mix(a1, a2, t0, t2, t), b2 = mix(a2, a3, t1, t3, t);
  return mix(b1, b2, t1, t2, t);
}

}  // namespace

SwimPath::SwimPath(std::vector<Vec3d> p, bool closed) : closed_(closed) {
  if (p.size() < 2) throw std::invalid_argument("a path needs at least 2 points");
  if (closed && p.size() < 3) throw std::invalid_argument("a closed path needs at least 3 points");
  for (const Vec3d& q : p)
    if (!isfinite(q)) throw std::invalid_argument("a path point is not finite");
  const std::size_t n = p.size(), spans = closed ? n : n - 1;
  for (std::size_t i = 0; i < spans; ++i)
    if (distance(p[i], p[(i + 1) % n]) < 1e-9)
      throw std::invalid_argument("path points " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
                                  " are the same point");
  // Open ends get mirrored phantom points, so the curve ends heading along its end chords.
  auto at = [&](long i) -> Vec3d {
    if (closed) return p[std::size_t((i % long(n) + long(n)) % long(n))];
    if (i < 0) return p[0] * 2.0 - p[1];
    if (i >= long(n)) return p[n - 1] * 2.0 - p[n - 2];
    return p[std::size_t(i)];
  };
  for (std::size_t i = 0; i < spans; ++i)
    for (int k = 0; k < kSamplesPerSpan; ++k)
      samples_.push_back(
          catmull_rom(at(long(i) - 1), at(long(i)), at(long(i) + 1), at(long(i) + 2), double(k) / kSamplesPerSpan));
  samples_.push_back(closed ? samples_.front() : p.back());
  arc_.assign(samples_.size(), 0.0);
  for (std::size_t i = 1; i < samples_.size(); ++i) arc_[i] = arc_[i - 1] + distance(samples_[i - 1], samples_[i]);
  const std::size_t m = samples_.size();
  tangents_.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t a = i == 0 ? (closed ? m - 2 : 0) : i - 1, b = i + 1 == m ? (closed ? 1 : m - 1) : i + 1;
    tangents_[i] = normalize(samples_[b] - samples_[a]);
  }
}

double SwimPath::point_distance(std::size_t i) const { return arc_[std::min(i * kSamplesPerSpan, arc_.size() - 1)]; }

std::size_t SwimPath::segment(double& d) const {
  const std::size_t i = std::size_t(std::upper_bound(arc_.begin(), arc_.end(), d) - arc_.begin());
  const std::size_t seg = std::clamp<std::size_t>(i, 1, arc_.size() - 1) - 1;
  d -= arc_[seg];
  return seg;
}

Vec3d SwimPath::position(double d) const {
  if (closed_) d -= length() * std::floor(d / length());
  if (!closed_ && d <= 0) return samples_.front() + tangents_.front() * d;
  if (!closed_ && d >= length()) return samples_.back() + tangents_.back() * (d - length());
  const std::size_t i = segment(d);
  return samples_[i] + normalize(samples_[i + 1] - samples_[i]) * d;
}

Vec3d SwimPath::tangent(double d) const {
  if (closed_) d -= length() * std::floor(d / length());
  if (!closed_ && d <= 0) return tangents_.front();
  if (!closed_ && d >= length()) return tangents_.back();
  const std::size_t i = segment(d);
  const double f = d / std::max(arc_[i + 1] - arc_[i], 1e-300);
  return normalize(lerp(tangents_[i], tangents_[i + 1], f));
}

std::vector<Vec3d> lay_on_path(const SwimPath& path, double front_distance, std::span<const Vec3d> points,
                               Vec3d rest_front, Vec3d rest_dir, Vec3d up) {
  const Vec3d d = normalize(rest_dir);
  const Vec3d y = normalize(up - d * dot(up, d)), z = cross(d, y);
  std::vector<Vec3d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3d r = points[i] - rest_front;
    const double x = dot(r, d);
    const double along = front_distance - x;
    // On the path the body runs against the direction of travel.
    const Vec3d pd = path.tangent(along) * -1.0;
    const Vec3d py = normalize(up - pd * dot(up, pd)), pz = cross(pd, py);
    out[i] = path.position(along) + py * dot(r, y) + pz * dot(r, z);
  }
  return out;
}

}  // namespace finray::swim
