// The surface model: Lambertian diffuse plus GGX microfacet specular with
// height-correlated Smith masking and Schlick's Fresnel (Heitz 2014, "Understanding
// the Masking-Shadowing Function", JCGT 3(2); Walter et al. 2007; Karis 2013,
// "Real Shading in Unreal Engine 4"), metallic-roughness parameterised as in
// glTF; under an optional clear GGX coat (Kulla & Conty 2017's layering,
// simplified: the base sees what the coat's Fresnel lets through); with
// diffuse transmission through thin sheets such as fins.
//
// All directions are in the local shading frame, with the normal along +z on
// the side of wo (wo.z > 0); wi.z < 0 is transmission to the other side.
#pragma once

#include <array>

#include "core/vecmath.h"
#include "renderer/scene.h"

namespace finray::render {

struct SurfaceParams {
  Vec3f diffuse;   // Lambertian albedo reflected (already zero for metals)
  Vec3f transmit;  // Lambertian albedo passed to the other side
  Vec3f f0;        // specular reflectance at normal incidence
  float alpha;     // GGX roughness alpha, clamped away from zero
  float coat;      // clear coat weight
  float coat_alpha;
};

// `roughness_metallic` multiplies the material's roughness and metallic (a
// metallic-roughness texture's values at the point).
SurfaceParams make_surface(const Material& m, Vec3f vertex_color, Vec2f roughness_metallic = {1, 1});

// The BSDF seen from one outgoing direction wo: what depends on wo alone
// (the lobes' selection probabilities, the coat's and the specular layer's
// transmission), worked out once for the evaluations, densities and samples
// of a path vertex.
struct BsdfAt {
  SurfaceParams s;
  Vec3f wo;
  std::array<float, 4> lobe;  // probability of sampling coat, specular, diffuse, transmission
  float base;                 // share of the light the coat lets through to the layers below, from wo
  float through;              // share the specular layer lets through to the diffuse base, from wo
};
BsdfAt bsdf_at(const SurfaceParams& s, Vec3f wo);

// The BSDF value f(wo, wi) (without the cosine) and the solid-angle density
// with which sample_bsdf picks wi, worked out together (they share the half
// vector and the microfacet densities).
struct BsdfValue {
  Vec3f f;
  float pdf = 0;
};
BsdfValue evaluate_bsdf(const BsdfAt& b, Vec3f wi);
Vec3f eval_bsdf(const BsdfAt& b, Vec3f wi);
float pdf_bsdf(const BsdfAt& b, Vec3f wi);

struct BsdfSample {
  Vec3f wi;
  Vec3f weight;   // f * |cos| / pdf
  float pdf = 0;  // zero: no sample
};
// Picks a lobe (coat, specular, diffuse, transmission) by its estimated
// albedo, then samples it.
BsdfSample sample_bsdf(const BsdfAt& b, float u_lobe, Vec2f u);

// The same for a single use: bsdf_at(s, wo) and then the call.
Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);
float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);
BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u);

}  // namespace finray::render
