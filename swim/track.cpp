#include "swim/track.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "deform/bspline.h"
#include "deform/distance.h"
#include "swim/school_swim.h"

namespace finray::swim {
namespace {

bool finite(Vec3d p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void check_times(std::span<const double> times, const char* what) {
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      throw std::invalid_argument(std::string(what) + " do not increase at " + std::to_string(i));
}

// One point's series over the tracked frames, its gaps bridged by straight
// lines in time (held past the ends); what was missing is counted in `report`.
std::vector<Vec3d> bridged(const TrackedFish& fish, int k, TrackReport& report) {
  const std::size_t n = fish.frames();
  std::vector<Vec3d> out(n);
  long last = -1;  // the last frame seen
  for (std::size_t i = 0; i <= n; ++i) {
    const bool seen = i < n && finite(fish.positions[i * std::size_t(fish.points) + std::size_t(k)]);
    if (i < n && !seen) continue;
    if (i < n) out[i] = fish.positions[i * std::size_t(fish.points) + std::size_t(k)];
    const std::size_t from = std::size_t(last + 1);
    if (i > from) {  // frames from..i-1 missing
      if (last < 0 && i == n) throw std::invalid_argument("point " + std::to_string(k) + " is never tracked");
      report.missing += i - from;
      const double t0 = fish.times[last < 0 ? 0 : std::size_t(last)], t1 = fish.times[std::min(i, n - 1)];
      if (t1 - t0 > report.longest_gap) report.longest_gap = t1 - t0, report.longest_gap_at = t0;
      for (std::size_t j = from; j < i; ++j) {
        if (last < 0) out[j] = out[i];
        else if (i == n) out[j] = out[std::size_t(last)];
        else out[j] = lerp(out[std::size_t(last)], out[i], (fish.times[j] - t0) / (t1 - t0));
      }
    }
    last = long(i);
  }
  return out;
}

// The series smoothed by a Gaussian of σ `sigma` seconds over its (possibly uneven) times.
std::vector<Vec3d> smoothed(std::span<const double> times, const std::vector<Vec3d>& p, double sigma) {
  if (!(sigma > 0)) return p;
  std::vector<Vec3d> out(p.size());
  const double reach = 3 * sigma;
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (times[lo] < times[i] - reach) ++lo;
    while (hi + 1 < p.size() && times[hi + 1] <= times[i] + reach) ++hi;
    Vec3d sum{};
    double weight = 0;
    for (std::size_t j = lo; j <= hi; ++j) {
      const double d = (times[j] - times[i]) / sigma, w = std::exp(-0.5 * d * d);
      sum += p[j] * w, weight += w;
    }
    out[i] = sum / weight;
  }
  return out;
}

// The median time between tracked frames (0 for a single frame).
double frame_interval(std::span<const double> times) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
  return median(std::move(steps));
}

// The n×n symmetric positive definite system A x = b solved by Cholesky, for
// three right-hand sides at once (x, y, z); A is overwritten.
void cholesky_solve(std::vector<double>& a, std::vector<Vec3d>& b, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    const double l = std::sqrt(std::max(d, 1e-300));
    a[j * n + j] = l;
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = a[i * n + j];
      for (std::size_t k = 0; k < j; ++k) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / l;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {  // L y = b
    for (std::size_t k = 0; k < i; ++k) b[i] -= b[k] * a[i * n + k];
    b[i] = b[i] / a[i * n + i];
  }
  for (std::size_t i = n; i-- > 0;) {  // Lᵀ x = y
    for (std::size_t k = i + 1; k < n; ++k) b[i] -= b[k] * a[k * n + i];
    b[i] = b[i] / a[i * n + i];
  }
}

// The times the shot samples a replay at: every frame (and a frame's
// shutter either side), at `rate` samples a second.
std::vector<double> sample_times(int frames, double frame_rate, double rate) {
  std::vector<double> t;
  const double step = 1 / rate, end = (frames + 1) / frame_rate;
  for (double x = -1 / frame_rate; x <= end + 0.5 * step; x = t.size() * step - 1 / frame_rate) t.push_back(x);
  return t;
}

}  // namespace

std::vector<double> midline_stations(const TrackedFish& fish) {
  const std::size_t k = std::size_t(fish.points);
  std::vector<std::vector<double>> chords(k - 1);
  for (std::size_t i = 0; i < fish.frames(); ++i) {
    const Vec3d* p = &fish.positions[i * k];
    if (!std::all_of(p, p + k, finite)) continue;
    for (std::size_t j = 0; j + 1 < k; ++j) chords[j].push_back(distance(p[j], p[j + 1]));
  }
  if (chords.empty() || chords[0].empty())
    throw std::invalid_argument("no frame has every point of the midline: give the points' \"stations\"");
  std::vector<double> s(k, 0);
  for (std::size_t j = 0; j + 1 < k; ++j) s[j + 1] = s[j] + median(chords[j]);
  if (!(s.back() > 0)) throw std::invalid_argument("the midline's points all lie on one another");
  for (double& x : s) x /= s.back();
  return s;
}

