// A frame's samples pooled with its neighbours' in the shot, for the
// denoiser: a shot's frames see nearly the same fish and water a frame apart,
// and the renderer knows exactly where each pixel's surface point is in the
// frames around it (Renderer::follow). Each pixel takes, from each
// neighbouring frame, the pixel its point lands on, when that pixel saw the
// same surface (the same mesh and instance, at the distance the point is
// then, with the same coverage and normal) and its light agrees (a 3 x 3 mean
// within the noise of both): a disoccluded background or a fin that moved
// over the body keep the frame's own samples alone. Only the smooth light
// (LightSplit: the indirect light, under water most of the noise) is pooled,
// each pixel's mean and variance being those of all the samples it took,
// as if the frame had traced them itself; the sharp light, which carries
// the caustics and the shafts that move from frame to frame and under water
// is nearly noise-free, stays the frame's own (pooled too, it raised the
// water frame's error: docs/performance.md); only where a pixel took one
// sample, which says nothing of its spread, is the sharp light's variance
// the pool's (its agreeing samples'). Vogels et al. 2018's temporal
// denoising gathers its neighbours the same way, by motion.
#pragma once

#include <span>
#include <vector>

#include "renderer/renderer.h"

namespace finray::render {

// A rendered frame (with its layers and its LightSplit) and what its pixel
// centres see, at its camera (Renderer::surfaces_seen).
struct FrameSamples {
  const RenderedFrame* frame = nullptr;
  std::span<const SurfaceSeen> seen;
};

// A neighbouring frame and where the frame's pixels' points are in it
// (Renderer::follow from the frame's camera to the neighbour's scene).
struct NeighbourSamples {
  FrameSamples samples;
  std::span<const PixelThen> points;
};

struct PoolSettings {
  float depth_tolerance = 0.03f;     // the distance then may differ by this share of it
  float min_normal_cos = 0.5f;       // the first surfaces' normals may differ by acos of this
  float coverage_tolerance = 0.15f;  // the share of paths that met a surface may differ by this...
  float coverage_sigmas = 3.0f;      // ... plus this many standard errors of that share
  float light_sigmas = 3.0f;         // a 3 x 3 mean may differ by this many standard errors...
  float light_share = 0.02f;         // ... plus this share of the brighter
};

struct PoolStats {
  double taken = 0;  // the neighbours' pixels taken, over the pixels times the neighbours
};

// `now` with its neighbours' samples: its smooth light (in the beauty and
// the LightSplit) pooled, and the coverage, albedo and normal of the frames whose pixels saw the
// same surface (the denoiser's guides, less noisy too); the other layers
// `now`'s own. `spp`: the samples every pixel took (or, where
// the frame's layers hold per-pixel counts, those). Deterministic: a pure
// function of its inputs, whatever the thread count.
RenderedFrame pool_samples(const FrameSamples& now, std::span<const NeighbourSamples> neighbours, int spp,
                           const PoolSettings& settings = {}, PoolStats* stats = nullptr);

}  // namespace finray::render
