#include "renderer/bsdf.h"

#include <array>
#include <cmath>

namespace finray::render {
namespace {

constexpr float kCoatF0 = 0.04f;  // a clear layer of index 1.5

float schlick_weight(float cos_theta) {
  const float c = 1 - clamp(cos_theta, 0.0f, 1.0f), c2 = c * c;
  return c2 * c2 * c;
}

// Schlick's Fresnel, with the grazing value f90 faded out for reflectances
// below 2 % (Filament's f90 = saturate(50 f0)), so that specular = 0 means
// no specular lobe at all: a pure Lambertian surface.
Vec3f fresnel_schlick(Vec3f f0, float cos_theta) {
  const float f90 = clamp(50.0f * max_component(f0), 0.0f, 1.0f);
  return f0 + (Vec3f{f90, f90, f90} - f0) * schlick_weight(cos_theta);
}
// The same for the coat's scalar f0 (above 2 %, so its f90 is 1).
float coat_fresnel(float cos_theta) { return kCoatF0 + (1 - kCoatF0) * schlick_weight(cos_theta); }

float ggx_d(float alpha, float cos_h) {
  const float a2 = alpha * alpha;
  const float d = cos_h * cos_h * (a2 - 1) + 1;
  return a2 / (kPi * d * d);
}

// Height-correlated Smith visibility V = G2 / (4 |cos_o| |cos_i|) (Heitz 2014, eq. 99).
float smith_visibility(float alpha, float cos_o, float cos_i) {
  cos_o = std::abs(cos_o), cos_i = std::abs(cos_i);
  const float a2 = alpha * alpha;
  const float lo = cos_i * std::sqrt(cos_o * cos_o * (1 - a2) + a2);
  const float li = cos_o * std::sqrt(cos_i * cos_i * (1 - a2) + a2);
  return 0.5f / (lo + li);
}

// A GGX microfacet normal drawn with density D(h) cos θh: cos^2 θh = (1 - u) / (1 + (a^2 - 1) u)
// (Walter et al. 2007, eq. 35).
Vec3f sample_ggx_normal(float alpha, Vec2f u) {
  const float a2 = alpha * alpha;
  const float cos_h = std::sqrt((1 - u.x) / (1 + (a2 - 1) * u.x));
  const float sin_h = std::sqrt(std::max(0.0f, 1 - cos_h * cos_h));
  const float phi = 2 * kPi * u.y;
  return {sin_h * std::cos(phi), sin_h * std::sin(phi), cos_h};
}
Vec3f reflect(Vec3f wo, Vec3f h) { return h * (2 * dot(wo, h)) - wo; }

// Cosine-weighted hemisphere about +z (Malley's method).
Vec3f sample_cosine(Vec2f u) {
  const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1 - u.x))};
}

enum Lobe { kCoat, kSpecular, kDiffuse, kTransmit };  // indices into BsdfAt::lobe

// Share of the light that passes the coat, at cos_theta.
float under_coat(const SurfaceParams& s, float cos_theta) { return 1 - s.coat * coat_fresnel(cos_theta); }

float sq(float v) { return v * v; }

}  // namespace

float fresnel_dielectric(float cos_i, float eta) {
  cos_i = clamp(cos_i, 0.0f, 1.0f);
  const float sin2_t = (1 - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1) return 1;
  const float cos_t = std::sqrt(1 - sin2_t);
  const float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t), rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

ThinFilm make_film(float film_ior, float thickness_nm, Vec3f f0, float weight) {
  ThinFilm f;
  f.weight = weight;
  // The film's index fades to the outside's as it thins to nothing.
  f.eta = lerp(1.0f, std::max(film_ior, 1.0f), smoothstep(0.0f, 30.0f, thickness_nm));
  f.thickness = thickness_nm;
  // The base's index per channel from its f0, and its reflectance into the film.
  for (int c = 0; c < 3; ++c) {
    const float root = std::sqrt(clamp(f0[c], 0.0f, 0.9999f));
    const float eta3 = (1 + root) / (1 - root);
    f.base_r0[c] = sq((eta3 - f.eta) / (eta3 + f.eta));
    // The phase shifts at the two interfaces (pi minus the first's, and the second's).
    f.phase[c] = (f.eta < 1 ? 0 : kPi) + (eta3 < f.eta ? kPi : 0);
  }
  return f;
}

