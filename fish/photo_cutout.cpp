// The fish cut out of its photograph's background (fish/photo.h, cut_out).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fish/photo.h"
#include "fish/photo_image.h"

namespace finray::fish {
namespace {

// The border band the background is estimated from, as a share of the
// image's shorter side, and the samples taken from it at most.
constexpr float kBorderShare = 0.03f;
constexpr int kBorderSamples = 20000;
// A pixel is the fish where its colour differs from the background by more
// than kSeedNoise times the background's noise (and kSeedContrast of white,
// in sRGB), or by kGrowNoise / kGrowContrast next to such a pixel
// (hysteresis, as Canny's edges: a pale belly on a white table stays whole).
constexpr float kSeedNoise = 8, kSeedContrast = 0.10f;
constexpr float kGrowNoise = 4, kGrowContrast = 0.045f;
// The background's channels into the fish (close_channels): narrower than
// a disc of this radius, reaching further than this from the background
// it passes, pixels.
constexpr int kChannelRadius = 2;
constexpr float kChannelDepth = 6;
// The outline's bites (fill_bites): bridged by a disc of this share of the
// fish's length, the fish where it differs from the background by this many
// times its noise (and this share of white) and is nearer the fish's colour,
// in parts of this share of the fish's area at least.
constexpr float kBiteReach = 0.01f, kBiteNoise = 3, kBiteContrast = 0.015f, kBiteArea = 0.0005f;
// A second object this large against the largest is a second fish.
constexpr float kSecondFish = 0.25f;
constexpr int kMinFishPixels = 100;  // the fish's length, at least

Vec3f colour_at(const cv::Mat3f& img, int x, int y) {
  const cv::Vec3f c = img(y, x);
  return {c[0], c[1], c[2]};
}

// The quadratic in the normalised pixel position (x, y in [-1, 1]) whose six
// terms model a smooth background: a plain colour, a gradient, a vignette.
void quadratic_terms(float x, float y, float* t) {
  t[0] = 1, t[1] = x, t[2] = y, t[3] = x * x, t[4] = x * y, t[5] = y * y;
}

struct Background {
  cv::Mat coeffs;  // 6 x 3, per channel
  float noise = 0;
  Vec3f mean;
  Vec3f at(float x, float y) const {
    float t[6];
    quadratic_terms(x, y, t);
    Vec3f c{};
    for (int k = 0; k < 6; ++k)
      c += Vec3f{coeffs.at<float>(k, 0), coeffs.at<float>(k, 1), coeffs.at<float>(k, 2)} * t[k];
    return c;
  }
};

// The background fitted to the image's border band by least squares,
// refitted twice without the samples far from the fit (a label, a scale
// bar, a fin that reaches the border), its noise the residuals' robust spread.
Background fit_background(const cv::Mat3f& img) {
  const int w = img.cols, h = img.rows;
  const int band = std::max(2, int(kBorderShare * float(std::min(w, h))));
  std::vector<cv::Point> samples;
  const long perimeter_pixels = 2L * band * (w + h);
  const int step = std::max(1, int(std::sqrt(double(perimeter_pixels) / kBorderSamples)));
  for (int y = 0; y < h; y += step)
    for (int x = 0; x < w; x += step)
      if (x < band || y < band || x >= w - band || y >= h - band) samples.push_back({x, y});
  std::vector<bool> inlier(samples.size(), true);
  Background bg;
  auto nx = [&](int x) { return w > 1 ? 2 * float(x) / float(w - 1) - 1 : 0.0f; };
  auto ny = [&](int y) { return h > 1 ? 2 * float(y) / float(h - 1) - 1 : 0.0f; };
  for (int pass = 0; pass < 3; ++pass) {
    cv::Mat A(0, 6, CV_32F), B(0, 3, CV_32F);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!inlier[i]) continue;
      float t[6];
      quadratic_terms(nx(samples[i].x), ny(samples[i].y), t);
      A.push_back(cv::Mat(1, 6, CV_32F, t));
      const cv::Vec3f c = img(samples[i]);
      B.push_back(cv::Mat(cv::Matx13f(c[0], c[1], c[2])));
    }
    if (A.rows < 12) break;
    cv::solve(A, B, bg.coeffs, cv::DECOMP_SVD);
    std::vector<float> residual(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      residual[i] = distance(colour_at(img, samples[i].x, samples[i].y), bg.at(nx(samples[i].x), ny(samples[i].y)));
    }
    std::vector<float> in;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (inlier[i]) in.push_back(residual[i]);
    std::nth_element(in.begin(), in.begin() + std::ptrdiff_t(in.size() / 2), in.end());
    // The median of a 3-channel residual's length is about 1.54 sigma of one channel.
    bg.noise = in[in.size() / 2] / 1.54f;
    const float keep = std::max(4 * bg.noise, 0.03f);
    for (std::size_t i = 0; i < samples.size(); ++i) inlier[i] = residual[i] < keep;
  }
  bg.mean = bg.at(0, 0);
  return bg;
}