std::vector<Vec3d> resample(const TrackedFish& fish, std::span<const double> times, const TrackOptions& options,
                            TrackReport& report) {
  if (fish.frames() == 0) throw std::invalid_argument("the track has no frames");
  check_times(fish.times, "the tracked times");
  check_times(times, "the times asked for");
  const std::size_t k = std::size_t(fish.points);
  report.points += fish.frames() * k;
  report.start = fish.times.front(), report.end = fish.times.back();
  std::vector<Vec3d> out(times.size() * k);
  const double sigma = options.smooth >= 0 ? options.smooth : 0.5 * frame_interval(fish.times);
  for (std::size_t j = 0; j < k; ++j) {
    const std::vector<Vec3d> p = smoothed(fish.times, bridged(fish, int(j), report), sigma);
    std::size_t i = 0;
    for (std::size_t s = 0; s < times.size(); ++s) {
      const double t = std::clamp(times[s], fish.times.front(), fish.times.back());
      while (i + 2 < fish.frames() && fish.times[i + 1] < t) ++i;
      const std::size_t i1 = std::min(i + 1, fish.frames() - 1);
      const double span = fish.times[i1] - fish.times[i];
      out[s * k + j] = span > 0 ? lerp(p[i], p[i1], std::clamp((t - fish.times[i]) / span, 0.0, 1.0)) : p[i];
    }
  }
  return out;
}

AxisFitter::AxisFitter(const Rig& rig, std::span<const double> stations) : rig_(&rig) {
  axis_length_ = distance(rig.rest_axis.points.front(), rig.rest_axis.points.back());
  const double snout = axis_length_ - rig.model.length;
  for (double u : stations) sigma_.push_back(snout + u * rig.model.length);
}