namespace {

// The Airy summation's terms for a film at an incidence: the mean over
// phase (what the film reflects of white light, averaged over wavelengths)
// and what the interference terms need.
struct FilmTerms {
  Vec3f mean;          // R12 + T121^2 R23 / (1 - R12 R23)
  Vec3f first;         // the first interference term's amplitude, (Rs - T121) sqrt(R12 R23)
  Vec3f ratio;         // sqrt(R12 R23): each further term's factor
  float opd = 0;       // optical path difference, nanometres
  bool total = false;  // total internal reflection
};
// `interference`: with the terms beyond the mean (mean_specular_fresnel
// needs the mean alone).
FilmTerms film_terms(const ThinFilm& f, float cos1, bool interference = true) {
  FilmTerms t;
  cos1 = clamp(cos1, 0.0f, 1.0f);
  const float sin2_sq = (1 - cos1 * cos1) / (f.eta * f.eta);
  if (sin2_sq >= 1) {
    t.mean = {1, 1, 1}, t.total = true;
    return t;
  }
  const float cos2 = std::sqrt(1 - sin2_sq);
  // The first interface, outside to film: exact, so that no film is no interface.
  const float r12 = fresnel_dielectric(cos1, f.eta), t121 = 1 - r12, grazing = schlick_weight(cos2);
  for (int c = 0; c < 3; ++c) {
    const float r23 = f.base_r0[c] + (1 - f.base_r0[c]) * grazing;
    const float r123 = clamp(r12 * r23, 1e-5f, 0.9999f);
    const float rs = t121 * t121 * r23 / (1 - r123);
    t.mean[c] = r12 + rs;
    if (!interference) continue;
    t.ratio[c] = std::sqrt(r123);
    t.first[c] = (rs - t121) * t.ratio[c];
  }
  t.opd = 2 * f.eta * f.thickness * cos2;
  return t;
}

}  // namespace

Vec3f thin_film_reflectance(const ThinFilm& f, float cos1) {
  const FilmTerms t = film_terms(f, cos1);
  if (t.total) return t.mean;
  // The interference terms, pairs of Diracs in Fourier space: the m-th is
  // the colour matching functions' Fourier transform at m times the path
  // difference with m times the phase shift, which Belcour & Barla fit by
  // Gaussians (their supplemental code, as KHR_materials_iridescence's
  // reference implementation gives it): per lobe an amplitude, a position and
  // a variance, X with a second lobe. cos(m theta) follows by Chebyshev's
  // recurrence and exp(-m^2 x) as powers, so each lobe costs one cosine and
  // one exponential for all the terms. Four terms: two, as the Khronos
  // sample has it, are 0.1 off on bright bases at grazing angles
  // (tests/renderer/bsdf_test.cpp measures it).
  constexpr int kLobes = 4, kTerms = 4;
  constexpr float amp[kLobes] = {0.846590f, 1.000222f, 1.001122f, 0.153868f},  // val sqrt(2 pi var) / 1.0685e-7
      pos[kLobes] = {1.6810e+06f, 1.7953e+06f, 2.2084e+06f, 2.2399e+06f},
                  var[kLobes] = {4.3278e+09f, 9.3046e+09f, 6.6121e+09f, 4.5282e+09f};
  const float phase = 2 * kPi * t.opd * 1e-9f;
  float cos_m[kLobes][kTerms + 1], exp_m[kLobes][kTerms + 1];
  for (int l = 0; l < kLobes; ++l) {
    const float c = std::cos(pos[l] * phase + f.phase[l == 3 ? 0 : l]), e = std::exp(-phase * phase * var[l]);
    cos_m[l][0] = 1, cos_m[l][1] = c;
    for (int m = 2; m <= kTerms; ++m) cos_m[l][m] = 2 * c * cos_m[l][m - 1] - cos_m[l][m - 2];
    const float e2 = e * e, e4 = e2 * e2, e8 = e4 * e4;
    exp_m[l][1] = e, exp_m[l][2] = e4, exp_m[l][3] = e8 * e, exp_m[l][4] = e8 * e8;  // e^(m^2)
  }
  Vec3f reflectance = t.mean, cm = t.first;
  for (int m = 1; m <= kTerms; ++m) {
    if (m > 1) cm *= t.ratio;
    float xyz[3];
    for (int l = 0; l < 3; ++l) xyz[l] = amp[l] * cos_m[l][m] * exp_m[l][m];
    xyz[0] += amp[3] * cos_m[3][m] * exp_m[3][m];
    const Vec3f rgb{3.2404542f * xyz[0] - 1.5371385f * xyz[1] - 0.4985314f * xyz[2],
                    -0.9692660f * xyz[0] + 1.8760108f * xyz[1] + 0.0415560f * xyz[2],
                    0.0556434f * xyz[0] - 0.2040259f * xyz[1] + 1.0572252f * xyz[2]};
    reflectance += cm * rgb * 2.0f;
  }
  return min(max(reflectance, Vec3f{}), Vec3f{1, 1, 1});
}

