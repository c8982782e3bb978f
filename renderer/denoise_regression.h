// The smooth light's filter: local linear regression on the first
// surfaces' features over windows sized by Stein's unbiased risk estimate
// (see denoise_regression.cpp for the model), and the open water's sharp
// light fitted by planes.
#pragma once

#include "renderer/denoise.h"

namespace finray::render::denoising {

// The smooth light filtered by its regression on the surfaces' guides, over
// windows of `radius` (0: chosen by their risk, tile by tile).
Image regress_on_surfaces(const Image& smooth, const Image& variance, const Layers& layers, int radius, float eps);
// The light where the camera rays met no surface, fitted by planes in the
// pixel's column and row, each pixel counting by the share of its paths
// that met none.
Image regress_open_water(const Image& sharp, const Image& variance, const Layers& layers, float eps);

}  // namespace finray::render::denoising
