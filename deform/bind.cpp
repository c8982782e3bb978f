#include "deform/bind.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace finray::deform {
namespace {

constexpr std::size_t kCoarseStride = 64;  // samples between coarse search points
constexpr std::size_t kFineStride = 8;     // samples between the points of the second search
constexpr std::size_t kGrain = 4096;       // vertices per parallel task

void check_count(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw std::invalid_argument(std::string("deform: ") + std::to_string(got) + " " + what + " for a binding of " +
                                std::to_string(want) + " vertices");
}

// The sample positions as structure-of-arrays, for vectorised distance loops.
struct SamplePoints {
  std::vector<float> x, y, z;
  explicit SamplePoints(const SampledAxis& a) {
    for (const AxisSample& s : a.samples) x.push_back(s.origin.x), y.push_back(s.origin.y), z.push_back(s.origin.z);
  }
  Vec3f at(std::size_t k) const { return {x[k], y[k], z[k]}; }
};

// Index of the nearest of samples first, first + stride, ... up to last (the first on a tie).
std::size_t nearest_sample(const SamplePoints& s, Vec3f p, std::size_t first, std::size_t last, std::size_t stride,
                           float* d2) {
  const std::size_t n = (last - first) / stride + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = first + i * stride;
    const float dx = s.x[k] - p.x, dy = s.y[k] - p.y, dz = s.z[k] - p.z;
    d2[i] = dx * dx + dy * dy + dz * dz;
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (d2[i] < d2[best]) best = i;
  return first + best * stride;
}

struct Projection {
  float along = 0;                     // segment parameter, clamped to [0, 1]
  float d2 = 0;                        // squared distance
  bool before = false, after = false;  // the unclamped parameter fell before 0 or after 1
};

Projection project(Vec3f p, Vec3f a, Vec3f b) {
  const Vec3f ab = b - a;
  const float len2 = dot(ab, ab);
  const float raw = len2 > 0 ? dot(p - a, ab) / len2 : 0.0f;
  Projection r;
  r.before = raw < 0;
  r.after = raw > 1;
  r.along = clamp(raw, 0.0f, 1.0f);
  const Vec3f q = a + ab * r.along - p;
  r.d2 = dot(q, q);
  return r;
}

}  // namespace

Binding bind_to_axis(const SampledAxis& axis, std::span<const Vec3f> positions, OutsidePolicy policy) {
  const std::size_t last = axis.samples.size() - 1;
  const SamplePoints pts(axis);
  // Coarse points: every kCoarseStride-th sample, and the last one.
  const std::size_t stride = std::max<std::size_t>(1, std::min(kCoarseStride, last / 8));
  const std::size_t coarse_last = last / stride * stride;

  Binding b;
  b.policy = policy;
  b.vertices.resize(positions.size());
  std::vector<std::uint8_t> outside(positions.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), kGrain), [&](const auto& range) {
    std::vector<float> scratch(std::max(coarse_last / stride + 2, 2 * stride + 2));
    for (std::size_t i = range.begin(); i < range.end(); ++i) {
      const Vec3f p = positions[i];
      if (!isfinite(p)) throw std::invalid_argument("bind: vertex " + std::to_string(i) + " is not finite");
      std::size_t c = nearest_sample(pts, p, 0, coarse_last, stride, scratch.data());
      if (coarse_last != last) {  // the tail beyond the last coarse point
        const Vec3f q = pts.at(last) - p;
        const Vec3f r = pts.at(c) - p;
        if (dot(q, q) < dot(r, r)) c = last;
      }
      // Between the coarse neighbours: every 8th sample, then every sample around the best.
      std::size_t lo = c > stride ? c - stride : 0, hi = std::min(last, c + stride);
      std::size_t m = nearest_sample(pts, p, lo, hi, kFineStride, scratch.data());
      if (const std::size_t tail = lo + (hi - lo) / kFineStride * kFineStride; tail != hi) {
        const Vec3f q = pts.at(hi) - p, r = pts.at(m) - p;
        if (dot(q, q) < dot(r, r)) m = hi;
      }
      lo = m > kFineStride ? m - kFineStride : 0;
      hi = std::min(last, m + kFineStride);
      m = nearest_sample(pts, p, lo, hi, 1, scratch.data());
      // The closest point lies on one of the two segments at the nearest sample.
      std::size_t seg = m > 0 ? m - 1 : 0;
      Projection best = project(p, pts.at(seg), pts.at(seg + 1));
      if (m > 0 && m < last) {
        const Projection next = project(p, pts.at(m), pts.at(m + 1));
        if (next.d2 < best.d2) best = next, seg = m;
      }
      const double station = (double(seg) + best.along) * axis.step;
      const AxisSample f = eval_sampled(axis, station);
      const Vec3f d = p - f.origin;
      b.vertices[i] = {float(station), dot(d, f.e1), dot(d, f.e2), dot(d, f.e3)};
      outside[i] = (seg == 0 && best.before) || (seg + 1 == last && best.after);
    }
  });
  b.station_min = axis.last_station();
  b.station_max = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (outside[i]) {
      b.outside.push_back(std::uint32_t(i));
      continue;
    }
    b.station_min = std::min(b.station_min, double(b.vertices[i].station));
    b.station_max = std::max(b.station_max, double(b.vertices[i].station));
  }
  if (b.station_max < b.station_min) b.station_min = b.station_max = 0;  // nothing inside
  return b;
}

