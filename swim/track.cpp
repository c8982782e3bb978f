#include "swim/track.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "deform/bspline.h"
#include "deform/distance.h"
#include "swim/school_swim.h"

namespace finray::swim {
namespace {

// The n×n symmetric positive definite system A x = b of half-bandwidth w
// (A_ij = 0 for |i - j| > w) solved by Cholesky, for three right-hand sides
// at once (x, y, z); the factor keeps the band, so the work is n w². A is overwritten.
void cholesky_solve(std::vector<double>& a, std::vector<Vec3d>& b, std::size_t n, std::size_t w) {
  const auto from = [w](std::size_t i) { return i > w ? i - w : 0; };
  std::array<double, 64> inverse_buffer;  // 1 / L_jj (the solver's divisions made once each)
  std::vector<double> inverse_heap(n > inverse_buffer.size() ? n : 0);
  double* inverse = n > inverse_buffer.size() ? inverse_heap.data() : inverse_buffer.data();
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (std::size_t k = from(j); k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    inverse[j] = 1 / std::sqrt(std::max(d, 1e-300));
    for (std::size_t i = j + 1; i < std::min(n, j + w + 1); ++i) {
      double s = a[i * n + j];
      for (std::size_t k = from(i); k < j; ++k) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s * inverse[j];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {  // L y = b
    for (std::size_t k = from(i); k < i; ++k) b[i] -= b[k] * a[i * n + k];
    b[i] = b[i] * inverse[i];
  }
  for (std::size_t i = n; i-- > 0;) {  // Lᵀ x = y
    for (std::size_t k = i + 1; k < std::min(n, i + w + 1); ++k) b[i] -= b[k] * a[k * n + i];
    b[i] = b[i] * inverse[i];
  }
}

// Times `step` apart from `start` to `end` (within half a step).
std::vector<double> uniform_times(double start, double end, double step) {
  std::vector<double> t;
  for (double x = start; x <= end + 0.5 * step; x = start + double(t.size()) * step) t.push_back(x);
  return t;
}

// Row `time` of a table sampled every `step` seconds from `start`, `width`
// values a row: linearly between rows, clamped to the table.
std::vector<Vec3d> row_at(std::span<const Vec3d> table, std::size_t width, double start, double step, double time) {
  const std::size_t rows = table.size() / width;
  const double x = std::clamp((time - start) / step, 0.0, double(rows - 1));
  const std::size_t i = std::min(std::size_t(x), rows - 1), j = std::min(i + 1, rows - 1);
  std::vector<Vec3d> p(width);
  for (std::size_t c = 0; c < width; ++c) p[c] = lerp(table[i * width + c], table[j * width + c], x - double(i));
  return p;
}

}  // namespace

AxisFitter::AxisFitter(const Rig& rig, std::span<const double> stations) : rig_(&rig) {
  axis_length_ = distance(rig.rest_axis.points.front(), rig.rest_axis.points.back());
  const double snout = axis_length_ - rig.model.length;
  for (double u : stations) sigma_.push_back(snout + u * rig.model.length);
  for (std::size_t s = 0; s <= kSamples; ++s)
    samples_.push_back(deform::eval_basis_functions(rig.rest_axis.basis, double(s) / double(kSamples)));
}

std::vector<Vec3d> AxisFitter::solve(std::span<const double> t, std::span<const Vec3d> points) const {
  const deform::BSplineBasis& basis = rig_->rest_axis.basis;
  const std::size_t n = rig_->rest_axis.points.size();
  std::vector<double> a(n * n, 0);
  std::vector<Vec3d> b(n, Vec3d{});
  for (std::size_t k = 0; k < points.size(); ++k) {
    const deform::BasisFunctions v = deform::eval_basis_functions(basis, t[k]);
    for (int i = 0; i <= basis.degree; ++i) {
      const std::size_t r = std::size_t(v.first + i);
      b[r] += points[k] * v.value[i];
      for (int j = 0; j <= basis.degree; ++j) a[r * n + std::size_t(v.first + j)] += v.value[i] * v.value[j];
    }
  }
  // The bending penalty λ Σ |P_i-1 - 2 P_i + P_i+1|², slight against the points' weight.
  const double lambda = 1e-4 * double(points.size());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const std::size_t idx[3] = {i - 1, i, i + 1};
    const double c[3] = {1, -2, 1};
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) a[idx[r] * n + idx[s]] += lambda * c[r] * c[s];
  }
  // The basis' support and the second differences keep A within the degree's band (at least 2).
  cholesky_solve(a, b, n, std::size_t(std::max(basis.degree, 2)));
  return b;
}

Vec3d AxisFitter::curve_point(std::size_t sample, std::span<const Vec3d> p) const {
  const deform::BasisFunctions& v = samples_[sample];
  Vec3d q{};
  for (int j = 0; j <= rig_->rest_axis.basis.degree; ++j) q += p[std::size_t(v.first + j)] * v.value[j];
  return q;
}

void AxisFitter::reparametrise(std::span<const Vec3d> p, std::vector<double>& t) const {
  // The fitted spine's arc length at kSamples + 1 parameters, and each station's parameter read off it.
  std::array<double, kSamples + 1> arc{};
  Vec3d last = curve_point(0, p);
  for (std::size_t s = 1; s <= kSamples; ++s) {
    const Vec3d q = curve_point(s, p);
    arc[s] = arc[s - 1] + distance(last, q), last = q;
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto hi = std::lower_bound(arc.begin(), arc.end(), sigma_[k]);
    if (hi == arc.end()) {
      t[k] = 1;
    } else if (hi == arc.begin()) {
      t[k] = 0;
    } else {
      const std::size_t s = std::size_t(hi - arc.begin());
      t[k] = (double(s - 1) + (sigma_[k] - arc[s - 1]) / (arc[s] - arc[s - 1])) / double(kSamples);
    }
  }
}

std::vector<Vec3d> AxisFitter::fit(std::span<const Vec3d> points, std::vector<double>* warm) const {
  const bool by_arc = rig_->rest_samples.stations == deform::Stations::arc_length;
  const bool warmed = by_arc && warm && warm->size() == sigma_.size();
  std::vector<double> t;
  if (warmed) t = *warm;
  else
    for (double sigma : sigma_) t.push_back(std::clamp(sigma / axis_length_, 0.0, 1.0));
  std::vector<Vec3d> p = solve(t, points);
  // Corrected until the parameters settle (to 1 % of the axis), at most twice.
  for (int c = 0; by_arc && c < 2; ++c) {
    const std::vector<double> before = t;
    reparametrise(p, t);
    double moved = 0;
    for (std::size_t k = 0; k < t.size(); ++k) moved = std::max(moved, std::abs(t[k] - before[k]));
    if (warmed && moved < 1e-2) break;
    p = solve(t, points);
  }
  if (!by_arc && rig_->walk != deform::AxisWalk::none)
    p = deform::preserve_distances(rig_->rest_axis.points, p, p.size() / 2);
  if (warm && by_arc) *warm = std::move(t);  // the parameters the next points start from
  return p;
}

TrackReplay make_replay(const Rig& rig, const TrackedFish& fish, int frames, double frame_rate,
                        const TrackOptions& options) {
  TrackReplay r;
  r.points = fish.points;
  if (fish.points == 1) {
    const double tracked = fish.frames() > 1 ? frame_interval(fish.times) : 1 / frame_rate;
    r.step = std::clamp(tracked, 1 / 240.0, 1 / frame_rate);
    r.start = -1 / frame_rate;
    std::vector<TrackReport> reports;
    r.trajectory = trajectory_tracks({&fish, 1}, r.start, (frames + 1) / frame_rate, r.step, options, reports);
    r.report = reports.front();
    for (std::size_t s = 0; s < r.trajectory.steps(); ++s) r.tracked.push_back(to_double(r.trajectory.at(0, s).position));
    return r;
  }
  // Every frame of the shot, and a frame's shutter either side.
  const std::vector<double> times = uniform_times(-1 / frame_rate, (frames + 1) / frame_rate, 1 / frame_rate);
  r.start = times.front(), r.step = 1 / frame_rate;
  const std::vector<double> u = fish.stations.empty() ? midline_stations(fish) : fish.stations;
  r.tracked = resample(fish, times, options, r.report);
  const AxisFitter fitter(rig, u);
  r.stations = fitter.rest_stations();
  r.control_points = int(rig.rest_axis.points.size());
  const std::size_t k = std::size_t(fish.points), n = std::size_t(r.control_points);
  r.axis.resize(times.size() * n);
  // In blocks of kBlock samples, each fit starting from the last one's
  // parameters: the blocks fixed by index, so the result is the same
  // whatever the thread count.
  constexpr std::size_t kBlock = 32;
  tbb::parallel_for(std::size_t(0), (times.size() + kBlock - 1) / kBlock, [&](std::size_t block) {
    std::vector<double> warm;
    for (std::size_t s = block * kBlock; s < std::min(times.size(), (block + 1) * kBlock); ++s) {
      const std::vector<Vec3d> p = fitter.fit({r.tracked.data() + s * k, k}, &warm);
      std::copy(p.begin(), p.end(), r.axis.begin() + std::ptrdiff_t(s * n));
    }
  });
  return r;
}

SchoolTracks trajectory_tracks(std::span<const TrackedFish> fish, double start, double end, double step,
                               const TrackOptions& options, std::vector<TrackReport>& reports) {
  const std::vector<double> times = uniform_times(start, end, step);
  const std::size_t n = fish.size(), steps = times.size();
  std::vector<SchoolFish> all(n * steps);
  reports.assign(n, {});
  for (std::size_t f = 0; f < n; ++f) {
    // A midline's middle point stands for the fish.
    const TrackedFish* track = &fish[f];
    TrackedFish middle;
    if (track->points > 1) {
      middle = {.id = track->id, .times = track->times, .points = 1, .positions = {}, .headings = track->headings};
      for (std::size_t i = 0; i < track->frames(); ++i)
        middle.positions.push_back(track->positions[i * std::size_t(track->points) + std::size_t(track->points / 2)]);
      track = &middle;
    }
    const std::vector<Vec3d> p = resample(*track, times, options, reports[f]);
    Vec3f heading = {-1, 0, 0};
    double swum = 0;
    for (std::size_t s = 0; s < steps; ++s) {
      const Vec3d v = (p[std::min(s + 1, steps - 1)] - p[s == 0 ? 0 : s - 1]) /
                      (times[std::min(s + 1, steps - 1)] - times[s == 0 ? 0 : s - 1]);
      const double speed = length(v);
      // The motion's direction where the fish moves (more than a hundredth of a metre a second), else the tracker's.
      if (speed > 0.01) {
        heading = to_float(v / speed);
      } else if (!track->headings.empty()) {
        const auto at = std::lower_bound(track->times.begin(), track->times.end(), times[s]);
        const std::size_t i = std::size_t(at - track->times.begin());
        if (i < track->frames() && isfinite(track->headings[i])) heading = to_float(normalize(track->headings[i]));
      }
      if (s > 0) swum += distance(p[s], p[s - 1]);
      all[s * n + f] = {to_float(p[s]), heading, float(speed), float(swum)};
    }
  }
  SchoolTracks tracks(n, start, step);
  tracks.append(all);
  return tracks;
}

double replay_error(const Rig& rig, const FishPose& pose, double time) {
  const TrackReplay& r = *rig.replay;
  if (r.control_points == 0)
    return distance(spine_at(rig, pose, distance(rig.rest_axis.points.front(), body_middle(rig))),
                    to_double(r.trajectory.at_time(0, time).position)) / rig.model.length;
  const std::vector<Vec3d> tracked = replay_tracked(r, time);
  double sum = 0;
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const Vec3d e = spine_at(rig, pose, r.stations[k]) - tracked[k];
    sum += dot(e, e);
  }
  return std::sqrt(sum / double(tracked.size())) / rig.model.length;
}

std::vector<Vec3d> replay_axis(const TrackReplay& r, double time) {
  return row_at(r.axis, std::size_t(r.control_points), r.start, r.step, time);
}

std::vector<Vec3d> replay_tracked(const TrackReplay& r, double time) {
  return row_at(r.tracked, std::size_t(r.points), r.start, r.step, time);
}

}  // namespace finray::swim
