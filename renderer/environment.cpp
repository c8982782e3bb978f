#include "renderer/environment.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace finray::render {
namespace {

// Index of the interval of a CDF (size n + 1, cdf[0] = 0, cdf[n] = 1) holding u.
int find_interval(const float* cdf, int n, float u) {
  const float* it = std::upper_bound(cdf, cdf + n + 1, u);
  return std::clamp(int(it - cdf) - 1, 0, n - 1);
}

// A guide table for that search (Chen & Asau 1974): for each k < n, the
// interval holding k / n.
void make_guide(const float* cdf, int n, int* guide) {
  for (int k = 0; k < n; ++k) guide[k] = find_interval(cdf, n, float(k) / float(n));
}

// find_interval's answer, found from the guide's start a step or two away
// (a binary search's branches, unpredictable, cost more than the search is
// worth on tables this small). Stepping both ways makes it exact whatever
// the rounding of u n.
int find_interval(const float* cdf, const int* guide, int n, float u) {
  int i = guide[std::clamp(int(u * float(n)), 0, n - 1)];
  while (i > 0 && cdf[i] > u) --i;
  while (i < n - 1 && cdf[i + 1] <= u) ++i;
  return i;
}

constexpr int kSkyWidth = 64, kSkyHeight = 32;  // the sky's sampling table; it is smooth

// A direction seen from below a flat water surface, whose up component is
// dir_y, refracted out (sin(air) = n sin(water)): the cosine of the
// direction in the air to the zenith, and its sine squared; false outside
// Snell's window.
bool refracted_out(float dir_y, float& cos_air, float& sin2_air) {
  sin2_air = kWaterIor * kWaterIor * std::max(0.0f, 1 - dir_y * dir_y);
  if (dir_y <= 0 || sin2_air >= 1) return false;
  cos_air = std::sqrt(1 - sin2_air);
  return true;
}
// What the surface lets through of light leaving the air at cos_air, times
// n^2 (the radiance squeezed into the window).
float through_surface(float cos_air) { return (1 - fresnel_dielectric(cos_air, 1, kWaterIor)) * kWaterIor * kWaterIor; }

}  // namespace

Distribution2D::Distribution2D(std::vector<float> weights, int width, int height)
    : width_(width), height_(height), weights_(std::move(weights)) {
  if (width <= 0 || height <= 0 || weights_.size() != std::size_t(width) * std::size_t(height))
    throw std::invalid_argument("Distribution2D: the weights do not fill the table");
  const double total = std::accumulate(weights_.begin(), weights_.end(), 0.0);
  if (!(total > 0) || !std::isfinite(total)) throw std::invalid_argument("Distribution2D: no positive weight");
  const float mean = float(total / double(weights_.size()));
  for (float& w : weights_) w /= mean;
  row_cdf_.assign(std::size_t(height) + 1, 0);
  column_cdf_.assign(std::size_t(height) * std::size_t(width + 1), 0);
  for (int y = 0; y < height; ++y) {
    float* cdf = &column_cdf_[std::size_t(y) * std::size_t(width + 1)];
    double sum = 0;
    for (int x = 0; x < width; ++x)
      cdf[x + 1] = float(sum += weights_[std::size_t(y) * std::size_t(width) + std::size_t(x)]);
    for (int x = 1; x <= width; ++x) cdf[x] = sum > 0 ? float(cdf[x] / sum) : float(x) / float(width);
    row_cdf_[std::size_t(y) + 1] = row_cdf_[std::size_t(y)] + float(sum);
  }
  const float rows = row_cdf_.back();
  for (float& c : row_cdf_) c /= rows;
  row_guide_.resize(std::size_t(height));
  make_guide(row_cdf_.data(), height, row_guide_.data());
  column_guide_.resize(std::size_t(height) * std::size_t(width));
  for (int y = 0; y < height; ++y)
    make_guide(&column_cdf_[std::size_t(y) * std::size_t(width + 1)], width,
               &column_guide_[std::size_t(y) * std::size_t(width)]);
}

Vec2f Distribution2D::sample(Vec2f u, float& pdf) const {
  const int y = find_interval(row_cdf_.data(), row_guide_.data(), height_, u.y);
  const float* cdf = &column_cdf_[std::size_t(y) * std::size_t(width_ + 1)];
  const int x = find_interval(cdf, &column_guide_[std::size_t(y) * std::size_t(width_)], width_, u.x);
  const float dy = row_cdf_[std::size_t(y) + 1] - row_cdf_[std::size_t(y)];
  const float dx = cdf[x + 1] - cdf[x];
  const float fy = dy > 0 ? (u.y - row_cdf_[std::size_t(y)]) / dy : 0.5f;
  const float fx = dx > 0 ? (u.x - cdf[x]) / dx : 0.5f;
  pdf = weights_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
  return {std::min((float(x) + clamp(fx, 0, 1)) / float(width_), 0x1.fffffep-1f),
          std::min((float(y) + clamp(fy, 0, 1)) / float(height_), 0x1.fffffep-1f)};
}

float Distribution2D::pdf(Vec2f p) const {
  const int x = std::clamp(int(p.x * float(width_)), 0, width_ - 1);
  const int y = std::clamp(int(p.y * float(height_)), 0, height_ - 1);
  return weights_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
}