void rebind_at_stations(const SampledAxis& rest, Binding& binding, std::span<const std::uint32_t> vertices,
                        std::span<const Vec3f> positions) {
  check_count(positions.size(), binding.vertices.size(), "positions");
  for (std::uint32_t i : vertices) {
    BoundVertex& v = binding.vertices.at(i);
    const AxisSample f = eval_sampled(rest, v.station);
    const Vec3f d = positions[i] - f.origin;
    v.w = dot(d, f.e1), v.u = dot(d, f.e2), v.v = dot(d, f.e3);
  }
}

namespace {

// Per sample, the rotation Q = Σ' Σ^T (columns e1, e2, e3) as rows.
struct Rotation {
  Vec3f r0, r1, r2;
};

std::vector<Rotation> frame_rotations(const SampledAxis& rest, const SampledAxis& deformed) {
  if (rest.samples.size() != deformed.samples.size() || rest.step != deformed.step)
    throw std::invalid_argument("deform: the rest and deformed axes are sampled differently");
  std::vector<Rotation> q(rest.samples.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const AxisSample &s = rest.samples[k], &d = deformed.samples[k];
    auto row = [&](int r) { return s.e1 * d.e1[r] + s.e2 * d.e2[r] + s.e3 * d.e3[r]; };
    q[k] = {row(0), row(1), row(2)};
  }
  return q;
}

// Reconstruction (3.2) of positions and, when `rotations` is given, normals:
// P' = M' + w e1' + u e2' + v e3', with M', Σ' (and Q) interpolated between samples.
void reconstruct(const SampledAxis& deformed, const Binding& binding, std::span<const Vec3f> rest_positions,
                 std::span<Vec3f> positions, std::span<const float> weights, const Rotation* rotations,
                 std::span<const Vec3f> rest_normals, std::span<Vec3f> normals) {
  const std::size_t n = binding.vertices.size();
  check_count(rest_positions.size(), n, "rest positions");
  check_count(positions.size(), n, "output positions");
  if (!weights.empty()) check_count(weights.size(), n, "weights");
  if (rotations) {
    check_count(rest_normals.size(), n, "rest normals");
    check_count(normals.size(), n, "output normals");
  }
  const AxisSample* samples = deformed.samples.data();
  const BoundVertex* bound = binding.vertices.data();
  const float inv_step = float(1.0 / deformed.step);
  const auto last = int(deformed.samples.size()) - 2;
  const bool weighted = !weights.empty();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& range) {
    for (std::size_t i = range.begin(); i < range.end(); ++i) {
      const BoundVertex v = bound[i];
      const float x = v.station * inv_step;
      const int k = std::min(int(x), last);
      const float t = x - float(k);
      const AxisSample &a = samples[k], &c = samples[k + 1];
      Vec3f p = lerp(a.origin, c.origin, t) + lerp(a.e1, c.e1, t) * v.w + lerp(a.e2, c.e2, t) * v.u +
                lerp(a.e3, c.e3, t) * v.v;
      if (weighted) p = lerp(rest_positions[i], p, weights[i]);
      positions[i] = p;
      if (rotations) {
        const Rotation &qa = rotations[k], &qc = rotations[k + 1];
        const Vec3f m = rest_normals[i];
        Vec3f nn{dot(lerp(qa.r0, qc.r0, t), m), dot(lerp(qa.r1, qc.r1, t), m), dot(lerp(qa.r2, qc.r2, t), m)};
        // Q is a rotation (interpolated between neighbouring rotations that
        // differ by ~1e-3 rad, so off by ~1e-7): a unit normal stays unit, and
        // only a blend with the rest normal needs renormalising.
        normals[i] = weighted ? normalize(lerp(m, nn, weights[i])) : nn;
      }
    }
  });
  if (binding.policy == OutsidePolicy::exclude)
    for (std::uint32_t i : binding.outside) {
      positions[i] = rest_positions[i];
      if (rotations) normals[i] = rest_normals[i];
    }
}

}  // namespace

void deform_positions(const SampledAxis& deformed, const Binding& binding, std::span<const Vec3f> rest_positions,
                      std::span<Vec3f> positions, std::span<const float> weights) {
  reconstruct(deformed, binding, rest_positions, positions, weights, nullptr, {}, {});
}

void deform_mesh(const SampledAxis& rest, const SampledAxis& deformed, const Binding& binding,
                 std::span<const Vec3f> rest_positions, std::span<const Vec3f> rest_normals, std::span<Vec3f> positions,
                 std::span<Vec3f> normals, std::span<const float> weights) {
  const std::vector<Rotation> q = frame_rotations(rest, deformed);
  reconstruct(deformed, binding, rest_positions, positions, weights, q.data(), rest_normals, normals);
}

}  // namespace finray::deform
