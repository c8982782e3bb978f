// The photo fish's eye (fish/photo.h, step 5), private to its sources.
// The eye is the darkest disc against its surround, in the front third of the
// body; none where nothing is kEyeContrast darker. First on the flank: a
// disc wholly on the body with its surround (a ring out to twice its
// radius, 2.2 radii from the outline), over pupils from 0.5 % to 5 % of the
// length. Where no clear eye is there (a score under kEyeClear), near the
// outline too, as a slender head's small eye is (an eel's): pupils from
// 0.25 %, 1.3 radii from the outline, the ring's mean over the body's pixels
// alone (at least 60 % of it on the body), so that the background beyond
// the outline never passes for a bright surround.
#pragma once

#include <optional>

#include "fish/photo_image.h"
#include "fish/photo_silhouette.h"

namespace finray::fish {

struct EyeFound {
  cv::Point2f centre;
  float radius = 0;  // the pupil's (kPupilShare of the eye's)
  float score = 0;   // how much darker than its ring, relatively
};
// A pupil's radius over its eye's (fish/skin.h's eye: its edge where the eye faces 0.8 away).
inline constexpr float kPupilShare = 0.6f;
// A flank's eye this dark against its ring needs no search near the outline.
inline constexpr float kEyeClear = 0.5f;

// The eye in `lum` (the canonical frame's lightness) of silhouette `s`: on
// the flank, and near the outline where no clear eye is there.
std::optional<EyeFound> find_eye(const cv::Mat1f& lum, const Silhouette& s);
// The eye on the flank alone.
std::optional<EyeFound> eye_on_the_flank(const cv::Mat1f& lum, const Silhouette& s);
// A flatfish's other eye, beside `first` on the same flank: the flank's eye
// once the first is painted over with its surround, where it is as clear
// as a flank's eye needs to be (kEyeClear), of 0.6 to 1.6 times the first's
// size, within kSecondEyeReach of its eye's radii.
inline constexpr float kSecondEyeReach = 8;
std::optional<EyeFound> second_eye(const cv::Mat1f& lum, const Silhouette& s, const EyeFound& first);

}  // namespace finray::fish
