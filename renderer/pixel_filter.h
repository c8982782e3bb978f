// Where a camera sample falls in its pixel: drawn from the reconstruction filter.
#pragma once

#include "core/vecmath.h"
#include "renderer/scene.h"

namespace finray::render {

// A sample position in the pixel, relative to its top-left corner, drawn
// from the reconstruction filter itself (a Gaussian of standard deviation 0.5
// pixel, or the box) (filter importance sampling: every
// sample stays in its own pixel with equal weight, so the image does not
// depend on the order in which tiles finish).
// The Gaussian is separable: each coordinate is drawn by its own inverse
// CDF, tabulated once (which keeps the sampler's 2D stratification). It is
// truncated at 3 standard deviations.
Vec2f filter_sample(PixelFilter filter, Vec2f u);

}  // namespace finray::render
