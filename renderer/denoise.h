// A denoiser for path-traced frames: non-local means guided by the render's
// own variance estimate and by its feature layers (Rousselle, Manzi &
// Zwicker 2012, "Adaptive Rendering with Non-Local Means Filtering", the
// filter behind Cycles' first denoiser). Each pixel becomes a weighted mean
// of the pixels around it, weighted by
//   - how alike the patches about the two pixels are, their squared
//     difference measured in units of its own expected noise (the variance
//     of both pixels, less the part that noise alone would give), so that a
//     flat noisy region is averaged widely and an edge or a caustic stays;
//   - how alike the two pixels' first surfaces are: albedo, normal, depth and
//     coverage (features the camera rays see almost without noise), so that
//     a fish's outline, its eye or its stripes are never blurred into the
//     water behind them even where the colour alone is too noisy to tell.
#pragma once

#include "renderer/image.h"

namespace finray::render {

struct DenoiseSettings {
  int radius = 6;         // the search window is (2 radius + 1)^2 pixels
  int patch = 3;          // patches are (2 patch + 1)^2 pixels
  float strength = 0.5f;  // k of Rousselle et al.: larger averages more (and blurs more)
  // Feature tolerances: how far two pixels' features may differ before
  // their weight falls to exp(-1/2).
  float albedo_sigma = 0.1f;
  float normal_sigma = 0.25f;
  float depth_sigma = 0.05f;  // relative to the depth
  float alpha_sigma = 0.1f;
  // The smooth light's filter (local linear regression): the radius of
  // its windows, pixels (0: chosen per image by its risk estimate), and its
  // ridge regularisation, added to the guides' variances.
  int smooth_radius = 0;
  float smooth_eps = 1e-5f;
  // The camera is in water (RenderedFrame::camera_in_medium): where its rays
  // meet no surface, the sharp light (the suns' single scattering) is
  // fitted by a plane in the pixel's position over windows sized by their
  // risk estimate, not by non-local means. (Above the water, such pixels
  // show the sky or a map as it is, which no plane should smooth.)
  bool open_water = false;
};

// `variance`: each pixel's variance of its mean (Renderer::render's);
// `layers`: the first surfaces' features (their alpha, albedo, normal and
// depth). Deterministic, and the same whatever the thread count.
Image denoise(const Image& beauty, const Image& variance, const Layers& layers, const DenoiseSettings& settings = {});

// The beauty as its two parts (LightSplit): the sharp light by the
// non-local means above, with its own variance, and the smooth light (the
// indirect light, and the environment's after one vertex that blurs it) by
// local linear regression on the features over windows that reach much
// further, their size chosen by Stein's unbiased risk estimate from the
// smooth light's variance (fewer samples, wider windows).
Image denoise(const Image& beauty, const Layers& layers, const LightSplit& split, const DenoiseSettings& settings = {});

}  // namespace finray::render