std::vector<Vec3d> AxisFitter::solve(std::span<const double> t, std::span<const Vec3d> points) const {
  const deform::BSplineBasis& basis = rig_->rest_axis.basis;
  const std::size_t n = rig_->rest_axis.points.size();
  std::vector<double> a(n * n, 0);
  std::vector<Vec3d> b(n, Vec3d{});
  for (std::size_t k = 0; k < points.size(); ++k) {
    const deform::BasisValues v = deform::eval_basis(basis, t[k]);
    for (int i = 0; i <= basis.degree; ++i) {
      const std::size_t r = std::size_t(v.first + i);
      b[r] += points[k] * v.value[0][i];
      for (int j = 0; j <= basis.degree; ++j) a[r * n + std::size_t(v.first + j)] += v.value[0][i] * v.value[0][j];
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
  cholesky_solve(a, b, n);
  return b;
}

std::vector<Vec3d> AxisFitter::fit(std::span<const Vec3d> points) const {
  constexpr int kCorrections = 3, kSamples = 64;
  std::vector<double> t(sigma_.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = std::clamp(sigma_[k] / axis_length_, 0.0, 1.0);
  std::vector<Vec3d> p = solve(t, points);
  const bool by_arc = rig_->rest_samples.stations == deform::Stations::arc_length;
  for (int c = 0; by_arc && c < kCorrections; ++c) {
    // The fitted spine's arc length at kSamples + 1 parameters, and each station's parameter read off it.
    std::vector<double> arc(kSamples + 1, 0);
    Vec3d last = deform::eval_curve(rig_->rest_axis.basis, p, 0).position;
    for (int s = 1; s <= kSamples; ++s) {
      const Vec3d q = deform::eval_curve(rig_->rest_axis.basis, p, double(s) / kSamples).position;
      arc[std::size_t(s)] = arc[std::size_t(s) - 1] + distance(last, q), last = q;
    }
    for (std::size_t k = 0; k < t.size(); ++k) {
      const auto hi = std::lower_bound(arc.begin(), arc.end(), sigma_[k]);
      if (hi == arc.end()) { t[k] = 1; continue; }
      if (hi == arc.begin()) { t[k] = 0; continue; }
      const std::size_t s = std::size_t(hi - arc.begin());
      t[k] = (double(s - 1) + (sigma_[k] - arc[s - 1]) / (arc[s] - arc[s - 1])) / kSamples;
    }
    p = solve(t, points);
  }
  if (!by_arc && rig_->walk != deform::AxisWalk::none)
    p = deform::preserve_distances(rig_->rest_axis.points, p, p.size() / 2);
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
  const std::vector<double> times = sample_times(frames, frame_rate, frame_rate);
  r.start = times.front(), r.step = 1 / frame_rate;
  const std::vector<double> u = fish.stations.empty() ? midline_stations(fish) : fish.stations;
  r.tracked = resample(fish, times, options, r.report);
  const AxisFitter fitter(rig, u);
  r.stations = fitter.rest_stations();
  r.control_points = int(rig.rest_axis.points.size());
  r.axis.reserve(times.size() * std::size_t(r.control_points));
  const std::size_t k = std::size_t(fish.points);
  for (std::size_t s = 0; s < times.size(); ++s) {
    const std::vector<Vec3d> p = fitter.fit({r.tracked.data() + s * k, k});
    r.axis.insert(r.axis.end(), p.begin(), p.end());
  }
  std::vector<double> lengths;
  for (std::size_t s = 0; s < times.size(); ++s) {
    double l = 0;
    for (std::size_t j = 0; j + 1 < k; ++j) l += distance(r.tracked[s * k + j], r.tracked[s * k + j + 1]);
    lengths.push_back(l);
  }
  r.report.median_length = median(lengths);
  return r;
}

SchoolTracks trajectory_tracks(std::span<const TrackedFish> fish, double start, double end, double step,
                               const TrackOptions& options, std::vector<TrackReport>& reports) {
  std::vector<double> times;
  for (double t = start; t <= end + 0.5 * step; t = start + double(times.size()) * step) times.push_back(t);
  const std::size_t n = fish.size(), steps = times.size();
  std::vector<SchoolFish> all(n * steps);
  reports.assign(n, {});
  for (std::size_t f = 0; f < n; ++f) {
    // A midline's middle point stands for the fish.
    TrackedFish middle = fish[f];
    if (middle.points > 1) {
      middle.points = 1;
      middle.positions.clear();
      for (std::size_t i = 0; i < fish[f].frames(); ++i)
        middle.positions.push_back(fish[f].positions[i * std::size_t(fish[f].points) + std::size_t(fish[f].points / 2)]);
    }
    const std::vector<Vec3d> p = resample(middle, times, options, reports[f]);
    Vec3f heading = {-1, 0, 0};
    double swum = 0;
    for (std::size_t s = 0; s < steps; ++s) {
      const Vec3d v = (p[std::min(s + 1, steps - 1)] - p[s == 0 ? 0 : s - 1]) /
                      (times[std::min(s + 1, steps - 1)] - times[s == 0 ? 0 : s - 1]);
      const double speed = length(v);
      // The motion's direction where the fish moves (more than a hundredth of a metre a second), else the tracker's.
      const std::size_t tracked = std::size_t(std::lower_bound(fish[f].times.begin(), fish[f].times.end(), times[s]) -
                                              fish[f].times.begin());
      const bool given = !fish[f].headings.empty() && tracked < fish[f].frames() && finite(fish[f].headings[tracked]);
      if (speed > 0.01) heading = to_float(v / speed);
      else if (given) heading = to_float(normalize(fish[f].headings[tracked]));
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
  const bool by_arc = rig.rest_samples.stations == deform::Stations::arc_length;
  const double last = rig.rest_samples.last_station();
  auto spine = [&](double station) {
    return to_double(deform::eval_sampled(pose.samples, by_arc ? station : station / last).origin);
  };
  if (r.control_points == 0)
    return distance(spine(distance(rig.rest_axis.points.front(), body_middle(rig))),
                    to_double(r.trajectory.at_time(0, time).position)) / rig.model.length;
  const std::vector<Vec3d> tracked = replay_tracked(r, time);
  double sum = 0;
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const Vec3d e = spine(r.stations[k]) - tracked[k];
    sum += dot(e, e);
  }
  return std::sqrt(sum / double(tracked.size())) / rig.model.length;
}

std::vector<Vec3d> replay_axis(const TrackReplay& r, double time) {
  const std::size_t n = std::size_t(r.control_points), samples = r.axis.size() / n;
  const double x = std::clamp((time - r.start) / r.step, 0.0, double(samples - 1));
  const std::size_t i = std::min(std::size_t(x), samples - 1), j = std::min(i + 1, samples - 1);
  std::vector<Vec3d> p(n);
  for (std::size_t c = 0; c < n; ++c) p[c] = lerp(r.axis[i * n + c], r.axis[j * n + c], x - double(i));
  return p;
}

std::vector<Vec3d> replay_tracked(const TrackReplay& r, double time) {
  const std::size_t k = std::size_t(r.points), samples = r.samples();
  const double x = std::clamp((time - r.start) / r.step, 0.0, double(samples - 1));
  const std::size_t i = std::min(std::size_t(x), samples - 1), j = std::min(i + 1, samples - 1);
  std::vector<Vec3d> p(k);
  for (std::size_t c = 0; c < k; ++c) p[c] = lerp(r.tracked[i * k + c], r.tracked[j * k + c], x - double(i));
  return p;
}

}  // namespace finray::swim
