#include "fish/photo_silhouette.h"

#include <algorithm>
#include <cmath>

namespace finray::fish {
namespace {

// The share of the length at each end whose thin parts tell the tail from the head.
constexpr float kEndShare = 0.12f;

float inscribed_radius(const cv::Mat1b& mask) {
  cv::Mat1f d;
  cv::distanceTransform(mask, d, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double hi = 0;
  cv::minMaxLoc(d, nullptr, &hi);
  return float(hi);
}

// The body proper as the opening by kOpenShare of the largest inscribed
// radius keeps it (its largest component); that radius in `radius`.
cv::Mat1b opened_body(const cv::Mat1b& fish, float* radius = nullptr) {
  const float r = inscribed_radius(fish);
  if (radius) *radius = r;
  return largest_component(open_mask(fish, kOpenShare * r));
}

// The run of `mask` in column x through row `row` (or the nearest set row within
// `reach`), clipped to [row - cap, row + cap]; {0, -1} where there is none.
std::pair<int, int> run_through(const cv::Mat1b& mask, int x, float row, float cap) {
  const int lo = std::max(0, int(std::floor(row - cap))), hi = std::min(mask.rows - 1, int(std::ceil(row + cap)));
  int start = -1;
  for (int d = 0; start < 0 && d <= hi - lo; ++d)
    for (int y : {int(std::lround(row)) - d, int(std::lround(row)) + d})
      if (y >= lo && y <= hi && mask(y, x)) {
        start = y;
        break;
      }
  if (start < 0) return {0, -1};
  int a = start, b = start;
  while (a > lo && mask(a - 1, x)) --a;
  while (b < hi && mask(b + 1, x)) ++b;
  return {a, b};
}

// The body's stem behind the opened body (its shoulder column `end`, where
// its centre is `c` and its half-depth `h`) to its narrowest column, the
// caudal fin's root: added to `body`; the root's column returned. The stem
// follows the outline while it narrows; where it widens again (a fin along
// it: a barramundi's soft dorsal and anal) it tapers on to the root as a
// body does (1 - t^2), so that the fins stay fins.
int add_stem(const cv::Mat1b& fish, cv::Mat1b& body, int end, int tail, float c, float h, float length) {
  std::vector<int> height(std::size_t(tail + 1), 0);
  for (int x = end + 1; x <= tail; ++x) {
    const auto [a, b] = run_through(fish, x, c, h);
    height[std::size_t(x)] = b - a + 1;
  }
  // The narrowest column before the caudal fin widens (the last of the
  // narrowest, so that the body reaches the fin's root).
  const int last = std::max(end + 1, tail - int(0.03f * length));
  int root = end, narrowest = int(2 * h + 1);
  for (int x = end + 1; x <= last; ++x) narrowest = std::min(narrowest, std::max(height[std::size_t(x)], 1));
  for (int x = end + 1; x <= last; ++x)
    if (height[std::size_t(x)] > 0 && height[std::size_t(x)] <= narrowest + std::max(1, narrowest / 20)) root = x;
  if (root == end) return end;
  auto height_at = [&](int x) { return height[std::size_t(x)]; };
  const auto [ra, rb] = run_through(fish, root, c, h);
  const float cr = 0.5f * float(ra + rb), hr = 0.5f * float(rb - ra + 1);
  // While the stem only narrows it is the body's own outline; once it
  // widens again a fin has joined it, and from there the body tapers.
  float cap = h;
  bool fin_joined = false;
  int last_height = int(2 * h + 1);
  for (int x = end + 1; x <= root; ++x) {
    const float t = float(x - end) / float(root - end);
    const float centre = lerp(c, cr, t);
    const int height = height_at(x);
    fin_joined = fin_joined || height > last_height + 2;
    last_height = height;
    if (fin_joined) cap = std::min(cap, hr + (h - hr) * (1 - t * t));
    const auto [a, b] = run_through(fish, x, centre, cap);
    for (int y = a; y <= b; ++y) body(y, x) = 1;
    if (b >= a) cap = std::min(cap, 0.5f * float(b - a + 1) + 1);
  }
  return root;
}

// The body's extent column by column, snout to root, lightly smoothed.
void body_profile(Silhouette& s) {
  const int n = s.peduncle - s.snout + 1;
  s.top.assign(std::size_t(n), 0), s.bottom.assign(std::size_t(n), 0);
  std::vector<bool> has(std::size_t(n), false);
  for (int x = s.snout; x <= s.peduncle; ++x) {
    const cv::Mat1b col = s.body.col(x);
    for (int y = 0; y < col.rows; ++y)
      if (col(y)) {
        if (!has[std::size_t(x - s.snout)]) s.top[std::size_t(x - s.snout)] = float(y);
        s.bottom[std::size_t(x - s.snout)] = float(y + 1);
        has[std::size_t(x - s.snout)] = true;
      }
  }
  // Columns without body (a gap the split left) take their neighbours'.
  for (int i = 1; i < n; ++i)
    if (!has[std::size_t(i)] && has[std::size_t(i - 1)])
      s.top[std::size_t(i)] = s.top[std::size_t(i - 1)], s.bottom[std::size_t(i)] = s.bottom[std::size_t(i - 1)],
      has[std::size_t(i)] = true;
  cv::Mat1f t(1, n, s.top.data()), b(1, n, s.bottom.data());
  cv::GaussianBlur(t.clone(), t, cv::Size(0, 0), 1.0, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(b.clone(), b, cv::Size(0, 0), 1.0, 0, cv::BORDER_REPLICATE);
}

// The kind of a fin by where it is on a fish facing left.
FinKind kind_at(const Silhouette& s, const cv::Mat1b& fin, const cv::Rect& box) {
  if (box.x + box.width - 1 > s.peduncle) return FinKind::caudal;
  const cv::Moments m = cv::moments(fin, true);
  const float cx = float(m.m10 / m.m00), cy = float(m.m01 / m.m00);
  if (cy < s.centre(cx)) return FinKind::dorsal;
  return cx < float(s.snout) + 0.45f * float(s.peduncle - s.snout) ? FinKind::pelvic : FinKind::anal;
}

// The thin parts left once the body is whole: fins (cut at the root's column,
// the caudal fin's lobes one fin), or slivers of the body's own outline.
void find_fins(Silhouette& s) {
  cv::Mat1b thin = s.fish & ~s.body;
  thin.col(s.peduncle).setTo(0);  // the stem's fringes apart from the caudal fin
  cv::Mat1f off_body;
  cv::distanceTransform(1 - s.body, off_body, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float sliver = std::max(2.5f, kSliverShare * s.radius);
  const int fish_area = cv::countNonZero(s.fish);
  const Components c = components(thin);
  SilhouetteFin caudal{.kind = FinKind::caudal, .mask = cv::Mat1b(s.fish.size(), std::uint8_t(0))};
  for (std::size_t i = 1; i < c.area.size(); ++i) {
    const cv::Mat1b part = c.labels == int(i);
    double stand = 0;
    cv::minMaxLoc(off_body, nullptr, &stand, nullptr, nullptr, part);
    if (float(stand) < sliver || c.box[i].x < s.snout + 2) {  // the outline, or the snout's tip
      s.body.setTo(1, part);
      continue;
    }
    const FinKind kind = kind_at(s, part, c.box[i]);
    if (kind == FinKind::caudal) {
      caudal.mask.setTo(1, part);
      continue;
    }
    s.fins.push_back({kind, part / 255, c.area[i], c.box[i], float(c.area[i]) >= kMinFinShare * float(fish_area)});
  }
  if (const int area = cv::countNonZero(caudal.mask); area > 0) {
    caudal.area = area, caudal.box = cv::boundingRect(caudal.mask);
    s.fins.insert(s.fins.begin(), caudal);
  }
}

}  // namespace

float Silhouette::centre(float x) const {
  const auto i = std::size_t(std::clamp(int(std::lround(x)) - snout, 0, int(top.size()) - 1));
  return 0.5f * (top[i] + bottom[i]);
}

float Silhouette::half_depth(float x) const {
  const int i = int(std::lround(x)) - snout;
  return i < 0 || i >= int(top.size()) ? 0.0f : 0.5f * (bottom[std::size_t(i)] - top[std::size_t(i)]);
}

float Silhouette::greatest_depth() const {
  float depth = 0;
  for (std::size_t i = 0; i < top.size(); ++i) depth = std::max(depth, bottom[i] - top[i]);
  return depth;
}

cv::Mat1b open_mask(const cv::Mat1b& mask, float r) {
  cv::Mat1f inside, outside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Mat1b eroded = inside > r;
  cv::distanceTransform(255 - eroded, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Mat1b opened = (outside <= r) & (mask > 0);
  return opened / 255;
}

Silhouette split_silhouette(const cv::Mat1b& fish) {
  Silhouette s;
  s.fish = fish;
  s.body = opened_body(fish, &s.radius);
  const cv::Rect all = cv::boundingRect(fish), body = cv::boundingRect(s.body);
  s.snout = all.x, s.tail = all.x + all.width - 1;
  const float length = float(all.width);
  // The shoulder: the last column where the opened body is more than its
  // disc's rounded end; the stem goes on from there.
  const float disc = kOpenShare * s.radius;
  int end = body.x + body.width - 1;
  while (end > body.x && cv::countNonZero(s.body.col(end)) < 1.2f * disc) --end;
  s.body.colRange(end + 1, s.body.cols).setTo(0);
  const auto [a, b] = run_through(s.body, end, float(cv::boundingRect(s.body.col(end)).y), float(fish.rows));
  const float c = 0.5f * float(a + b);
  // The outline's own depth there (the disc's crescents added back), no
  // more than a sliver deeper than the opened body (a fin may start there).
  const auto [fa, fb] = run_through(fish, end, c, 0.5f * float(b - a + 1) + kSliverShare * s.radius);
  const float h = 0.5f * float(fb - fa + 1);
  s.peduncle = end < s.tail ? add_stem(fish, s.body, end, s.tail, c, h, length) : end;
  // The snout's tip, thinner than the disc, is body too.
  s.snout = std::min(s.snout, body.x);
  body_profile(s);
  find_fins(s);
  body_profile(s);  // with the slivers given back
  // The fork: the caudal fin's last column at the axis' height.
  const float axis = s.centre(float(s.peduncle)), band = std::max(1.5f, 0.02f * length);
  s.fork = float(s.tail);
  if (!s.fins.empty() && s.fins[0].kind == FinKind::caudal) {
    int last = s.peduncle;
    for (int y = int(axis - band); y <= int(axis + band); ++y)
      if (y >= 0 && y < fish.rows)
        for (int x = s.tail; x > last; --x)
          if (fish(y, x)) {
            last = x;
            break;
          }
    s.fork = float(last);
  }
  return s;
}

bool head_on_right(const cv::Mat1b& fish) {
  const cv::Mat1b body = opened_body(fish);
  const cv::Mat1b thin = fish & ~body;
  const cv::Rect all = cv::boundingRect(fish);
  const int band = std::max(1, int(kEndShare * float(all.width)));
  const int left = cv::countNonZero(thin(cv::Rect(all.x, all.y, band, all.height)));
  const int right = cv::countNonZero(thin(cv::Rect(all.x + all.width - band, all.y, band, all.height)));
  if (std::max(left, right) > 1.5f * float(std::min(left, right)) + 0.002f * float(cv::countNonZero(fish)))
    return left > right;  // the caudal fin is on the left
  // No clear tail fin: the head is the thicker end, 15-30 % in from it.
  auto depth = [&](float from, float to) {
    const int x0 = all.x + int(from * float(all.width)), x1 = all.x + int(to * float(all.width));
    return cv::countNonZero(body(cv::Rect(x0, all.y, std::max(1, x1 - x0), all.height)));
  };
  return depth(0.70f, 0.85f) > depth(0.15f, 0.30f);
}

float body_tilt_deg(const cv::Mat1b& fish) {
  const cv::Mat1b body = opened_body(fish);
  const cv::Moments m = cv::moments(body, true);
  if (m.m00 <= 0) return 0;
  // Image rows run down: the angle as seen is the negated one of the moments.
  return -float(0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02) * 180 / CV_PI);
}

}  // namespace finray::fish