// A soft shadow on the background (a catalogue photograph's drop shadow),
// taken off the fish where the photograph is said to have one
// (PhotoOptions::drop_shadow): the background darkened with its hue kept,
// under an edge far softer than the fish's outline. It is reached from the
// background by steps of less than the image's longer side over
// kShadowSpread (at most kShadowStepMax) through pixels within kShadowHue (or
// 4 times the noise) of the background's colour darkened, no darker than
// kShadowDarkest of it, on a light background (kShadowOnLight: on a dark one
// a shadow barely shows). A fish's outline is a step of its whole contrast
// within two pixels, even a pale fin's (0.1 of white over 2.5 pixels); a
// shadow blurred by 0.7 % of the image's side, darkening by half, steps by a
// twentieth of that.
constexpr float kShadowSpread = 40, kShadowStepMax = 0.02f, kShadowHue = 0.015f, kShadowDarkest = 0.35f,
                kShadowOnLight = 0.6f;
// A shadow lies along the fish's outline: it is entered from the background
// along a front as long as its edge against the fish, within kShadowGate
// times, and it is broad (kShadowThickness pixels across) and large
// (kShadowShare of the fish).
constexpr float kShadowGate = 3, kShadowThickness = 3, kShadowShare = 0.01f;

// The pixels of `fish` reached from outside it through a soft shadow.
cv::Mat1b reach_shadow(const cv::Mat3f& img, const cv::Mat3f& background, float noise, float step,
                       const cv::Mat1b& fish) {
  const int w = img.cols, h = img.rows;
  const float hue = std::max(kShadowHue, 4 * noise);
  auto shadow_like = [&](int x, int y) {
    const Vec3f c = colour_at(img, x, y), b = colour_at(background, x, y);
    const float s = dot(c, b) / std::max(dot(b, b), 1e-6f);  // the background times s
    return luminance(b) >= kShadowOnLight && s >= kShadowDarkest && s < 1 && distance(c, b * s) <= hue;
  };
  cv::Mat1b shadow(h, w, std::uint8_t(0));
  std::vector<cv::Point> queue;
  auto around = [&](int x0, int y0) {  // the pixels reached from (x0, y0), off the fish or in its shadow
    for (int y1 = std::max(0, y0 - 1); y1 <= std::min(h - 1, y0 + 1); ++y1)
      for (int x1 = std::max(0, x0 - 1); x1 <= std::min(w - 1, x0 + 1); ++x1)
        if (fish(y1, x1) && !shadow(y1, x1) && shadow_like(x1, y1) &&
            distance(colour_at(img, x0, y0), colour_at(img, x1, y1)) <= step)
          shadow(y1, x1) = 1, queue.push_back({x1, y1});
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!fish(y, x)) around(x, y);
  for (std::size_t next = 0; next < queue.size(); ++next) around(queue[next].x, queue[next].y);
  return shadow;
}

