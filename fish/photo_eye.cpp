#include "fish/photo_eye.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace finray::fish {
namespace {

constexpr float kEyeContrast = 0.2f;  // a found pupil is this much darker than its surround
constexpr float kEyeMargin = 1.3f;    // near the outline: the disc lies this many of its radii inside it
constexpr float kRingOnBody = 0.6f;   // and at least this share of its ring on the body

// Where an eye is looked for: the body's front third, each pixel's distance
// inside the body, and the radii tried (from `smallest` of the length to 5 %).
struct EyeArea {
  float length;
  cv::Rect roi;
  cv::Mat1f inside;
  explicit EyeArea(const Silhouette& s) : length(float(s.tail - s.snout)) {
    const int x1 = s.snout + int(0.3f * float(s.peduncle - s.snout));
    roi = cv::Rect(s.snout, 0, std::max(1, x1 - s.snout), s.body.rows);
    cv::distanceTransform(s.body, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  }
  // Calls f(r, candidates) for each radius r, with the box of the pixels at
  // least margin * r inside the body, until no disc fits.
  template <class F>
  void each_radius(float smallest, float margin, F&& f) const {
    for (float r = std::max(1.5f, smallest * length); r < 0.05f * length; r *= 1.25f) {
      const cv::Rect candidates = cv::boundingRect(inside(roi) >= margin * r) + cv::Point(roi.x, 0);
      if (candidates.empty()) break;  // a larger disc fits nowhere either
      f(r, candidates);
    }
  }
  // The best of `score(x, y)` (candidates' coordinates) over the pixels at
  // least margin * r inside the body, if better than `best`'s.
  template <class Score>
  void keep_best(const cv::Rect& candidates, float r, float margin, Score score, std::optional<EyeFound>& best) const {
    float best_score = best ? best->score : kEyeContrast;
    for (int y = 0; y < candidates.height; ++y)
      for (int x = 0; x < candidates.width; ++x) {
        const int px = x + candidates.x, py = y + candidates.y;
        if (inside(py, px) < margin * r) continue;
        const float v = score(x, y);
        if (v > best_score) best_score = v, best = EyeFound{{float(px) + 0.5f, float(py) + 0.5f}, r, v};
      }
  }
};

// A disc of `radius` as a filter kernel: each pixel's share of it (4 x 4
// samples a pixel), so that a disc's mean changes smoothly with its radius.
// (Whole pixels in or out rounded a small radius to the next pixel: the
// barramundi's pupil was found 0.63 times its size in the photograph with a
// wider margin, where its pupil is 3.75 pixels in the working image.)
cv::Mat1f disc_kernel(float radius) {
  const int half = int(std::ceil(radius)), k = 2 * half + 1;
  cv::Mat1f kernel(k, k, 0.0f);
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x) {
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const float dx = float(x - half) + (float(i) + 0.5f) / 4 - 0.5f,
                      dy = float(y - half) + (float(j) + 0.5f) / 4 - 0.5f;
          in += dx * dx + dy * dy <= radius * radius;
        }
      kernel(y, x) = float(in) / 16;
    }
  return kernel;
}

// The sums of `kernel` over `image` about each pixel of `box` (filter2D
// reads the image around a sub-rectangle, so the sums are those of the whole).
cv::Mat filtered(const cv::Mat& image, const cv::Rect& box, const cv::Mat1f& kernel, int border) {
  cv::Mat out;
  cv::filter2D(image(box), out, CV_32F, kernel, {-1, -1}, 0, border);
  return out;
}

std::optional<EyeFound> flank_eye(const cv::Mat1f& lum, const EyeArea& area) {
  std::optional<EyeFound> best;
  area.each_radius(0.005f, 2.2f, [&](float r, const cv::Rect& candidates) {
    // The discs' means, over the body alone: the whole surround is on it.
    auto disc_mean = [&](float radius) {
      cv::Mat1f kernel = disc_kernel(radius);
      kernel /= cv::sum(kernel)[0];
      return cv::Mat1f(filtered(lum, candidates, kernel, cv::BORDER_REPLICATE));
    };
    const cv::Mat1f d = disc_mean(r), a = disc_mean(2 * r);
    area.keep_best(
        candidates, r, 2.2f,
        [&](int x, int y) {
          const float ring = (4 * a(y, x) - d(y, x)) / 3;  // the surround's mean from the two discs: (4 A - D) / 3
          return (ring - d(y, x)) / (ring + 0.02f);
        },
        best);
  });
  return best;
}

