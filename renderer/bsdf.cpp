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
// Share that passes the coat and the specular layer to the diffuse base.
float into_base(const SurfaceParams& s, float cos_theta) {
  return under_coat(s, cos_theta) * (1 - max_component(specular_fresnel(s, cos_theta)));
}

// XYZ colour matching functions in Fourier space, at an optical path
// difference (nanometres) with a phase shift per channel, as linear sRGB: the
// Gaussian fit of Belcour & Barla 2017 (their supplemental code, as
// KHR_materials_iridescence's reference implementation gives it).
Vec3f film_sensitivity(float opd_nm, Vec3f shift) {
  const double phase = 2 * 3.14159265358979 * double(opd_nm) * 1e-9;
  constexpr double val[3] = {5.4856e-13, 4.4201e-13, 5.2481e-13};
  constexpr double pos[3] = {1.6810e+06, 1.7953e+06, 2.2084e+06};
  constexpr double var[3] = {4.3278e+09, 9.3046e+09, 6.6121e+09};
  double xyz[3];
  for (int c = 0; c < 3; ++c)
    xyz[c] = val[c] * std::sqrt(2 * 3.14159265358979 * var[c]) * std::cos(pos[c] * phase + double(shift[c])) *
             std::exp(-phase * phase * var[c]);
  xyz[0] += 9.7470e-14 * std::sqrt(2 * 3.14159265358979 * 4.5282e+09) *
            std::cos(2.2399e+06 * phase + double(shift[0])) * std::exp(-4.5282e+09 * phase * phase);
  for (double& v : xyz) v /= 1.0685e-7;
  return {float(3.2404542 * xyz[0] - 1.5371385 * xyz[1] - 0.4985314 * xyz[2]),
          float(-0.9692660 * xyz[0] + 1.8760108 * xyz[1] + 0.0415560 * xyz[2]),
          float(0.0556434 * xyz[0] - 0.2040259 * xyz[1] + 1.0572252 * xyz[2])};
}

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

Vec3f thin_film_reflectance(float film_ior, float thickness_nm, Vec3f f0, float cos1) {
  cos1 = clamp(cos1, 0.0f, 1.0f);
  // The film's index fades to the outside's as it thins to nothing.
  const float eta2 = lerp(1.0f, film_ior, smoothstep(0.0f, 30.0f, thickness_nm));
  const float sin2_sq = sq(1 / eta2) * (1 - cos1 * cos1);
  if (sin2_sq >= 1) return {1, 1, 1};  // total internal reflection
  const float cos2 = std::sqrt(1 - sin2_sq);
  // The first interface, outside to film: exact, so that no film is no interface.
  const float r12 = fresnel_dielectric(cos1, eta2);
  const float t121 = 1 - r12;
  const float phi12 = eta2 < 1 ? kPi : 0, phi21 = kPi - phi12;
  // The second, film to base: the base's index per channel from its f0.
  Vec3f r23, phi23;
  for (int c = 0; c < 3; ++c) {
    const float s = std::sqrt(clamp(f0[c], 0.0f, 0.9999f));
    const float eta3 = (1 + s) / (1 - s);
    const float r1 = sq((eta3 - eta2) / (eta3 + eta2));
    r23[c] = r1 + (1 - r1) * schlick_weight(cos2);
    phi23[c] = eta3 < eta2 ? kPi : 0;
  }
  const float opd = 2 * eta2 * thickness_nm * cos2;  // optical path difference
  const Vec3f phi = Vec3f{phi21, phi21, phi21} + phi23;
  Vec3f r123, rs, reflectance;
  for (int c = 0; c < 3; ++c) {
    r123[c] = clamp(r12 * r23[c], 1e-5f, 0.9999f);
    rs[c] = t121 * t121 * r23[c] / (1 - r123[c]);
    reflectance[c] = r12 + rs[c];  // the mean over wavelengths
  }
  // The interference terms: pairs of Diracs in Fourier space.
  Vec3f cm = rs - Vec3f{t121, t121, t121};
  for (int m = 1; m <= 4; ++m) {
    for (int c = 0; c < 3; ++c) cm[c] *= std::sqrt(r123[c]);
    const Vec3f sm = film_sensitivity(float(m) * opd, phi * float(m)) * 2.0f;
    reflectance += cm * sm;
  }
  return min(max(reflectance, Vec3f{}), Vec3f{1, 1, 1});
}