// The parts of what was reached that lie along the outline, broad and large
// (kShadowGate, kShadowThickness, kShadowShare). A part entered by a narrow
// gate is a pale fin of the background's grey and the belly beyond it,
// entered by the fin's faint edge and ending raggedly inside the fish; a
// sliver, a pale belly's blurred outline; a small part, a bite of the fish.
void keep_shadows_along_the_outline(const cv::Mat1b& fish, cv::Mat1b& shadow) {
  const int w = fish.cols, h = fish.rows, fish_area = cv::countNonZero(fish);
  const Components parts = components(shadow);
  std::vector<int> front(parts.area.size(), 0), edge(parts.area.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!shadow(y, x)) continue;
      bool off = false, on = false;  // next to the background, next to the fish
      for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v)
        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u)
          off = off || !fish(v, u), on = on || (fish(v, u) && !shadow(v, u));
      const auto k = std::size_t(parts.labels(y, x));
      front[k] += off, edge[k] += on;
    }
  cv::Mat1f inside;
  cv::distanceTransform(shadow, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<float> thickness(parts.area.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float& t = thickness[std::size_t(parts.labels(y, x))];
      t = std::max(t, inside(y, x));
    }
  std::vector<std::uint8_t> kept(parts.area.size(), 0);
  for (std::size_t i = 1; i < parts.area.size(); ++i)
    kept[i] = float(edge[i]) <= kShadowGate * float(front[i]) && thickness[i] >= kShadowThickness &&
              float(parts.area[i]) >= kShadowShare * float(fish_area);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) shadow(y, x) = kept[std::size_t(parts.labels(y, x))];
}

