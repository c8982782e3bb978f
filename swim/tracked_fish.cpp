#include "swim/tracked_fish.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::swim {
namespace {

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
    const bool seen = i < n && isfinite(fish.positions[i * std::size_t(fish.points) + std::size_t(k)]);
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

}  // namespace

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double frame_interval(std::span<const double> times) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
  return median(std::move(steps));
}

std::vector<double> midline_stations(const TrackedFish& fish) {
  const std::size_t k = std::size_t(fish.points);
  std::vector<std::vector<double>> chords(k - 1);
  for (std::size_t i = 0; i < fish.frames(); ++i) {
    const Vec3d* p = &fish.positions[i * k];
    if (!std::all_of(p, p + k, [](Vec3d q) { return isfinite(q); })) continue;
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

}  // namespace finray::swim
