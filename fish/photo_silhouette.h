// A fish's side silhouette split into its body and its fins (fish/photo.h):
// the fins are the thin parts, what a morphological opening by a disc of
// kOpenShare of the silhouette's largest inscribed radius takes away; the
// tail's thin part is cut at the peduncle, its narrowest column, into the
// body's stem and the caudal fin; a fin broader than the disc, which the
// opening keeps, is found at the concave corner of its leading edge.
// Private to the photo fish's sources.
#pragma once

#include <utility>
#include <vector>

#include "fish/photo_image.h"

namespace finray::fish {

// The opening's disc, as a share of the largest inscribed radius: fins are
// thinner than it (a tuna's peduncle is 0.08 of its greatest half-depth, a
// squirrelfish's spiny dorsal 0.3, a barramundi's broad soft fins 0.55),
// the body's deepest part thicker; the body's ends, which it rounds away,
// are given back (the snout's tip, the stem to the peduncle).
inline constexpr float kOpenShare = 0.7f;
// A thin part standing less than this share of that radius (and 2.5 pixels)
// off the body is the body's own outline, which the opening rounded away.
inline constexpr float kSliverShare = 0.1f;
// A broad fin's leading edge meets the body's outline at a concave corner:
// the outline turns outward by more than kCornerDeg within kCornerShare of
// the length either side.
inline constexpr float kCornerShare = 0.02f;
inline constexpr float kCornerDeg = 30;
// Or by as much within this share: a leading corner rounded over the first's
// window (the barramundi's anal fin turns by 30.0 degrees within 2 %, and
// by a few pixels of outline more or less was found or lost).
inline constexpr float kCornerWideShare = 0.03f;
// A flatfish's fringe rises from its oval body gently (the procedural
// flounder's dorsal fringe turns the outline by 21 degrees).
inline constexpr float kFringeCornerDeg = 15;
// Under a broad fin the back is the smoothest curve through the outline
// around it (the Whittaker smoother's scale, lambda^(1/4), is this share of
// the length); it ends where the outline comes back to the back carried on
// from before the fin: on the back, the quadratic fitted over kBackFitShare
// of the length before the fin or the level there; on the belly, the level.
inline constexpr float kBackShare = 0.01f;
inline constexpr float kBackFitShare = 0.1f;
// The body's profile has no bump outward narrower than this share of the length.
inline constexpr float kBumpShare = 0.03f;
// The body's profile is smoothed over this share of the length.
inline constexpr float kProfileShare = 0.006f;
// A caudal fin is forked where both lobes reach this share of the length
// behind the deepest point of its trailing edge (the fork).
inline constexpr float kNotchShare = 0.03f;
// An elongate body: at least this many times as long (snout to peduncle) as
// it is deep; its front, ahead of its median fins' fringes (an eel's dorsal
// rises at a third of its length).
inline constexpr float kElongateAspect = 7;
inline constexpr float kElongateFront = 0.3f;
inline constexpr float kElongateTaper = 0.5f;
// Where an elongate body ends inside the fins that run into its tail is
// sought this share of the length before the narrowest column (the
// procedural eel's caudal fin begins 1 % of its length ahead of it).
inline constexpr float kTailEndShare = 0.05f;
// A thin part of less than this share of the silhouette is a fringe (a
// tuna's finlets): a sheet that rides on the body, not a fin of its own.
inline constexpr float kMinFinShare = 0.004f;

struct SilhouetteFin {
  FinKind kind = FinKind::dorsal;
  cv::Mat1b mask;  // its pixels
  int area = 0;    // pixels
  cv::Rect box;
  bool moving = true;  // a fin of its own; else a fringe
};

// Everything in the canonical frame's pixels: the fish facing left, level.
struct Silhouette {
  cv::Mat1b fish;  // the whole silhouette
  cv::Mat1b body;  // the body proper, snout to peduncle
  std::vector<SilhouetteFin> fins;
  int snout = 0, peduncle = 0, tail = 0;        // columns: the first, the caudal fin's root, the last
  std::vector<bool> back_curved, belly_curved;  // per column: the edge is the back's curve under a broad fin
  float fork = 0;                               // the tail fork's column (fork_column in the .cpp)
  // Where a body ends inside the fins that run into its tail (an eel's): the
  // rows of the caudal fin's root, behind which the caudal fin is what lies
  // between them and the fringes' tips beyond; -1: the caudal fin is all
  // that lies behind the peduncle.
  int caudal_top = -1, caudal_bottom = -1;
  float radius = 0;                 // the largest inscribed radius, pixels
  std::vector<float> top, bottom;   // the body's extent in each column from snout to peduncle, rows
  float centre(float x) const;      // (top + bottom) / 2 at column x, clamped to the body's columns
  float half_depth(float x) const;  // (bottom - top) / 2 at column x; 0 beyond the body
  float greatest_depth() const;     // the largest bottom - top, pixels
};

// Which photograph a silhouette is of: a top view's broad parts are the
// body's (its fins stand out thin: the pectorals, the caudal edge-on).
enum class View { side, top };

class PhotoGradients;  // fish/photo_fin_base.h
struct Gradients;

// A fin broader than the opening's disc (a filefish's soft dorsal and
// anal, a mackerel's second dorsal, a barramundi's soft fins) stays in the
// opened body; but its leading edge meets the back (or the belly) at a
// concave corner. From there to where the back shows again, the body's
// edge is the back's own curve carried on, and what stands beyond it is
// fin; where the opened body rounded away below the curve, the body
// reaches it. `flatfish`: a flatfish's photograph's gradients, whose
// fringes' bases it shows (fish/photo_broad_fins.cpp).
void uncover_broad_fins(Silhouette& s, float length, const Gradients* flatfish);

// The silhouette of a fish facing left, split; `photo` the photograph's
// gradients in the same frame, where the outline cannot say (an eel's body's
// end inside its fins). A flatfish's (its eyed side from above,
// PhotoOptions::flatfish; `photo` required): its fringes' leading corners
// may be soft (kFringeCornerDeg), and their bases are the photograph's where
// it shows them.
Silhouette split_silhouette(const cv::Mat1b& fish, View view, const PhotoGradients* photo = nullptr,
                            bool flatfish = false);

// The caudal fin given back to the body, which then runs to the tail (a
// cetacean's tail stock seen from the side, its flukes edge-on).
void tail_into_body(Silhouette& s);

// The run of `mask` in column x through row `row` (or the nearest set row
// within `cap`), clipped to [row - cap, row + cap]; {0, -1} where there is none.
std::pair<int, int> run_through(const cv::Mat1b& mask, int x, float row, float cap);

// The mask opened by a disc of radius r (exact Euclidean distances).
cv::Mat1b open_mask(const cv::Mat1b& mask, float r);

// Whether a level silhouette's head is on the right: the tail is the end
// with the more thin parts (the caudal fin) near it, else the narrower end.
bool head_on_right(const cv::Mat1b& fish);

// The angle (degrees, counter-clockwise as seen) of the body's principal axis.
float body_tilt_deg(const cv::Mat1b& fish);

}  // namespace finray::fish