// The fish's outline against its shadow, as against the background: where
// its difference from the shadow beside it is at least half the greatest
// within 3 pixels (the middle of the edge's blur).
void outline_against_shadow(const cv::Mat3f& img, const cv::Mat1b& shadow, cv::Mat1b& fish) {
  const int w = img.cols, h = img.rows;
  cv::Mat3f shade(h, w, cv::Vec3f(0, 0, 0)), shade_sum;
  img.copyTo(shade, shadow);
  cv::Mat1f weight, weight_sum, d(h, w, 0.0f), nearby;
  shadow.convertTo(weight, CV_32F);
  cv::boxFilter(shade, shade_sum, -1, {7, 7}, {-1, -1}, false);
  cv::boxFilter(weight, weight_sum, -1, {7, 7}, {-1, -1}, false);
  fish.setTo(0, shadow);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (fish(y, x) && weight_sum(y, x) > 0)
        d(y, x) = distance(colour_at(img, x, y), colour_at(shade_sum, x, y) / weight_sum(y, x));
  cv::dilate(d, nearby, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (fish(y, x) && weight_sum(y, x) > 0 && d(y, x) < 0.5f * nearby(y, x)) fish(y, x) = 0;
}

void drop_soft_shadow(const cv::Mat3f& img, const cv::Mat3f& background, float noise, cv::Mat1b& fish) {
  const float step = std::min(kShadowStepMax, kShadowSpread / float(std::max(img.cols, img.rows)));
  cv::Mat1b shadow = reach_shadow(img, background, noise, step, fish);
  keep_shadows_along_the_outline(fish, shadow);
  if (cv::countNonZero(shadow) > 0) outline_against_shadow(img, shadow, fish);
}

// Where the fish's colours come within the thresholds of the background's
// (a lilac throat and a bright gill line on a grey gradient), the
// background reaches into it by channels a few pixels wide, and through
// them cuts whole regions of the fish away. A channel is background that a
// disc of kChannelRadius cannot pass. The background the disc passes from
// the image's border is the background; what it passes only inside the
// fish, and every channel that leads there or runs more than kChannelDepth
// from the background, is the fish (a notch of the outline, between a
// tuna's finlets, ends within that).
void close_channels(cv::Mat1b& fish) {
  const cv::Mat1b background = 1 - fish;
  cv::Mat1b open;
  cv::morphologyEx(background, open, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * kChannelRadius + 1, 2 * kChannelRadius + 1}));
  const cv::Mat1b channels = background & (1 - open);
  if (cv::countNonZero(channels) == 0) return;
  // The open background's parts that reach the border, and those enclosed by the fish and its channels.
  const Components parts = components(open);
  std::vector<std::uint8_t> outer(parts.area.size(), 0);
  for (int y = 0; y < fish.rows; ++y)
    for (int x = 0; x < fish.cols; ++x)
      if (y == 0 || x == 0 || y == fish.rows - 1 || x == fish.cols - 1) outer[std::size_t(parts.labels(y, x))] = 1;
  cv::Mat1b outside(fish.size()), inside(fish.size());
  for (int i = 0; i < int(fish.total()); ++i) {
    const int k = parts.labels(i);
    outside(i) = k > 0 && outer[std::size_t(k)], inside(i) = k > 0 && !outer[std::size_t(k)];
  }
  cv::Mat1f from_outside;
  cv::distanceTransform(1 - outside, from_outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::dilate(inside, inside, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const Components c = components(channels);
  std::vector<std::uint8_t> in_fish(c.area.size(), 0);
  for (int i = 0; i < int(fish.total()); ++i)
    if (const int k = c.labels(i); k > 0 && (inside(i) || from_outside(i) > kChannelDepth)) in_fish[std::size_t(k)] = 1;
  for (int i = 0; i < int(fish.total()); ++i)
    if (in_fish[std::size_t(c.labels(i))] || (inside(i) && background(i) && !channels(i))) fish(i) = 1;
}

// Where the fish's edge comes within the thresholds of the background (the
// lilac throat on a grey gradient), the outline's rule bites into it: the
// closing of the fish by a disc of kBiteReach of its length bridges the
// bite. A pixel there is the fish's colour where it differs from the
// background by more than `noise` (and kBiteContrast) and is nearer the
// fish's own colour about it (the fish's pixels' mean, weighed by a Gaussian
// of the disc's radius) than the background's; a bridged part most of whose
// pixels are is a bite, and they are the fish. A notch of the outline, or
// the soft edge of a dark fin on white, is nearer the background; the soft
// edge where a dark fin meets the body on a dark background is a part too
// small (kBiteArea).
void fill_bites(const cv::Mat3f& img, const cv::Mat1f& d, float noise, cv::Mat1b& fish) {
  const cv::Mat1b whole = largest_component(fish);
  const cv::Rect box = cv::boundingRect(whole);
  const int r = std::max(1, int(kBiteReach * float(std::max(box.width, box.height))));
  const float least_part = kBiteArea * float(cv::countNonZero(whole));
  cv::Mat1b closed;
  cv::morphologyEx(fish, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
  const cv::Mat1b gap = closed & (1 - fish);
  if (cv::countNonZero(gap) == 0) return;
  cv::Mat1f weight;
  fish.convertTo(weight, CV_32F);
  cv::Mat3f colour;
  cv::merge(std::vector<cv::Mat>{weight, weight, weight}, colour);
  colour = img.mul(colour);
  const double sigma = std::max(2, r);
  cv::GaussianBlur(colour, colour, cv::Size(0, 0), sigma);
  cv::GaussianBlur(weight, weight, cv::Size(0, 0), sigma);
  const float least = std::max(noise, kBiteContrast);
  cv::Mat1b fishlike(fish.size(), 0);
  for (int y = 0; y < fish.rows; ++y)
    for (int x = 0; x < fish.cols; ++x)
      fishlike(y, x) = gap(y, x) && d(y, x) > least && weight(y, x) > 0 &&
                       distance(colour_at(img, x, y), colour_at(colour, x, y) / weight(y, x)) < d(y, x);
  // A bridged part is a bite where most of it is the fish's, and it is no
  // corner's soft edge (where a fin meets the body) but a part of some size.
  const Components parts = components(gap);
  std::vector<int> like(parts.area.size(), 0);
  for (int i = 0; i < int(fish.total()); ++i) like[std::size_t(parts.labels(i))] += fishlike(i);
  for (int i = 0; i < int(fish.total()); ++i) {
    const auto k = std::size_t(parts.labels(i));
    if (fishlike(i) && 2 * like[k] > parts.area[k] && float(parts.area[k]) >= least_part) fish(i) = 1;
  }
}

// The fish against a background estimated from the border.
cv::Mat1b against_background(const cv::Mat3f& linear, bool drop_shadow, Cutout& out) {
  cv::Mat3f img;  // in sRGB's encoding, where differences read as they look
  cv::pow(cv::max(linear, 0.0), 1 / 2.2, img);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);  // sensor noise, JPEG's blocks
  const Background bg = fit_background(img);
  out.background = {std::pow(std::max(bg.mean.x, 0.0f), 2.2f), std::pow(std::max(bg.mean.y, 0.0f), 2.2f),
                    std::pow(std::max(bg.mean.z, 0.0f), 2.2f)};
  out.noise = bg.noise;
  const float seed = std::max(kSeedNoise * bg.noise, kSeedContrast);
  const float grow = std::max(kGrowNoise * bg.noise, kGrowContrast);
  const int w = img.cols, h = img.rows;
  cv::Mat1f d(h, w);
  cv::Mat3f background;  // the fit, pixel by pixel, where a shadow is looked for
  if (drop_shadow) background.create(h, w);
  for (int y = 0; y < h; ++y) {
    const float fy = h > 1 ? 2 * float(y) / float(h - 1) - 1 : 0.0f;
    for (int x = 0; x < w; ++x) {
      const Vec3f b = bg.at(w > 1 ? 2 * float(x) / float(w - 1) - 1 : 0.0f, fy);
      if (drop_shadow) background(y, x) = {b.x, b.y, b.z};
      d(y, x) = distance(colour_at(img, x, y), b);
    }
  }
  // The outline where the difference is half its nearby greatest (the
  // middle of the edge's blur), not where it first passes the threshold.
  cv::Mat1f nearby;
  cv::dilate(d, nearby, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  const cv::Mat1b strong = d > seed, weak = (d > grow) & (d >= 0.5f * nearby);
  // The weak pixels connected to a strong one.
  const Components c = components(weak);
  std::vector<std::uint8_t> seeded(c.area.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (strong(y, x) && c.labels(y, x) > 0) seeded[std::size_t(c.labels(y, x))] = 1;
  cv::Mat1b fish(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) fish(y, x) = seeded[std::size_t(c.labels(y, x))];
  if (drop_shadow) drop_soft_shadow(img, background, bg.noise, fish);
  // Specks of noise off, and the outline's pixel-wide gaps closed.
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  cv::morphologyEx(fish, fish, cv::MORPH_OPEN, disc);
  cv::morphologyEx(fish, fish, cv::MORPH_CLOSE, disc);
  close_channels(fish);
  fill_bites(img, d, kBiteNoise * bg.noise, fish);
  return fish;
}

std::string size_text(int w, int h) { return std::to_string(w) + " x " + std::to_string(h); }

}  // namespace

Components components(const cv::Mat1b& mask) {
  Components c;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, c.labels, stats, centroids, 8, CV_32S);
  for (int i = 0; i < n; ++i) {
    c.area.push_back(i == 0 ? 0 : stats.at<int>(i, cv::CC_STAT_AREA));
    c.box.emplace_back(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
  }
  return c;
}

cv::Mat1b fill_holes(const cv::Mat1b& mask) {
  cv::Mat1b padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat1b outside = padded.clone();
  cv::floodFill(outside, cv::Point(0, 0), 2);
  cv::Mat1b filled = mask.clone();
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) filled(y, x) = outside(y + 1, x + 1) != 2;
  return filled;
}

cv::Mat1b largest_component(const cv::Mat1b& mask, int* second_area) {
  const Components c = components(mask);
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.area.size(); ++i)
    if (c.area[i] > c.area[best]) best = i;
  int second = 0;
  for (std::size_t i = 1; i < c.area.size(); ++i)
    if (i != best) second = std::max(second, c.area[i]);
  if (second_area) *second_area = second;
  cv::Mat1b out(mask.size(), std::uint8_t(0));
  if (best > 0) out.setTo(1, c.labels == int(best));
  return out;
}