Vec3f specular_fresnel(const SurfaceParams& s, float cos_theta) {
  const Vec3f plain = fresnel_schlick(s.f0, cos_theta);
  if (s.film.weight <= 0) return plain;
  return lerp(plain, thin_film_reflectance(s.film, cos_theta), s.film.weight);
}

namespace {

// The specular layer's reflectance averaged over wavelengths: what it takes
// from the light passing to the base (the film's interference moves light
// between colours and leaves the mean).
Vec3f mean_specular_fresnel(const SurfaceParams& s, float cos_theta) {
  const Vec3f plain = fresnel_schlick(s.f0, cos_theta);
  if (s.film.weight <= 0) return plain;
  return lerp(plain, film_terms(s.film, cos_theta, false).mean, s.film.weight);
}
// Share that passes the coat and the specular layer to the diffuse base.
float into_base(const SurfaceParams& s, float cos_theta) {
  return under_coat(s, cos_theta) * (1 - max_component(mean_specular_fresnel(s, cos_theta)));
}

}  // namespace

SurfaceParams make_surface(const Material& m, const SurfaceInputs& in) {
  const Vec3f base = m.base_color * in.color;
  const float metallic = clamp(m.metallic * in.roughness_metallic.y, 0.0f, 1.0f);
  const float transmission = clamp(m.transmission * in.transmission, 0.0f, 1.0f);
  const float dielectric_f0 = 0.08f * clamp(m.specular, 0.0f, 1.0f);
  SurfaceParams s;
  s.diffuse = base * ((1 - metallic) * (1 - transmission));
  s.transmit = m.transmission_color * ((1 - metallic) * transmission);
  s.f0 = lerp(Vec3f{dielectric_f0, dielectric_f0, dielectric_f0}, base, metallic);
  const float r = clamp(m.roughness * in.roughness_metallic.x, 0.03f, 1.0f);
  s.alpha = r * r;
  s.coat = clamp(m.coat, 0.0f, 1.0f);
  const float rc = clamp(m.coat_roughness, 0.03f, 1.0f);
  s.coat_alpha = rc * rc;
  if (const float film = clamp(m.iridescence * in.iridescence, 0.0f, 1.0f); film > 0)
    s.film =
        make_film(m.iridescence_ior,
                  std::max(0.0f, lerp(m.iridescence_thickness_min, m.iridescence_thickness_max, in.film)), s.f0, film);
  if (m.refraction_ior > 0) s.eta = in.from_inside ? 1 / m.refraction_ior : m.refraction_ior;
  return s;
}

