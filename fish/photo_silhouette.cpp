#include "fish/photo_silhouette.h"

#include <algorithm>
#include <cmath>

#include "fish/photo_fin_base.h"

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

// The body's stem behind the opened body (its shoulder column `end`, where
// its centre is `c` and its half-depth `h`) to its narrowest column, the
// caudal fin's root: added to `body`; the root's column returned.
int add_stem(const cv::Mat1b& fish, cv::Mat1b& body, int end, int tail, float c, float h, float length) {
  // The root: the narrowest column of the whole silhouette (its fins
  // included: a fin over the stem is not its root) before the caudal fin
  // widens, the last of the narrowest so that the body reaches the fin. A
  // column's run through the stem alone cannot tell: behind a forked tail's
  // notch it meets one lobe, thinner than any stem.
  const int last = std::max(end + 1, tail - int(0.03f * length));
  std::vector<int> span(std::size_t(last + 1), 0);  // where the stem runs through the column
  for (int x = end + 1; x <= last; ++x)
    if (const auto [a, b] = run_through(fish, x, c, h); b >= a)
      span[std::size_t(x)] = cv::boundingRect(fish.col(x)).height;
  int root = end, narrowest = fish.rows + 1;
  for (int x = end + 1; x <= last; ++x)
    if (span[std::size_t(x)] > 0) narrowest = std::min(narrowest, span[std::size_t(x)]);
  for (int x = end + 1; x <= last; ++x)
    if (span[std::size_t(x)] > 0 && span[std::size_t(x)] <= narrowest + std::max(1, narrowest / 20)) root = x;
  if (root == end) return end;
  const auto [ra, rb] = run_through(fish, root, c, h);
  const float cr = 0.5f * float(ra + rb), hr = 0.5f * float(rb - ra + 1);
  // The body within the straight taper from the shoulder to the root: the
  // outline where it runs inside it, and what stands beyond it is fin (a
  // mackerel's second dorsal and anal along the stem, a tuna's finlets).
  for (int x = end + 1; x <= root; ++x) {
    const float t = float(x - end) / float(root - end);
    const auto [a, b] = run_through(fish, x, lerp(c, cr, t), lerp(h, hr, t));
    for (int y = a; y <= b; ++y) body(y, x) = 1;
  }
  return root;
}

// The fringes of an elongate body run into its caudal fin, and the
// silhouette cannot show where the body ends inside them: the photograph
// can, as an edge across the body's rows (body_end) within kTailEndShare of
// the length before the narrowest column. The body ends there, and the
// caudal fin is what stands behind it between the rows of the body's end:
// the fringes run on above and below it to their tips.
void end_body_where_the_photograph_shows(const Gradients& photo, Silhouette& s, float length) {
  const int first = std::max(s.snout, s.peduncle - int(kTailEndShare * length));
  std::vector<int> top, bottom;
  for (int x = first; x < s.peduncle; ++x) {
    const cv::Rect r = cv::boundingRect(s.body.col(x));
    top.push_back(r.y), bottom.push_back(r.y + r.height - 1);
  }
  const std::optional<int> end = body_end(photo, first, s.peduncle, top, bottom);
  if (!end || *end <= first) return;
  s.body.colRange(*end + 1, s.peduncle + 1).setTo(0);
  s.peduncle = *end;
  s.caudal_top = top[std::size_t(*end - first)], s.caudal_bottom = bottom[std::size_t(*end - first)];
}

