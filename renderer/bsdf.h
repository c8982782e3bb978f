// The surface model: Lambertian diffuse plus GGX microfacet specular with
// height-correlated Smith masking and Schlick's Fresnel (Heitz 2014, "Understanding
// the Masking-Shadowing Function", JCGT 3(2); Walter et al. 2007; Karis 2013,
// "Real Shading in Unreal Engine 4"), metallic-roughness parameterised as in glTF.
//
// All directions are in the local shading frame, with the normal along +z and
// both wo and wi pointing away from the surface.
#pragma once

#include "core/vecmath.h"
#include "renderer/scene.h"

namespace finray::render {

struct SurfaceParams {
  Vec3f diffuse;   // Lambertian albedo (already zero for metals)
  Vec3f f0;        // specular reflectance at normal incidence
  float alpha;     // GGX roughness alpha, clamped away from zero
};

SurfaceParams make_surface(const Material& m, Vec3f vertex_color);

// BSDF value f(wo, wi) (without the cosine).
Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);
// Solid-angle density with which sample_bsdf picks wi.
float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);

struct BsdfSample {
  Vec3f wi;
  Vec3f weight;  // f * cos / pdf
  float pdf = 0; // zero: no sample
};
// Picks the diffuse or the specular lobe by their estimated albedo, then samples it.
BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u);

}  // namespace finray::render
