// A path's vertex: where it scatters, on a surface (its BSDF) or in the
// water (the Henyey-Greenstein phase function), with the sun's direction as
// a guide in water. What the path tracer lights and samples (integrator.cpp).
#pragma once

#include <cmath>

#include "renderer/bsdf.h"
#include "renderer/medium.h"
#include "renderer/sampler.h"
#include "renderer/surface_point.h"

namespace finray::render {

// How far off a surface at p a ray leaving it starts, against rounding in
// the hit point: relative to p's magnitude.
inline float ray_offset(Vec3f p) {
  return 1e-4f * (1 + max_component(Vec3f{std::abs(p.x), std::abs(p.y), std::abs(p.z)}));
}

// What a path vertex does to light: a surface's BSDF or the medium's phase
// function, as f |cos| (or the phase) and the density of sampling it.
// Made where it is, by where it is: on_surface or in_water.
class Vertex {
 public:
  // A surface vertex, met travelling along `dir`; `guide` and the water's
  // anisotropy g for a surface in water (see sample()).
  static Vertex on_surface(const SurfacePoint& sp, Vec3f dir, const Vec3f* guide = nullptr, float g = 0) {
    Vertex v(sp.p, dir, guide, guide ? kGuidedSurface : 0, g);
    v.ng_ = sp.ng, v.n_ = sp.ns, v.clear_ = sp.material->refraction_ior > 0;
    make_basis(v.n_, v.t_, v.b_);
    v.bsdf_ = bsdf_at(make_surface(*sp.material, sp.in), v.local(-dir));
    v.eps_ = ray_offset(v.p_);
    return v;
  }
  // A point of the water at p, reached travelling along `dir`, its phase
  // function's anisotropy g. `guide`, when given, is the direction toward
  // the sun: see sample().
  static Vertex in_water(Vec3f p, Vec3f dir, const Vec3f* guide, float g) {
    Vertex v(p, dir, guide, guide ? kGuidedMedium : 0, g);
    v.in_medium_ = true;
    return v;
  }

  Vec3f p() const { return p_; }
  // A clear refracting body's surface (see Path::past_clear).
  bool clear() const { return clear_; }

  // f |cos| toward wi, the density with which sample() picks wi, and the
  // part of f from near-mirror lobes (BsdfValue::sharp; none in the water,
  // whose phase function blurs).
  struct Value {
    Vec3f f;
    float pdf = 0;
    Vec3f sharp;
  };
  Value value(Vec3f wi) const {
    if (in_medium_) {
      const float f = hg_phase(g_, dot(dir_, wi));
      return {{f, f, f}, guided_pdf(f, wi), {}};
    }
    const Vec3f l = local(wi);
    if (!consistent(wi, l)) return {};
    const BsdfValue v = evaluate_bsdf(bsdf_, l);
    return {v.f * std::abs(l.z), guided_pdf(v.pdf, wi), v.sharp * std::abs(l.z)};
  }
  // A new direction, its weight value / pdf and its pdf (zero: none), and
  // the part of the weight from near-mirror lobes.
  struct Sample {
    Vec3f wi, weight;
    float pdf = 0;
    Vec3f sharp;
  };
  Sample sample(Sampler& sampler) const {
    // Under a sun, the light arriving at a point of the water is concentrated
    // about the sun's direction (the water scatters forward: its
    // single-scattered light has the phase function's shape about the sun),
    // while the phase function is concentrated about the path's own
    // direction, and a surface's BSDF about its normal or its mirror
    // direction. Their product, the next vertex's light, is sampled by a
    // mixture of the two lobes, weighted by the one-sample balance heuristic:
    // with the phase function alone, the rare direction toward the sun found
    // the sun's bright aureole and made fireflies. A medium vertex draws the
    // choice of lobe even without a guide.
    const bool about_guide = (in_medium_ || guide_) && sampler.next() < guide_share_;
    if (about_guide || in_medium_) {
      const Vec3f wi = sample_hg(g_, about_guide ? *guide_ : dir_, sampler.next2());
      const Value v = value(wi);
      if (!(v.pdf > 0)) return {wi, {}, v.pdf, {}};
      return {wi, v.f / v.pdf, v.pdf, v.sharp / v.pdf};
    }
    const float u_lobe = sampler.next();
    const BsdfSample bs = sample_bsdf(bsdf_, u_lobe, sampler.next2());
    const Vec3f wi = t_ * bs.wi.x + b_ * bs.wi.y + n_ * bs.wi.z;
    const float pdf = bs.pdf > 0 && consistent(wi, bs.wi) ? guided_pdf(bs.pdf, wi) : 0.0f;
    if (!(pdf > 0)) return {wi, {}, pdf, {}};
    return {wi, bs.weight * (bs.pdf / pdf), pdf, bs.sharp * (bs.pdf / pdf)};
  }
  // Where a ray leaving toward wi starts: off the surface on wi's side.
  Vec3f origin_toward(Vec3f wi) const {
    if (in_medium_) return p_;
    return p_ + ng_ * (dot(wi, ng_) > 0 ? eps_ : -eps_);
  }

 private:
  Vertex(Vec3f p, Vec3f dir, const Vec3f* guide, float guide_share, float g)
      : p_(p), dir_(dir), guide_(guide), guide_share_(guide_share), g_(g) {}
  Vec3f local(Vec3f v) const { return {dot(v, t_), dot(v, b_), dot(v, n_)}; }
  // The shading and the geometric normal agree on which side wi leaves:
  // where they disagree (a shading-normal artefact) nothing is scattered.
  bool consistent(Vec3f wi, Vec3f l) const { return (dot(wi, ng_) > 0) == (l.z > 0) && l.z != 0; }

  // The share of directions drawn about the guide in water, and at a
  // surface in water. A few about the sun are enough to find its aureole
  // without fireflies; half of them, as first chosen, sent every other path
  // up toward the sun, away from the floor's light and the forward lobe:
  // the unclamped water frame's noise was 0.265 against 0.174, in 15 % less
  // time (0.1 measured best of 0, 0.05, 0.1, 0.25 and 0.5, and better than
  // shares that depend on the angle to the sun; docs/performance.md, "Both
  // vertices of every later segment").
  static constexpr float kGuidedMedium = 0.1f;
  static constexpr float kGuidedSurface = 0.25f;
  // The density of wi: the vertex's own (its BSDF's or phase function's),
  // mixed with the guide's lobe.
  float guided_pdf(float own_pdf, Vec3f wi) const {
    return guide_ ? (1 - guide_share_) * own_pdf + guide_share_ * hg_phase(g_, dot(*guide_, wi)) : own_pdf;
  }

  Vec3f p_, ng_, n_, t_, b_, dir_;
  const Vec3f* guide_ = nullptr;
  float guide_share_ = 0;  // of the directions drawn about the guide
  BsdfAt bsdf_{};
  float g_ = 0, eps_ = 0;
  bool in_medium_ = false, clear_ = false;
};

}  // namespace finray::render