Cutout cut_out(const PhotoImage& photo, const PhotoImage* mask, bool drop_shadow) {
  Cutout out;
  out.width = photo.width, out.height = photo.height;
  const std::string& file = photo.name;
  if (photo.width < 1 || photo.height < 1) throw std::runtime_error(file + ": the image is empty");
  cv::Mat1b fish;
  if (mask) {
    if (mask->width * photo.height != mask->height * photo.width)
      throw std::runtime_error(mask->name + ": the mask is " + size_text(mask->width, mask->height) +
                               " pixels, the photograph " + file + " is " + size_text(photo.width, photo.height) +
                               ": give a mask of the photograph's size (white where the fish is)");
    cv::Mat1b m(mask->height, mask->width);
    for (int i = 0; i < m.rows * m.cols; ++i) m(i) = luminance(mask->rgb[std::size_t(i)]) > 0.5f;
    if (mask->width != photo.width) {
      cv::resize(m, m, {photo.width, photo.height}, 0, 0, cv::INTER_NEAREST);
      out.warnings.push_back(mask->name + ": the mask is resized to the photograph's " +
                             size_text(photo.width, photo.height) + " pixels");
    }
    fish = m;
    out.source = Cutout::Source::mask_image;
  } else if (!photo.alpha.empty() && *std::min_element(photo.alpha.begin(), photo.alpha.end()) < 0.5f) {
    fish = cv::Mat1b(photo.height, photo.width);
    for (int i = 0; i < fish.rows * fish.cols; ++i) fish(i) = photo.alpha[std::size_t(i)] > 0.5f;
    out.source = Cutout::Source::alpha;
  } else {
    fish = against_background(to_mat(photo), drop_shadow, out);
  }
  const char* advice =
      out.source == Cutout::Source::background
          ? "give the fish on a plain background (where a soft shadow of it lies there: "
            "fish.photo.drop_shadow, --drop-shadow), or a mask (fish.photo.mask: white where the fish is)"
          : "check the mask";
  int second = 0;
  fish = fill_holes(largest_component(fish, &second));
  const int area = cv::countNonZero(fish);
  if (area == 0) throw std::runtime_error(file + ": no fish found: " + advice);
  if (second > kSecondFish * float(area))
    throw std::runtime_error(file + ": two fish (or more) found, of " + std::to_string(area) + " and " +
                             std::to_string(second) + " pixels: crop the photograph to one fish, or " + advice);
  const cv::Rect box = cv::boundingRect(fish);
  if (std::max(box.width, box.height) < kMinFishPixels)
    throw std::runtime_error(file + ": the fish is only " + std::to_string(std::max(box.width, box.height)) +
                             " pixels long; finray needs " + std::to_string(kMinFishPixels) +
                             " at least: give a larger photograph");
  // A fish that reaches the border was cut off by it (or its outline is lost there).
  const char* edges[4] = {"left", "right", "top", "bottom"};
  const int touching[4] = {cv::countNonZero(fish.col(0)), cv::countNonZero(fish.col(fish.cols - 1)),
                           cv::countNonZero(fish.row(0)), cv::countNonZero(fish.row(fish.rows - 1))};
  for (int e = 0; e < 4; ++e) {
    if (touching[e] <= 2) continue;
    const std::string what = file + ": the fish touches the image's " + edges[e] + " edge";
    if (out.source == Cutout::Source::background)
      throw std::runtime_error(what +
                               ", so it is cut off there (or the background is not plain): give a "
                               "photograph of the whole fish with a margin around it, or " +
                               advice);
    out.warnings.push_back(what + ": if it is cut off there, so is the fish finray builds");
  }
  if (second > 0)
    out.warnings.push_back(file +
                           ": smaller objects beside the fish (a label, a scale bar?) are ignored, the "
                           "largest of " +
                           std::to_string(second) + " pixels");
  out.mask.assign(fish.begin(), fish.end());
  return out;
}

}  // namespace finray::fish
