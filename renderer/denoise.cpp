// The denoiser (denoise.h): the two filters composed. The sharp light's
// non-local means are in denoise_nlm.cpp, the smooth light's regression in
// denoise_regression.cpp, their small numerics in denoise_numerics.h.
#include "renderer/denoise.h"

#include <stdexcept>

#include "renderer/denoise_nlm.h"
#include "renderer/denoise_regression.h"

namespace finray::render {

Image denoise(const Image& beauty, const Image& variance, const Layers& layers, const DenoiseSettings& settings) {
  const std::size_t n = beauty.pixels.size();
  if (variance.pixels.size() != n || layers.albedo.pixels.size() != n || layers.normal.pixels.size() != n ||
      layers.depth.size() != n || layers.alpha.size() != n)
    throw std::invalid_argument("denoise: the variance and the layers must match the image's size");
  if (settings.radius < 0 || settings.patch < 0 || !(settings.strength > 0))
    throw std::invalid_argument("denoise: the radius and patch must not be negative, the strength must be positive");
  return denoising::non_local_means(beauty, variance, layers, settings);
}

Image denoise(const Image& beauty, const Layers& layers, const LightSplit& split, const DenoiseSettings& settings) {
  const std::size_t n = beauty.pixels.size();
  if (split.smooth.pixels.size() != n || split.sharp_variance.pixels.size() != n ||
      split.smooth_variance.pixels.size() != n)
    throw std::invalid_argument("denoise: the light split must match the image's size");
  if (settings.smooth_radius < 0 || !(settings.smooth_eps >= 0))
    throw std::invalid_argument("denoise: the smooth light's radius and regularisation must not be negative");
  Image sharp = make_image(beauty.width, beauty.height);
  for (std::size_t i = 0; i < n; ++i) sharp.pixels[i] = beauty.pixels[i] - split.smooth.pixels[i];
  Image out = denoise(sharp, split.sharp_variance, layers, settings);
  if (settings.open_water) {
    const Image open = denoising::regress_open_water(sharp, split.sharp_variance, layers, settings.smooth_eps);
    for (std::size_t i = 0; i < n; ++i) {
      const float a = layers.alpha[i];
      out.pixels[i] = out.pixels[i] * a + open.pixels[i] * (1 - a);
    }
  }
  const Image smooth = denoising::regress_on_surfaces(split.smooth, split.smooth_variance, layers,
                                                      settings.smooth_radius, settings.smooth_eps);
  for (std::size_t i = 0; i < n; ++i) out.pixels[i] += smooth.pixels[i];
  return out;
}

}  // namespace finray::render