Vec2f direction_to_latlong(Vec3f d, float rotation_deg) {
  float u = std::atan2(d.x, -d.z) / (2 * kPi) + 0.5f - rotation_deg / 360.0f;
  u -= std::floor(u);
  return {u, std::acos(clamp(d.y, -1, 1)) / kPi};
}

Vec3f latlong_to_direction(Vec2f uv, float rotation_deg) {
  const float phi = 2 * kPi * (uv.x - 0.5f) + radians(rotation_deg);
  const float theta = kPi * uv.y;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

float fresnel_dielectric(float cos_i, float eta_i, float eta_t) {
  cos_i = clamp(cos_i, 0, 1);
  const float sin_t = eta_i / eta_t * std::sqrt(std::max(0.0f, 1 - cos_i * cos_i));
  if (sin_t >= 1) return 1;
  const float cos_t = std::sqrt(std::max(0.0f, 1 - sin_t * sin_t));
  const float rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
  const float rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

EnvironmentLight::EnvironmentLight(const Sky& sky, const std::optional<EnvironmentMap>& map, bool under_water)
    : sky_(sky), under_water_(under_water) {
  int w = kSkyWidth, h = kSkyHeight;
  if (map) {
    if (!map->radiance || map->radiance->width <= 0 || map->radiance->height <= 0)
      throw std::invalid_argument("environment map: no image");
    map_ = map->radiance;
    scale_ = map->scale;
    rotation_deg_ = map->rotation_deg;
    w = map_->width, h = map_->height;
  }
  if (under_water_ && !map_) {
    window_.resize(kWindowSteps + 1);
    for (int k = 0; k <= kWindowSteps; ++k) {
      const float cos_air = float(k) / kWindowSteps;
      window_[std::size_t(k)] = eval_sky(sky_, {0, cos_air, 0}) * through_surface(cos_air);
    }
  }
  std::vector<float> weights(std::size_t(w) * std::size_t(h));
  double over_sphere = 0, sphere = 0;  // luminance and solid angle, over the sphere
  float peak = 0;
  for (int y = 0; y < h; ++y) {
    const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(h));
    for (int x = 0; x < w; ++x) {
      const Vec3f dir =
          latlong_to_direction({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)}, rotation_deg_);
      const Vec3f l = map_ && !under_water_ ? map_->at(x, y) * scale_ : radiance(dir);
      const float lum = std::max(0.0f, luminance(l));
      float& weight = weights[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      weight = std::isfinite(lum) ? lum * sin_theta : 0;
      if (std::isfinite(lum)) peak = std::max(peak, lum);
      over_sphere += weight, sphere += sin_theta;
    }
  }
  emits_ = over_sphere > 0;
  soft_ = emits_ && peak <= kSoftPeak * float(over_sphere / sphere);
  if (!emits_) return;
  // A floor keeps every direction samplable where the table is black but a
  // neighbour's light (or the sky's curve between texel centres) is not.
  const float floor = 0.01f * float(over_sphere / double(weights.size()));
  for (float& v : weights) v += floor;
  distribution_ = Distribution2D(std::move(weights), w, h);
}

Vec3f EnvironmentLight::radiance_far(Vec3f dir) const {
  if (!under_water_) return radiance_above(dir);
  float cos_air, sin2_air;
  if (!refracted_out(dir.y, cos_air, sin2_air)) return {};
  if (!map_) {  // the sky depends on the elevation alone
    const float t = cos_air * float(kWindowSteps);
    const int k = std::min(int(t), kWindowSteps - 1);
    return lerp(window_[std::size_t(k)], window_[std::size_t(k) + 1], std::min(1.0f, t - float(k)));
  }
  const Vec3f level = normalize(Vec3f{dir.x, 0, dir.z});
  const Vec3f air = length(level) > 0 ? level * std::sqrt(sin2_air) + Vec3f{0, cos_air, 0} : Vec3f{0, 1, 0};
  return radiance_above(air) * through_surface(cos_air);
}

Vec3f EnvironmentLight::radiance_above(Vec3f dir) const {
  if (!map_) return eval_sky(sky_, dir);
  const Vec2f uv = direction_to_latlong(dir, rotation_deg_);
  const int x = std::clamp(int(uv.x * float(map_->width)), 0, map_->width - 1);
  const int y = std::clamp(int(uv.y * float(map_->height)), 0, map_->height - 1);
  return map_->at(x, y) * scale_;
}

Vec3f EnvironmentLight::sample(Vec2f u, float& pdf) const {
  pdf = 0;
  if (!emits_) return {0, 1, 0};
  float pdf_uv = 0;
  const Vec2f uv = distribution_.sample(u, pdf_uv);
  const float sin_theta = std::sin(kPi * uv.y);
  if (sin_theta > 0) pdf = pdf_uv / (2 * kPi * kPi * sin_theta);
  return latlong_to_direction(uv, rotation_deg_);
}

float EnvironmentLight::pdf(Vec3f dir) const {
  if (!emits_) return 0;
  const float sin_theta = std::sqrt(std::max(0.0f, 1 - dir.y * dir.y));
  if (sin_theta <= 0) return 0;
  return distribution_.pdf(direction_to_latlong(dir, rotation_deg_)) / (2 * kPi * kPi * sin_theta);
}

}  // namespace finray::render