BsdfAt bsdf_at(const SurfaceParams& s, Vec3f wo) {
  BsdfAt b{s, wo, {0, 0, 0, 0}, 0, 0};
  if (wo.z <= 0 || s.eta > 0) return b;
  b.under_coat = under_coat(s, wo.z);
  const Vec3f fresnel = mean_specular_fresnel(s, wo.z);
  b.into_base = b.under_coat * (1 - max_component(fresnel));
  // Each lobe chosen by its estimated albedo, every lobe that exists at least 5 % of the time.
  std::array<float, 4>& p = b.lobe;
  p = {s.coat * coat_fresnel(wo.z), b.under_coat * b.under_coat * luminance(fresnel),
       b.into_base * b.into_base * luminance(s.diffuse), b.into_base * b.into_base * luminance(s.transmit)};
  float sum = 0;
  for (float v : p) sum += v;
  if (!(sum > 0)) {
    p = {0, 0, 1, 0};  // a black surface: sample something harmless
    return b;
  }
  for (float& v : p) v = v > 0 ? std::max(v / sum, 0.05f) : 0;
  sum = 0;
  for (float v : p) sum += v;
  for (float& v : p) v /= sum;
  return b;
}

namespace {

// A rough dielectric boundary (Walter et al. 2007), transporting radiance:
// f and the density of sampling wi.
BsdfValue evaluate_dielectric(const SurfaceParams& s, Vec3f wo, Vec3f wi) {
  const float eta = s.eta;
  if (wi.z > 0) {
    const Vec3f h = normalize(wo + wi);
    const float cos_oh = dot(wo, h);
    if (cos_oh <= 0) return {};
    const float f = fresnel_dielectric(cos_oh, eta), d = ggx_d(s.alpha, h.z);
    const float v = f * d * smith_visibility(s.alpha, wo.z, wi.z);
    return {{v, v, v}, f * d * h.z / (4 * cos_oh)};
  }
  // The generalised half vector of a refraction, on wo's side.
  Vec3f h = normalize(wo + wi * eta);
  if (h.z < 0) h = -h;
  const float cos_oh = dot(wo, h), cos_ih = dot(wi, h);
  if (cos_oh <= 0 || cos_ih >= 0) return {};  // not a refraction through this microfacet
  const float f = fresnel_dielectric(cos_oh, eta), d = ggx_d(s.alpha, h.z);
  const float denom = cos_oh + eta * cos_ih;
  const float g2 = smith_visibility(s.alpha, wo.z, wi.z) * 4 * wo.z * -wi.z;
  // Radiance crossing into a denser medium is concentrated by eta^2, which
  // cancels the Jacobian's eta^2.
  const float v = (1 - f) * d * g2 * cos_oh * -cos_ih / (wo.z * -wi.z * denom * denom);
  return {{v, v, v}, (1 - f) * d * h.z * eta * eta * -cos_ih / (denom * denom)};
}

BsdfSample sample_dielectric(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u) {
  BsdfSample out;
  const Vec3f h = sample_ggx_normal(s.alpha, u);
  const float cos_oh = dot(wo, h);
  if (cos_oh <= 0) return out;
  const bool reflected = u_lobe < fresnel_dielectric(cos_oh, s.eta);
  if (reflected) {
    out.wi = reflect(wo, h);
  } else {
    const float sin2_t = (1 - cos_oh * cos_oh) / (s.eta * s.eta);
    const float cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
    out.wi = normalize(h * (cos_oh / s.eta - cos_t) - wo / s.eta);
  }
  // A reflection below the surface or a refraction above it is no sample
  // (evaluate_dielectric would take it for the other).
  if (reflected ? out.wi.z <= 0 : out.wi.z >= 0) return out;
  const BsdfValue value = evaluate_dielectric(s, wo, out.wi);
  out.pdf = value.pdf;
  if (!(out.pdf > 0)) return out;
  out.weight = value.f * (std::abs(out.wi.z) / out.pdf);
  if (s.alpha < kSharpAlpha) out.sharp = out.weight;
  return out;
}

}  // namespace