// An elongate body (an eel's: kElongateAspect times as long as it is deep,
// or more) is a tube that grows no deeper toward its tail, and its median
// fins run along it as low fringes whose leading edges rise without a
// corner. So behind the front kElongateFront of its length, the body
// reaches no further than the back's highest point and the belly's lowest
// ahead of there: what stands beyond is fin. Where that leaves a fringe on
// an edge (kMinFinShare of the silhouette), the fringe hides where the body
// tapers: it is taken as straight from the middle of the length to the
// caudal fin's root, as an eel's tail is compressed under its fins.
void trim_elongate_fringes(Silhouette& s, float length, const PhotoGradients* photo) {
  bool trimmed = false;
  int deepest = 0;
  for (int x = s.snout; x <= s.peduncle; ++x) deepest = std::max(deepest, cv::countNonZero(s.body.col(x)));
  const int front = s.snout + int(kElongateFront * length), middle = s.snout + int(kElongateTaper * length);
  if (float(s.peduncle - s.snout) < kElongateAspect * float(std::max(deepest, 1)) || middle >= s.peduncle) return;
  cv::Rect ahead;
  for (int x = s.snout; x <= front; ++x) ahead |= cv::boundingRect(s.fish.col(x));
  if (ahead.height == 0) return;
  const cv::Rect root = cv::boundingRect(s.fish.col(s.peduncle));
  const int min_fringe = int(kMinFinShare * float(cv::countNonZero(s.fish)));
  for (int outward : {-1, 1}) {  // the back, the belly
    // The body's edge at column x, in rows, as its level ahead or its taper.
    const float level = outward < 0 ? float(ahead.y) : float(ahead.y + ahead.height - 1),
                end = outward < 0 ? float(root.y) : float(root.y + root.height - 1);
    auto trim = [&](bool taper) {
      int cut = 0;
      for (int x = front + 1; x <= s.peduncle; ++x) {
        const float t = taper && x > middle ? float(x - middle) / float(s.peduncle - middle) : 0.0f;
        const int edge = int(std::lround(lerp(level, end, t)));
        cv::Mat1b outside = outward < 0 ? s.body.col(x).rowRange(0, std::clamp(edge, 0, s.body.rows))
                                        : s.body.col(x).rowRange(std::clamp(edge + 1, 0, s.body.rows), s.body.rows);
        cut += cv::countNonZero(outside);
        outside.setTo(0);
      }
      return cut;
    };
    if (trim(false) >= min_fringe && root.height > 0) trimmed = true, trim(true);
  }
  if (trimmed && photo) end_body_where_the_photograph_shows(photo->get(), s, length);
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
  // Smoothed over kProfileShare of the length: a kink where a fin's base was
  // cut would show as a crease in the light.
  const double sigma = std::max(1.0, double(kProfileShare) * double(s.tail - s.snout));
  cv::GaussianBlur(t.clone(), t, cv::Size(0, 0), sigma, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(b.clone(), b, cv::Size(0, 0), sigma, 0, cv::BORDER_REPLICATE);
}

// The kind of a fin by where it is on a fish facing left.
FinKind kind_at(const Silhouette& s, const cv::Mat1b& fin, const cv::Rect& box) {
  const cv::Moments m = cv::moments(fin, true);
  const float cx = float(m.m10 / m.m00), cy = float(m.m01 / m.m00);
  // Past the peduncle; a fringe run on past an eel's body's end is its own.
  if (box.x + box.width - 1 > s.peduncle && (s.caudal_top < 0 || cx > float(s.peduncle))) return FinKind::caudal;
  if (cy < s.centre(cx)) return FinKind::dorsal;
  return cx < float(s.snout) + 0.45f * float(s.peduncle - s.snout) ? FinKind::pelvic : FinKind::anal;
}

// No bump outward on the body's edge narrower than kBumpShare of the
// length (a spiny fin's base, or finlets', the slivers gave back): the
// edge's profile opened outward, what it takes away left to the fins. Not
// where the edge is the back's curve under a fin: there a bump is the back
// itself between two finlets or rays, which the slivers gave back above the
// curve, and flattening it would join them.
void flatten_bumps(Silhouette& s) {
  const int n = s.peduncle - s.snout + 1;
  cv::Mat1f top(1, n, -1.0f), bottom(1, n, -1.0f);
  for (int x = s.snout; x <= s.peduncle; ++x)
    if (const cv::Rect r = cv::boundingRect(s.body.col(x)); r.height > 0)
      top(x - s.snout) = float(r.y), bottom(x - s.snout) = float(r.y + r.height - 1);
  const cv::Mat window = cv::Mat::ones(1, std::max(3, int(kBumpShare * float(s.tail - s.snout)) | 1), CV_8U);
  cv::Mat1f top_kept, bottom_kept;
  cv::morphologyEx(top, top_kept, cv::MORPH_CLOSE, window);  // rows grow downward: the back's bumps are minima
  cv::morphologyEx(bottom, bottom_kept, cv::MORPH_OPEN, window);
  for (int x = s.snout; x <= s.peduncle; ++x) {
    if (top(x - s.snout) < 0) continue;
    const bool keep_back = x < int(s.back_curved.size()) && s.back_curved[std::size_t(x)];
    const bool keep_belly = x < int(s.belly_curved.size()) && s.belly_curved[std::size_t(x)];
    for (int y = int(top(x - s.snout)); !keep_back && y < int(top_kept(x - s.snout)); ++y) s.body(y, x) = 0;
    for (int y = int(bottom_kept(x - s.snout)) + 1; !keep_belly && y <= int(bottom(x - s.snout)); ++y) s.body(y, x) = 0;
  }
}

// The thin parts left once the body is whole: fins (cut at the root's column,
// the caudal fin's lobes one fin), or slivers of the body's own outline.
void find_fins(Silhouette& s) {
  const float sliver = std::max(2.5f, kSliverShare * s.radius);
  // Column by column, the outline standing less than a sliver off the body
  // is the body's (a band of it the stem's taper or a fin's curve left out
  // would join the fins beside it into one).
  for (int x = s.snout; x < s.peduncle; ++x) {
    const cv::Rect r = cv::boundingRect(s.body.col(x));
    if (r.height == 0) continue;
    const auto [a, b] = run_through(s.fish, x, float(r.y) + 0.5f * float(r.height), float(s.fish.rows));
    if (float(r.y - a) < sliver)
      for (int y = a; y < r.y; ++y) s.body(y, x) = 1;
    if (float(b - (r.y + r.height - 1)) < sliver)
      for (int y = r.y + r.height; y <= b; ++y) s.body(y, x) = 1;
  }
  flatten_bumps(s);
  cv::Mat1b thin = s.fish & ~s.body;
  if (s.caudal_top < 0) {
    thin.col(s.peduncle).setTo(0);  // the stem's fringes apart from the caudal fin
  } else {                          // the fringes run on past the body's end, apart from the caudal fin between them
    thin.col(s.peduncle).rowRange(s.caudal_top, s.caudal_bottom + 1).setTo(0);
    for (const int row : {s.caudal_top - 1, s.caudal_bottom + 1})
      if (row >= 0 && row < thin.rows) thin.row(row).colRange(s.peduncle, thin.cols).setTo(0);
  }
  cv::Mat1f off_body;
  cv::distanceTransform(1 - s.body, off_body, cv::DIST_L2, cv::DIST_MASK_PRECISE);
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

namespace {

// The fork: the deepest point of the caudal fin's trailing edge between its
// lobes, within a tenth of the length of the axis' height at the peduncle;
// a tail without a notch (truncate, rounded, pointed) has its tip instead
// (the fork length of such a fish is its total length).
float fork_column(const cv::Mat1b& caudal, const Silhouette& s, float length) {
  const int axis = int(std::lround(s.centre(float(s.peduncle)))), band = std::max(2, int(0.1f * length));
  const float lobe = std::max(2.0f, kNotchShare * length);
  // The trailing edge: each row's last column of the caudal, -1 where it has none.
  std::vector<int> edge;
  for (int y = axis - band; y <= axis + band; ++y) {
    int last = -1;
    if (y >= 0 && y < caudal.rows)
      for (int x = caudal.cols - 1; x > s.peduncle; --x)
        if (caudal(y, x)) {
          last = x;
          break;
        }
    edge.push_back(last);
  }
  const int mid = band;  // the axis' row in `edge`
  int notch = mid;       // the edge's most forward row near the axis, where the caudal is
  for (int k = 0; k < int(edge.size()); ++k)
    if (edge[std::size_t(k)] >= 0 && std::abs(k - mid) <= band / 2 &&
        (edge[std::size_t(notch)] < 0 || edge[std::size_t(k)] < edge[std::size_t(notch)]))
      notch = k;
  const int deepest = edge[std::size_t(notch)];
  int above = -1, below = -1;  // the lobes' last columns
  for (int k = 0; k < int(edge.size()); ++k) {
    int& lobe_edge = k < notch ? above : below;
    lobe_edge = std::max(lobe_edge, edge[std::size_t(k)]);
  }
  if (deepest >= 0 && float(above - deepest) > lobe && float(below - deepest) > lobe) return float(deepest);
  return float(s.tail);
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

Silhouette split_silhouette(const cv::Mat1b& fish, View view, const PhotoGradients* photo, bool flatfish) {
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
  if (view == View::side)
    uncover_broad_fins(s, length, flatfish && photo ? &photo->get() : nullptr), trim_elongate_fringes(s, length, photo);
  body_profile(s);
  find_fins(s);
  body_profile(s);  // with the slivers given back
  s.fork = float(s.tail);
  if (!s.fins.empty() && s.fins[0].kind == FinKind::caudal) s.fork = fork_column(s.fins[0].mask, s, length);
  return s;
}

void tail_into_body(Silhouette& s) {
  s.body = s.body.clone();
  for (auto f = s.fins.begin(); f != s.fins.end();)
    if (f->kind == FinKind::caudal) s.body.setTo(1, f->mask), f = s.fins.erase(f);
    else ++f;
  s.peduncle = s.tail;
  body_profile(s);
  s.fork = float(s.tail);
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
