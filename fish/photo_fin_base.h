// Where a fin meets the body, read from the photograph rather than guessed
// from the outline (for fish/photo_silhouette.cpp alone). A fin's base shows
// in a photograph as an edge running along the outline: the body's rim
// catching the light, or a change of colour or of texture where the fin's
// rays begin. Under a fringe that runs the body's length (a flatfish's) the
// outline alone cannot say how deep the body reaches; the edge can.
#pragma once

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "fish/photo_image.h"

namespace finray::fish {

// The photograph's lightness differentiated (smoothed over kBaseBlurPx
// first), in the canonical frame: what fin_base reads across the outline.
struct Gradients {
  cv::Mat1f gx, gy;
};
Gradients gradients_of(const cv::Mat1f& lightness);

// A photograph's gradients, made the first time they are asked for (most
// silhouettes never need them).
class PhotoGradients {
 public:
  explicit PhotoGradients(std::function<cv::Mat1f()> lightness) : lightness_(std::move(lightness)) {}
  const Gradients& get() const {
    if (!made_) made_ = gradients_of(lightness_());
    return *made_;
  }

 private:
  std::function<cv::Mat1f()> lightness_;
  mutable std::optional<Gradients> made_;
};

// One edge of the silhouette over columns [first, last): `outline` the
// outline's row in each (index x - first), `inward` +1 where rows grow into
// the body (the back) and -1 where they shrink (the belly).
struct OutlineRun {
  int first = 0, last = 0;
  std::vector<float> outline;
  int inward = 1;
};

// The fin's base under `run`: the offset inward from the outline, in rows,
// column by column, of the strongest edge that runs along it (dynamic
// programming: up to kBaseStep rows a column, each row of change weighed
// against the edges), from the outline itself at `first` (a fin rises from
// the body) and no deeper than `deepest`. None where that edge is not clear:
// weaker on average than kBaseContrast times the median edge of the band it
// was sought in, or standing off the outline over less than half the run.
std::optional<std::vector<float>> fin_base(const Gradients& g, const OutlineRun& run, int deepest, float sliver);

// Where a body that fins run into ends (an eel's, inside its dorsal, caudal
// and anal fins): the column in [first, last) whose edge across the body's
// rows (`top` to `bottom`, per column from `first`) is strongest, where the
// body's colour gives way to the fin's; none where that edge is not clear
// (under kBaseContrast times the columns' median).
std::optional<int> body_end(const Gradients& g, int first, int last, const std::vector<int>& top,
                            const std::vector<int>& bottom);

}  // namespace finray::fish