BsdfValue evaluate_bsdf(const BsdfAt& b, Vec3f wi) {
  const SurfaceParams& s = b.s;
  const Vec3f wo = b.wo;
  const std::array<float, 4>& p = b.lobe;
  if (wo.z <= 0 || wi.z == 0) return {};
  if (s.eta > 0) {
    BsdfValue out = evaluate_dielectric(s, wo, wi);
    if (s.alpha < kSharpAlpha) out.sharp = out.f;
    return out;
  }
  // The diffuse base sees what the coat and the specular layer let through,
  // on the way in and out; the far side of a sheet has the same layers.
  const float through = b.into_base * into_base(s, std::abs(wi.z));
  if (wi.z < 0) return {s.transmit * (through / kPi), p[kTransmit] * -wi.z / kPi};
  const Vec3f h = normalize(wo + wi);
  const float cos_ih = dot(wi, h), to_reflection = h.z / (4 * dot(wo, h));  // dwh / dwi, times cos_h
  const float d = ggx_d(s.alpha, h.z);
  const Vec3f spec =
      specular_fresnel(s, cos_ih) * (d * smith_visibility(s.alpha, wo.z, wi.z) * b.under_coat * under_coat(s, wi.z));
  BsdfValue out{s.diffuse * (through / kPi) + spec, p[kDiffuse] * wi.z / kPi};
  if (s.alpha < kSharpAlpha) out.sharp = spec;
  if (p[kSpecular] > 0) out.pdf += p[kSpecular] * d * to_reflection;
  if (s.coat > 0) {
    const float d_coat = ggx_d(s.coat_alpha, h.z);
    const float c = s.coat * coat_fresnel(cos_ih) * d_coat * smith_visibility(s.coat_alpha, wo.z, wi.z);
    out.f += Vec3f{c, c, c};
    if (s.coat_alpha < kSharpAlpha) out.sharp += Vec3f{c, c, c};
    if (p[kCoat] > 0) out.pdf += p[kCoat] * d_coat * to_reflection;
  }
  return out;
}

Vec3f eval_bsdf(const BsdfAt& b, Vec3f wi) { return evaluate_bsdf(b, wi).f; }
float pdf_bsdf(const BsdfAt& b, Vec3f wi) { return evaluate_bsdf(b, wi).pdf; }

BsdfSample sample_bsdf(const BsdfAt& b, float u_lobe, Vec2f u) {
  BsdfSample out;
  if (b.wo.z <= 0) return out;
  if (b.s.eta > 0) return sample_dielectric(b.s, b.wo, u_lobe, u);
  const std::array<float, 4>& p = b.lobe;
  if (u_lobe < p[kCoat] + p[kSpecular]) {
    out.wi = reflect(b.wo, sample_ggx_normal(u_lobe < p[kCoat] ? b.s.coat_alpha : b.s.alpha, u));
    if (out.wi.z <= 0) return out;  // a microfacet reflection below the surface
  } else if (u_lobe < p[kCoat] + p[kSpecular] + p[kDiffuse]) {
    out.wi = sample_cosine(u);
  } else {
    out.wi = sample_cosine(u);
    out.wi.z = -out.wi.z;
  }
  if (out.wi.z == 0) return out;
  const BsdfValue value = evaluate_bsdf(b, out.wi);
  out.pdf = value.pdf;
  if (!(out.pdf > 0)) return out;
  out.weight = value.f * (std::abs(out.wi.z) / out.pdf);
  out.sharp = value.sharp * (std::abs(out.wi.z) / out.pdf);
  return out;
}

Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) { return eval_bsdf(bsdf_at(s, wo), wi); }
float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) { return pdf_bsdf(bsdf_at(s, wo), wi); }
BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u) {
  return sample_bsdf(bsdf_at(s, wo), u_lobe, u);
}

}  // namespace finray::render