std::optional<EyeFound> eye_near_the_outline(const cv::Mat1f& lum, const Silhouette& s, const EyeArea& area) {
  cv::Mat1f on_body;
  s.body.convertTo(on_body, CV_32F);
  on_body = cv::min(on_body, 1.0f);
  cv::Mat2f lum_and_body;
  cv::merge(std::vector<cv::Mat>{lum.mul(on_body), on_body}, lum_and_body);
  std::optional<EyeFound> best;
  area.each_radius(0.0025f, kEyeMargin, [&](float r, const cv::Rect& candidates) {
    // The disc's lightness (wholly on the body), and the lightness on the
    // body and the body's pixels over the disc of twice its radius, in one pass.
    const cv::Mat1f small = disc_kernel(r), large = disc_kernel(2 * r);
    const float disc_area = float(cv::sum(small)[0]), wide_area = float(cv::sum(large)[0]);
    const cv::Mat1f d = filtered(lum, candidates, small, cv::BORDER_CONSTANT);
    const cv::Mat2f wide = filtered(lum_and_body, candidates, large, cv::BORDER_CONSTANT);
    area.keep_best(
        candidates, r, kEyeMargin,
        [&](int x, int y) {
          const cv::Vec2f around = wide(y, x);
          const float ring_n = around[1] - disc_area;
          if (ring_n < kRingOnBody * (wide_area - disc_area)) return -1.0f;
          const float disc = d(y, x) / disc_area, ring = (around[0] - d(y, x)) / ring_n;
          return (ring - disc) / (ring + 0.02f);
        },
        best);
  });
  return best;
}

}  // namespace

std::optional<EyeFound> eye_on_the_flank(const cv::Mat1f& lum, const Silhouette& s) {
  return flank_eye(lum, EyeArea(s));
}

std::optional<EyeFound> second_eye(const cv::Mat1f& lum, const Silhouette& s, const EyeFound& first) {
  // The eye painted over out to 1.3 of its radius with the median of the
  // ring from 1.5 to 2.5 of it.
  const float eye = first.radius / kPupilShare;
  std::vector<float> ring;
  const cv::Rect near = cv::Rect(cv::Point(int(first.centre.x - 2.5f * eye), int(first.centre.y - 2.5f * eye)),
                                 cv::Size(int(5 * eye) + 2, int(5 * eye) + 2)) &
                        cv::Rect(0, 0, lum.cols, lum.rows);
  for (int y = near.y; y < near.y + near.height; ++y)
    for (int x = near.x; x < near.x + near.width; ++x)
      if (const float d = float(cv::norm(cv::Point2f(float(x) + 0.5f, float(y) + 0.5f) - first.centre));
          d >= 1.5f * eye && d <= 2.5f * eye && s.body(y, x))
        ring.push_back(lum(y, x));
  if (ring.empty()) return std::nullopt;
  std::nth_element(ring.begin(), ring.begin() + std::ptrdiff_t(ring.size() / 2), ring.end());
  cv::Mat1f painted = lum.clone();
  cv::circle(painted, first.centre, int(std::ceil(1.3f * eye)), ring[ring.size() / 2], cv::FILLED);
  const std::optional<EyeFound> other = eye_on_the_flank(painted, s);
  if (!other || other->score < kEyeClear || other->radius < 0.6f * first.radius ||
      other->radius > 1.6f * first.radius || cv::norm(other->centre - first.centre) > kSecondEyeReach * eye)
    return std::nullopt;
  return other;
}

std::optional<EyeFound> find_eye(const cv::Mat1f& lum, const Silhouette& s) {
  const EyeArea area(s);
  std::optional<EyeFound> eye = flank_eye(lum, area);
  if (eye && eye->score >= kEyeClear) return eye;
  std::optional<EyeFound> near = eye_near_the_outline(lum, s, area);
  return near && (!eye || near->score > eye->score) ? near : eye;
}

}  // namespace finray::fish
