#include "renderer/bsdf.h"

#include <array>
#include <cmath>

namespace finray::render {
namespace {

constexpr float kCoatF0 = 0.04f;  // a clear layer of index 1.5

// Schlick's Fresnel, with the grazing value f90 faded out for reflectances
// below 2 % (Filament's f90 = saturate(50 f0)), so that specular = 0 means
// no specular lobe at all: a pure Lambertian surface.
Vec3f fresnel_schlick(Vec3f f0, float cos_theta) {
  const float c = 1 - clamp(cos_theta, 0.0f, 1.0f), c2 = c * c;
  const float m = c2 * c2 * c;
  const float f90 = clamp(50.0f * max_component(f0), 0.0f, 1.0f);
  return f0 + (Vec3f{f90, f90, f90} - f0) * m;
}
// The same for the coat's scalar f0 (above 2 %, so its f90 is 1).
float coat_fresnel(float cos_theta) {
  const float c = 1 - clamp(cos_theta, 0.0f, 1.0f), c2 = c * c;
  return kCoatF0 + (1 - kCoatF0) * (c2 * c2 * c);
}

float ggx_d(float alpha, float cos_h) {
  const float a2 = alpha * alpha;
  const float d = cos_h * cos_h * (a2 - 1) + 1;
  return a2 / (kPi * d * d);
}

// Height-correlated Smith visibility V = G2 / (4 cos_o cos_i) (Heitz 2014, eq. 99).
float smith_visibility(float alpha, float cos_o, float cos_i) {
  const float a2 = alpha * alpha;
  const float lo = cos_i * std::sqrt(cos_o * cos_o * (1 - a2) + a2);
  const float li = cos_o * std::sqrt(cos_i * cos_i * (1 - a2) + a2);
  return 0.5f / (lo + li);
}

// GGX distribution of normals: cos^2 theta_h = (1 - u) / (1 + (a^2 - 1) u) (Walter et al. 2007, eq. 35).
Vec3f sample_ggx_reflection(float alpha, Vec3f wo, Vec2f u) {
  const float a2 = alpha * alpha;
  const float cos_h = std::sqrt((1 - u.x) / (1 + (a2 - 1) * u.x));
  const float sin_h = std::sqrt(std::max(0.0f, 1 - cos_h * cos_h));
  const float phi = 2 * kPi * u.y;
  const Vec3f h = {sin_h * std::cos(phi), sin_h * std::sin(phi), cos_h};
  return h * (2 * dot(wo, h)) - wo;
}

// Cosine-weighted hemisphere about +z (Malley's method).
Vec3f sample_cosine(Vec2f u) {
  const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1 - u.x))};
}

enum Lobe { kCoat, kSpecular, kDiffuse, kTransmit };  // indices into BsdfAt::lobe

// Share of the light that reaches the base under the coat, seen from cos_o.
float under_coat(const SurfaceParams& s, float cos_o) { return 1 - s.coat * coat_fresnel(cos_o); }

}  // namespace

SurfaceParams make_surface(const Material& m, Vec3f vertex_color, Vec2f roughness_metallic) {
  const Vec3f base = m.base_color * vertex_color;
  const float metallic = clamp(m.metallic * roughness_metallic.y, 0.0f, 1.0f);
  const float transmission = clamp(m.transmission, 0.0f, 1.0f);
  const float dielectric_f0 = 0.08f * clamp(m.specular, 0.0f, 1.0f);
  SurfaceParams s;
  s.diffuse = base * ((1 - metallic) * (1 - transmission));
  s.transmit = base * ((1 - metallic) * transmission);
  s.f0 = lerp(Vec3f{dielectric_f0, dielectric_f0, dielectric_f0}, base, metallic);
  const float r = clamp(m.roughness * roughness_metallic.x, 0.03f, 1.0f);
  s.alpha = r * r;
  s.coat = clamp(m.coat, 0.0f, 1.0f);
  const float rc = clamp(m.coat_roughness, 0.03f, 1.0f);
  s.coat_alpha = rc * rc;
  return s;
}

BsdfAt bsdf_at(const SurfaceParams& s, Vec3f wo) {
  BsdfAt b{s, wo, {0, 0, 0, 0}, 0, 0};
  if (wo.z <= 0) return b;
  b.base = under_coat(s, wo.z);
  const Vec3f fresnel = fresnel_schlick(s.f0, wo.z);
  b.through = 1 - max_component(fresnel);
  // Each lobe chosen by its estimated albedo, every lobe that exists at least 5 % of the time.
  std::array<float, 4>& p = b.lobe;
  p = {s.coat * coat_fresnel(wo.z), b.base * luminance(fresnel), b.base * b.through * luminance(s.diffuse),
       b.base * b.through * luminance(s.transmit)};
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

BsdfValue evaluate_bsdf(const BsdfAt& b, Vec3f wi) {
  const SurfaceParams& s = b.s;
  const Vec3f wo = b.wo;
  const std::array<float, 4>& p = b.lobe;
  if (wo.z <= 0 || wi.z == 0) return {};
  // The diffuse base sees what the specular layer's Fresnel lets through.
  if (wi.z < 0) return {s.transmit * (b.base * b.through / kPi), p[kTransmit] * -wi.z / kPi};
  const Vec3f h = normalize(wo + wi);
  const float cos_ih = dot(wi, h), to_reflection = h.z / (4 * dot(wo, h));  // dwh / dwi, times cos_h
  const float d = ggx_d(s.alpha, h.z);
  const Vec3f spec = fresnel_schlick(s.f0, cos_ih) * (d * smith_visibility(s.alpha, wo.z, wi.z));
  BsdfValue out{(s.diffuse * (b.through / kPi) + spec) * b.base, p[kDiffuse] * wi.z / kPi};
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
  const std::array<float, 4>& p = b.lobe;
  if (u_lobe < p[kCoat] + p[kSpecular]) {
    out.wi = sample_ggx_reflection(u_lobe < p[kCoat] ? b.s.coat_alpha : b.s.alpha, b.wo, u);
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
