// A linear-light RGB image, the renderer's output.
#pragma once

#include <vector>

#include "core/vecmath.h"

namespace finray::render {

struct Image {
  int width = 0;              // pixels
  int height = 0;             // pixels
  std::vector<Vec3f> pixels;  // row-major from the top-left, linear Rec.709/sRGB primaries

  Vec3f& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const Vec3f& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

inline Image make_image(int width, int height) {
  return {width, height, std::vector<Vec3f>(std::size_t(width) * std::size_t(height))};
}

// The layers beside the beauty image, each from the first surface the camera
// paths meet (the water in front of it is ignored), averaged over the paths.
struct Layers {
  std::vector<float> alpha;    // fraction of a pixel's paths that met a surface
  Image albedo;                // base colour, over the paths that met a surface
  Image normal;                // shading normal, world space; unit only where alpha is 1
  std::vector<float> depth;    // metres along the view axis to the nearest surface met; 0 where none
  std::vector<float> part;     // scene-wide part id of that surface (Renderer::part_names); -1 where none
  std::vector<float> samples;  // camera paths the pixel took (fewer than spp where adaptive sampling stopped it)
  // The share of the brightest sun's irradiance on that surface, unshadowed
  // (FirstSurface::sun), over the paths that met a surface; empty: not kept.
  // Under water it holds the caustic pattern, noise-free.
  std::vector<float> sun;
};

// The beauty as its sharp light plus its smooth light, for the denoiser.
// The smooth light is the indirect light (two or more scattering vertices:
// under water most of the noise) and the environment's light after one
// vertex that blurs it (see trace_radiance): it varies smoothly across the
// picture, with the first surfaces' features. The sharp light is the rest:
// what is seen directly, the suns' and the emitters' light after one vertex
// (their shadows, the caustics, the highlights) and the environment's
// reflected in a near-mirror: under water nearly noise-free.
struct LightSplit {
  Image smooth;  // the beauty less it is the sharp light
  Image sharp_variance, smooth_variance;
};

}  // namespace finray::render
