#include "renderer/bsdf.h"

#include <cmath>

namespace finray::render {
namespace {

float luminance(Vec3f c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// Schlick's Fresnel, with the grazing value f90 faded out for reflectances
// below 2 % (Filament's f90 = saturate(50 f0)), so that specular = 0 means
// no specular lobe at all: a pure Lambertian surface.
Vec3f fresnel_schlick(Vec3f f0, float cos_theta) {
  const float m = std::pow(1 - clamp(cos_theta, 0.0f, 1.0f), 5.0f);
  const float f90 = clamp(50.0f * max_component(f0), 0.0f, 1.0f);
  return f0 + (Vec3f{f90, f90, f90} - f0) * m;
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

// Probability of choosing the specular lobe for this wo.
float specular_probability(const SurfaceParams& s, float cos_o) {
  const float spec = luminance(fresnel_schlick(s.f0, cos_o));
  const float diff = luminance(s.diffuse);
  if (spec <= 0) return diff > 0 ? 0.0f : 0.5f;
  if (diff <= 0) return 1.0f;
  return clamp(spec / (spec + diff), 0.1f, 0.9f);
}

}  // namespace

SurfaceParams make_surface(const Material& m, Vec3f vertex_color) {
  const Vec3f base = m.base_color * vertex_color;
  const float metallic = clamp(m.metallic, 0.0f, 1.0f);
  const float dielectric_f0 = 0.08f * clamp(m.specular, 0.0f, 1.0f);
  SurfaceParams s;
  s.diffuse = base * (1 - metallic);
  s.f0 = lerp(Vec3f{dielectric_f0, dielectric_f0, dielectric_f0}, base, metallic);
  const float r = clamp(m.roughness, 0.03f, 1.0f);
  s.alpha = r * r;
  return s;
}

Vec3f eval_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) {
  if (wo.z <= 0 || wi.z <= 0) return {};
  const Vec3f h = normalize(wo + wi);
  const Vec3f F = fresnel_schlick(s.f0, dot(wi, h));
  const Vec3f spec = F * (ggx_d(s.alpha, h.z) * smith_visibility(s.alpha, wo.z, wi.z));
  // The diffuse base sees what the coating's Fresnel lets through.
  const float through = 1 - max_component(fresnel_schlick(s.f0, wo.z));
  return s.diffuse * (through / kPi) + spec;
}

float pdf_bsdf(const SurfaceParams& s, Vec3f wo, Vec3f wi) {
  if (wo.z <= 0 || wi.z <= 0) return 0;
  const Vec3f h = normalize(wo + wi);
  const float p_spec = specular_probability(s, wo.z);
  const float spec = ggx_d(s.alpha, h.z) * h.z / (4 * dot(wo, h));
  return p_spec * spec + (1 - p_spec) * wi.z / kPi;
}

BsdfSample sample_bsdf(const SurfaceParams& s, Vec3f wo, float u_lobe, Vec2f u) {
  BsdfSample out;
  if (wo.z <= 0) return out;
  if (u_lobe < specular_probability(s, wo.z)) {
    // GGX distribution of normals: cos^2 theta_h = (1 - u) / (1 + (a^2 - 1) u) (Walter et al. 2007, eq. 35).
    const float a2 = s.alpha * s.alpha;
    const float cos_h = std::sqrt((1 - u.x) / (1 + (a2 - 1) * u.x));
    const float sin_h = std::sqrt(std::max(0.0f, 1 - cos_h * cos_h));
    const float phi = 2 * kPi * u.y;
    const Vec3f h = {sin_h * std::cos(phi), sin_h * std::sin(phi), cos_h};
    out.wi = h * (2 * dot(wo, h)) - wo;
  } else {
    // Cosine-weighted hemisphere (Malley's method).
    const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    out.wi = {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1 - u.x))};
  }
  if (out.wi.z <= 0) return out;
  out.pdf = pdf_bsdf(s, wo, out.wi);
  if (!(out.pdf > 0)) return out;
  out.weight = eval_bsdf(s, wo, out.wi) * (out.wi.z / out.pdf);
  return out;
}

}  // namespace finray::render
