// The sharp light's filter: non-local means guided by the render's own
// variance and by its feature layers (Rousselle, Manzi & Zwicker 2012; see
// renderer/denoise.h for what each weight does).
#pragma once

#include "renderer/denoise.h"

namespace finray::render::denoising {

// `beauty` filtered, each pixel a weighted mean of those in its search
// window; inputs checked by the caller.
Image non_local_means(const Image& beauty, const Image& variance, const Layers& layers,
                      const DenoiseSettings& settings);

}  // namespace finray::render::denoising