Vec3f specular_fresnel(const SurfaceParams& s, float cos_theta) {
  const Vec3f plain = fresnel_schlick(s.f0, cos_theta);
  if (s.film <= 0) return plain;
  return lerp(plain, thin_film_reflectance(s.film_ior, s.film_thickness, s.f0, cos_theta), s.film);
}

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
  s.film = clamp(m.iridescence * in.iridescence, 0.0f, 1.0f);
  s.film_ior = std::max(m.iridescence_ior, 1.0f);
  s.film_thickness = std::max(0.0f, lerp(m.iridescence_thickness_min, m.iridescence_thickness_max, in.film));
  if (m.refraction_ior > 0) s.eta = in.from_inside ? 1 / m.refraction_ior : m.refraction_ior;
  return s;
}

BsdfAt bsdf_at(const SurfaceParams& s, Vec3f wo) {
  BsdfAt b{s, wo, {0, 0, 0, 0}, 0};
  if (wo.z <= 0 || s.eta > 0) return b;
  b.into_base = into_base(s, wo.z);
  // Each lobe chosen by its estimated albedo, every lobe that exists at least 5 % of the time.
  std::array<float, 4>& p = b.lobe;
  const float coat_through = under_coat(s, wo.z);
  p = {s.coat * coat_fresnel(wo.z), coat_through * coat_through * luminance(specular_fresnel(s, wo.z)),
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
  return out;
}

}  // namespace

BsdfValue evaluate_bsdf(const BsdfAt& b, Vec3f wi) {
  const SurfaceParams& s = b.s;
  const Vec3f wo = b.wo;
  const std::array<float, 4>& p = b.lobe;
  if (wo.z <= 0 || wi.z == 0) return {};
  if (s.eta > 0) return evaluate_dielectric(s, wo, wi);
  // The diffuse base sees what the coat and the specular layer let through,
  // on the way in and out; the far side of a sheet has the same layers.
  const float through = b.into_base * into_base(s, std::abs(wi.z));
  if (wi.z < 0) return {s.transmit * (through / kPi), p[kTransmit] * -wi.z / kPi};
  const Vec3f h = normalize(wo + wi);
  const float cos_ih = dot(wi, h), to_reflection = h.z / (4 * dot(wo, h));  // dwh / dwi, times cos_h
  const float d = ggx_d(s.alpha, h.z);
  const Vec3f spec = specular_fresnel(s, cos_ih) *
                     (d * smith_visibility(s.alpha, wo.z, wi.z) * under_coat(s, wo.z) * under_coat(s, wi.z));
  BsdfValue out{s.diffuse * (through / kPi) + spec, p[kDiffuse] * wi.z / kPi};
  if (p[kSpecular] > 0) out.pdf += p[kSpecular] * d * to_reflection;
  if (s.coat > 0) {
    const float d_coat = ggx_d(s.coat_alpha, h.z);
    const float c = s.coat * coat_fresnel(cos_ih) * d_coat * smith_visibility(s.coat_alpha, wo.z, wi.z);
    out.f += Vec3f{c, c, c};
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
  return out;
}

Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) { return eval_bsdf(bsdf_at(s, wo), wi); }
float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) { return pdf_bsdf(bsdf_at(s, wo), wi); }
BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u) {
  return sample_bsdf(bsdf_at(s, wo), u_lobe, u);
}

}  // namespace finray::render
