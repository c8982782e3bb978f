// Broad fins (photo_silhouette.h's uncover_broad_fins): a fin broader than
// the opening's disc, found at the concave corner where its leading edge
// meets the back or the belly, with the back's own curve carried on under it.
#include <algorithm>
#include <cmath>

#include "core/smoothing.h"
#include "fish/photo_fin_base.h"
#include "fish/photo_silhouette.h"

namespace finray::fish {
namespace {

// One edge of the silhouette (the back or the belly), column by column
// from the snout to the peduncle: how far out the outline and the body
// stand, in rows (up the image for the back, down for the belly).
struct Edge {
  std::vector<float> out, in;
  std::vector<char> body;  // whether the column holds any of the fish (out and in 0 where not)
  int k = 3;               // the window over which slopes and turns are taken, columns
  int wide = 4;            // the wider window a fin's leading corner may turn over (kCornerWideShare)
  float slope(int x0, int x1) const { return (out[std::size_t(x1)] - out[std::size_t(x0)]) / float(x1 - x0); }
  // The outline's turn outward at x over `w` columns either side, degrees:
  // a concave corner where it is large.
  float turn(int x, int w) const {
    w = std::min({w, x, int(out.size()) - 1 - x});
    return w < 1 ? 0.0f : float((std::atan(slope(x, x + w)) - std::atan(slope(x - w, x))) * 180 / CV_PI);
  }
  float turn(int x) const { return turn(x, k); }
  // A fin's leading corner: the outline turns by kCornerDeg over either
  // window (a corner rounded over the narrow one's ends turns by it over the
  // wide one; the barramundi's anal fin turns by 30.0 degrees over the narrow).
  float corner_deg = kCornerDeg;  // a leading corner's turn (kFringeCornerDeg on a flatfish)
  bool leading_corner(int x) const { return turn(x) >= corner_deg || turn(x, wide) >= corner_deg; }
};

// Where a column has no opened body (a slender head, thinner than the
// opening's disc), its outline is the body's own.
Edge edge_of(const Silhouette& s, int outward, int k, int wide) {
  const std::size_t n = std::size_t(s.peduncle + 1);
  Edge e{std::vector<float>(n, 0), std::vector<float>(n, 0), std::vector<char>(n, 0), k, wide};
  for (int x = s.snout; x <= s.peduncle; ++x) {
    const cv::Rect r = cv::boundingRect(s.body.col(x)), whole = cv::boundingRect(s.fish.col(x));
    const cv::Rect& through = r.height > 0 ? r : whole;
    if (through.height == 0) continue;
    const auto [a, b] = run_through(s.fish, x, float(through.y) + 0.5f * float(through.height), float(s.fish.rows));
    e.out[std::size_t(x)] = outward < 0 ? -float(a) : float(b);
    e.in[std::size_t(x)] = r.height == 0 ? e.out[std::size_t(x)]
                           : outward < 0 ? -float(r.y)
                                         : float(r.y + r.height - 1);
    e.body[std::size_t(x)] = 1;
  }
  return e;
}

// The back before a fin's lead carried on: the quadratic fitted to the
// body's edge over kBackFitShare of the length before it (on the back, where
// a spiny fin's notches are), no higher than the level there, or its tangent
// where it rises. Not on the belly: behind a pelvic fin the quadratic of the
// throat curls inward, where the belly goes on (the barramundi on a dark
// background lost its pelvic fin to the anal so).
struct BackAhead {
  double c0 = 0, c1 = 0, c2 = 0, level = 0, rise = 0;
  int lead = 0;
  float at(int x) const {
    const double t = x - lead;
    return float(std::min(level + rise * t, c0 + (c1 + c2 * t) * t));
  }
};

BackAhead back_ahead(const Edge& e, int lead, float length, bool on_back) {
  // The tangent the flatter of the edge's slopes at the corner and further
  // forward: at the corner the opened body may round away.
  const int k = e.k, from = std::max(0, lead - int(kBackFitShare * length)), to = lead - k / 2;
  BackAhead b{.level = e.in[std::size_t(lead)],
              .rise = std::max({0.0f, (e.in[std::size_t(lead)] - e.in[std::size_t(lead - k)]) / float(k),
                                (e.in[std::size_t(lead - k)] - e.in[std::size_t(lead - 3 * k)]) / float(2 * k)}),
              .lead = lead};
  b.c0 = b.level, b.c1 = b.rise;
  if (!on_back || to - from < 3) return b;
  cv::Mat1d A(to - from, 3), y(to - from, 1), c;
  for (int x = from; x < to; ++x) {
    const double t = x - lead;
    A(x - from, 0) = 1, A(x - from, 1) = t, A(x - from, 2) = t * t, y(x - from) = e.in[std::size_t(x)];
  }
  cv::solve(A, y, c, cv::DECOMP_SVD);
  b.c0 = c(0), b.c1 = c(1), b.c2 = c(2);
  return b;
}

// The base of the fin whose leading corner is `lead` (its corner's columns
// end at `from`). It ends where the back shows again: the first valley of
// the outline behind it, or the first concave corner (its trailing edge
// meeting the back), that is the body's: the opened body reaches it, and it
// is not above the back carried on (a notch between a fin's spines stands
// above it). Else the fin runs on into the peduncle.
int fin_trail(const Edge& e, int lead, int from, int last, int peduncle, float tolerance, float length, bool on_back) {
  const BackAhead back = back_ahead(e, lead, length, on_back);
  for (int x = from + e.k; x < last; ++x) {
    bool valley = true;
    for (int j = 1; j <= e.k / 2 && valley; ++j)
      valley = e.out[std::size_t(x)] <= std::min(e.out[std::size_t(x - j)], e.out[std::size_t(x + j)]);
    const bool corner = e.turn(x) >= kCornerDeg;
    if ((valley || corner) && e.in[std::size_t(x)] >= e.out[std::size_t(x)] - tolerance &&
        e.out[std::size_t(x)] <= back.at(x) + tolerance)
      return x;
  }
  return peduncle;
}

// The curve of the back under the fins' spans: the Whittaker smoother
// through the outline where it is the body's (the opened body reaches it,
// outside the spans; a column in a span once the curve passes over it, as
// a notch between two fins), pinned to the stem's edge at the peduncle.
std::vector<float> back_curve(const Edge& e, const std::vector<std::pair<int, int>>& spans, int snout, int peduncle,
                              float tolerance, float length) {
  auto body_reaches = [&](int x) {
    return e.body[std::size_t(x)] && e.in[std::size_t(x)] >= e.out[std::size_t(x)] - tolerance;
  };
  std::vector<float> w(e.out.size(), 0), y = e.out;
  for (int x = snout; x <= peduncle; ++x) w[std::size_t(x)] = body_reaches(x) ? 1.0f : 0.0f;
  for (const auto& [lead, trail] : spans)
    for (int x = lead - e.k / 2; x < trail; ++x) w[std::size_t(x)] = 0;
  const double scale = kBackShare * length, lambda = scale * scale * scale * scale;
  y[std::size_t(peduncle)] = e.in[std::size_t(peduncle)], w[std::size_t(peduncle)] = float(lambda);
  std::vector<float> z = whittaker(y, w, lambda);
  for (int pass = 0; pass < 4; ++pass) {
    bool more = false;
    for (const auto& [lead, trail] : spans)
      for (int x = lead - e.k / 2; x < trail; ++x)
        if (w[std::size_t(x)] == 0 && body_reaches(x) && e.out[std::size_t(x)] <= z[std::size_t(x)] + 0.5f)
          w[std::size_t(x)] = 1, more = true;
    if (!more) break;
    z = whittaker(y, w, lambda);
  }
  return z;
}

// Two fins found on one edge are one where the outline between them stands
// beyond the back's curve under both (a spiny dorsal's last spines and the
// notch before its soft part, when a notch between its spines passed for
// the back showing again): the gap is fin, not back. Where the back shows
// between them (two dorsals apart), the outline there lies on the curve.
void join_notched_spans(const Edge& e, std::vector<std::pair<int, int>>& spans, int snout, int peduncle,
                        float tolerance, float length) {
  for (std::size_t i = 0; i + 1 < spans.size();) {
    const int from = spans[i].second, to = spans[i + 1].first - e.k / 2;  // the gap between them
    if (to <= from) {  // none: the second fin rises where the first ends
      ++i;
      continue;
    }
    std::vector<std::pair<int, int>> joined = spans;
    joined[i].second = joined[i + 1].second;
    joined.erase(joined.begin() + std::ptrdiff_t(i) + 1);
    const std::vector<float> z = back_curve(e, joined, snout, peduncle, tolerance, length);
    int beyond = 0;
    for (int x = from; x < to; ++x) beyond += e.out[std::size_t(x)] > z[std::size_t(x)] + tolerance;
    if (2 * beyond > to - from) spans = std::move(joined);
    else ++i;
  }
}

// Where the photograph shows the base of the fin over columns [first,
// last) (fin_base), the body's edge there is that base rather than the
// curve carried on (`z`, outward, as back_curve gives it): sought no deeper
// than the curve, and a sliver beyond.
void base_from_photo(const Gradients& photo, const Edge& e, int outward, int first, int last, float sliver,
                     std::vector<float>& z) {
  OutlineRun run{.first = first, .last = last, .inward = -outward};
  float deepest = 0;
  for (int x = first; x < last; ++x) {
    run.outline.push_back(float(outward) * e.out[std::size_t(x)]);
    deepest = std::max(deepest, e.out[std::size_t(x)] - z[std::size_t(x)]);
  }
  const std::optional<std::vector<float>> base = fin_base(photo, run, int(std::ceil(deepest + sliver)), sliver);
  if (!base) return;
  for (int x = first; x < last; ++x)
    z[std::size_t(x)] = std::max(z[std::size_t(x)], e.out[std::size_t(x)] - (*base)[std::size_t(x - first)]);
}

}  // namespace

void uncover_broad_fins(Silhouette& s, float length, const Gradients* flatfish) {
  const int k = std::max(3, int(kCornerShare * length)), wide = std::max(4, int(kCornerWideShare * length));
  // A flatfish's dorsal fringe may begin over its eyes.
  const int first = std::max(s.snout + int((flatfish ? 0.0f : 0.2f) * length), s.snout + 3 * k), last = s.peduncle - k;
  if (last - first < 4 * k) return;
  const float tolerance = std::max(2.5f, kSliverShare * s.radius);
  for (int outward : {-1, 1}) {  // the back, the belly
    Edge e = edge_of(s, outward, k, wide);
    if (flatfish) e.corner_deg = kFringeCornerDeg;
    std::vector<std::pair<int, int>> spans;  // each fin's lead and trail
    for (int x = first; x < last;) {
      if (!e.leading_corner(x)) {
        ++x;
        continue;
      }
      int lead = x;  // the sharpest of the corner's columns
      for (; x < last && e.leading_corner(x); ++x)
        if (e.turn(x) > e.turn(lead)) lead = x;
      // A flatfish's fringes run on to its tail: their rays' ends notch the outline.
      spans.emplace_back(
          lead, flatfish ? s.peduncle : fin_trail(e, lead, x, last, s.peduncle, tolerance, length, outward < 0));
      // The trail's own corner (the fin's trailing edge meeting the back) is
      // the next fin's lead only where the outline rises outward after it.
      x = std::max(x, spans.back().second);
      int end = x, sharpest = x;
      for (; end < last && e.turn(end) >= kCornerDeg; ++end)
        if (e.turn(end) > e.turn(sharpest)) sharpest = end;
      if (end > x && (sharpest + k >= last || e.slope(sharpest, sharpest + k) <= 0)) x = end;
    }
    if (spans.empty()) continue;
    // On the back only: on the belly a pelvic fin's tip hangs over the gap
    // before the anal fin, and the two would be joined.
    if (outward < 0 && !flatfish) join_notched_spans(e, spans, s.snout, s.peduncle, tolerance, length);
    std::vector<float> z = back_curve(e, spans, s.snout, s.peduncle, tolerance, length);
    if (flatfish)
      for (const auto& [lead, trail] : spans) base_from_photo(*flatfish, e, outward, lead - k / 2, trail, tolerance, z);
    std::vector<bool>& curved = outward < 0 ? s.back_curved : s.belly_curved;
    curved.assign(std::size_t(s.body.cols), false);
    for (const auto& [lead, trail] : spans)
      for (int c = lead - k / 2; c < trail; ++c) {
        curved[std::size_t(c)] = true;
        const float edge = std::min(z[std::size_t(c)], e.out[std::size_t(c)]) + 0.5f;  // never beyond the outline
        for (int row = 0; row < s.body.rows; ++row) {
          const float at = outward < 0 ? -float(row) : float(row);
          if (at > edge || at > e.in[std::size_t(c)]) s.body(row, c) = at <= edge;
        }
      }
  }
}

}  // namespace finray::fish
