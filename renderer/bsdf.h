// The surface model: Lambertian diffuse plus GGX microfacet specular with
// height-correlated Smith masking and Schlick's Fresnel (Heitz 2014, "Understanding
// the Masking-Shadowing Function", JCGT 3(2); Walter et al. 2007; Karis 2013,
// "Real Shading in Unreal Engine 4"), metallic-roughness parameterised as in
// glTF; under an optional clear GGX coat (Kulla & Conty 2017's layering,
// simplified: the layers below see what the coat's and the specular layer's
// Fresnel let through, on the way in and on the way out, so the whole is
// reciprocal); with diffuse transmission through thin sheets such as fins.
//
// The specular layer may carry a thin film whose interference colours it
// (Belcour & Barla 2017, "A Practical Extension to Microfacet Theory for the
// Modeling of Varying Iridescence", ACM TOG 36(4); as glTF's
// KHR_materials_iridescence evaluates it): the silvering of fish skin, whose
// guanine platelets are such films (Denton & Nicol 1965, J. Mar. Biol.
// Assoc. UK 45:683).
//
// A material with a refraction index is instead a rough dielectric boundary,
// reflecting and refracting (Walter et al. 2007, "Microfacet Models for
// Refraction through Rough Surfaces"): an eye's cornea.
//
// All directions are in the local shading frame, with the normal along +z on
// the side of wo (wo.z > 0); wi.z < 0 is transmission to the other side.
#pragma once

#include <array>

#include "core/vecmath.h"
#include "renderer/scene.h"

namespace finray::render {

// A thin film over a base, as the reflectance needs it (make_film).
struct ThinFilm {
  float weight = 0;     // 0 .. 1: none .. the film's reflectance alone
  float eta = 1;        // its index of refraction, in a medium of index 1
  float thickness = 0;  // nanometres
  Vec3f base_r0;        // the base's normal reflectance seen from inside the film
  Vec3f phase;          // the phase shifts at its two interfaces
};
// A film of index `film_ior` and `thickness_nm` over a base of normal
// reflectance f0 (in air), weighted by `weight`.
ThinFilm make_film(float film_ior, float thickness_nm, Vec3f f0, float weight = 1);

struct SurfaceParams {
  Vec3f diffuse;   // Lambertian albedo reflected (already zero for metals)
  Vec3f transmit;  // Lambertian albedo passed to the other side
  Vec3f f0;        // specular reflectance at normal incidence
  float alpha;     // GGX roughness alpha, clamped away from zero
  float coat;      // clear coat weight
  float coat_alpha;
  ThinFilm film;  // over the specular layer
  // A dielectric boundary: the index of refraction beyond the surface over
  // the index on wo's side; 0: none (the layered model above).
  float eta = 0;
};

// What a point adds to its material: multipliers from a texture or pattern,
// and which side a ray arrives from.
struct SurfaceInputs {
  Vec3f color = {1, 1, 1};         // vertex colour, times textures and patterns
  Vec2f roughness_metallic{1, 1};  // multiply the material's roughness and metallic
  float film = 1;                  // the film's thickness from its minimum (0) to its maximum (1)
  float iridescence = 1;           // multiplies the film's weight
  float transmission = 1;          // multiplies the diffuse transmission
  bool from_inside = false;        // the ray arrives from inside a refracting body (by its normals)
};
SurfaceParams make_surface(const Material& m, const SurfaceInputs& in = {});

// The specular layer's reflectance at cos_theta from its half vector:
// Schlick's, under the thin film where there is one.
Vec3f specular_fresnel(const SurfaceParams& s, float cos_theta);

// The film's reflectance at the incidence cos_theta: Belcour & Barla's
// analytic spectral integration of the Airy summation, as linear sRGB. A
// film of no thickness gives the base's Schlick.
Vec3f thin_film_reflectance(const ThinFilm& film, float cos_theta);
inline Vec3f thin_film_reflectance(float film_ior, float thickness_nm, Vec3f f0, float cos_theta) {
  return thin_film_reflectance(make_film(film_ior, thickness_nm, f0), cos_theta);
}

// Unpolarised Fresnel reflectance of a dielectric boundary, eta the index
// beyond over the index before; 1 past the critical angle.
float fresnel_dielectric(float cos_i, float eta);

// The BSDF seen from one outgoing direction wo: what depends on wo alone
// (the lobes' selection probabilities, the coat's and the specular layer's
// transmission), worked out once for the evaluations, densities and samples
// of a path vertex.
struct BsdfAt {
  SurfaceParams s;
  Vec3f wo;
  std::array<float, 4> lobe;  // probability of sampling coat, specular, diffuse, transmission
  float into_base;            // share of the light from wo that the coat and the specular layer let through
  float under_coat;           // share of it that the coat alone lets through
};
BsdfAt bsdf_at(const SurfaceParams& s, Vec3f wo);

// The BSDF value f(wo, wi) (without the cosine) and the solid-angle density
// with which sample_bsdf picks wi, worked out together (they share the half
// vector and the microfacet densities).
struct BsdfValue {
  Vec3f f;
  float pdf = 0;
  // The part of f from the lobes that reflect or refract their surroundings
  // recognisably: of GGX alpha under kSharpAlpha. The light they pass on
  // from the environment holds its features (a window's rim, a map's
  // detail), which a denoiser must keep; the other lobes blur it.
  Vec3f sharp;
};
// Roughness 0.32: a clear coat or a polished metal below it mirrors a scene.
inline constexpr float kSharpAlpha = 0.1f;
BsdfValue evaluate_bsdf(const BsdfAt& b, Vec3f wi);
Vec3f eval_bsdf(const BsdfAt& b, Vec3f wi);
float pdf_bsdf(const BsdfAt& b, Vec3f wi);

struct BsdfSample {
  Vec3f wi;
  Vec3f weight;   // f * |cos| / pdf
  float pdf = 0;  // zero: no sample
  Vec3f sharp;    // the part of weight from BsdfValue::sharp
};
// Picks a lobe (coat, specular, diffuse, transmission) by its estimated
// albedo, then samples it; a dielectric picks reflection or refraction by
// its Fresnel at a sampled microfacet.
BsdfSample sample_bsdf(const BsdfAt& b, float u_lobe, Vec2f u);

// The same for a single use: bsdf_at(s, wo) and then the call.
Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);
float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi);
BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u);

}  // namespace finray::render
