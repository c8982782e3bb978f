#include "renderer/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include "renderer/bsdf.h"
#include "renderer/distance_sampling.h"
#include "renderer/medium.h"
#include "renderer/path_vertex.h"
#include "renderer/surface_point.h"

namespace finray::render {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// Ray cones (Akenine-Moller et al. 2021, "Improved Shader and Texture Level of
// Detail Using Ray Cones"): the spread a bounce adds, in radians. A rough
// surface's lobe is wider and a mirror's narrower; one fixed value is our
// choice, as a bounce's texture lookups only need to be blurred enough not to alias.
constexpr float kBounceConeSpread = 0.2f;
// Russian roulette starts after this many bounces (docs/performance.md, "Under water").
constexpr int kRouletteFromDepth = 5;

float power_heuristic(float pdf_a, float pdf_b) {
  const float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
  return a + b > 0 ? a / (a + b) : 0;
}

float mean(Vec3f v) { return (v.x + v.y + v.z) / 3; }

class PathTracer {
 public:
  PathTracer(const World& world, const PreparedLights& lights, const RenderSettings& settings, Sampler& sampler,
             std::uint64_t& rays)
      : world_(world),
        lights_(lights),
        settings_(settings),
        sampler_(sampler),
        rays_(rays),
        medium_(world.medium ? &*world.medium : nullptr),
        sample_environment_(lights.environment.emits() && (lights.environment.sampled_as_light() ||
                                                           settings.light_sampling == LightSampling::lights_only)),
        lights_along_rays_(settings.light_sampling != LightSampling::bsdf_only &&
                           (!lights.suns.empty() || sample_environment_)),
        soft_environment_(lights.environment.soft()) {
    // The brightest sun guides the directions drawn in the water.
    float brightest = 0;
    for (const SunCone& sun : lights.suns)
      if (luminance(sun.irradiance) > brightest) brightest = luminance(sun.irradiance), sun_ = &sun;
    if (sun_) guide_ = &sun_->axis;
  }

  Vec3f trace(Ray ray, FirstSurface* first, const KnownHit* known, Vec3f* smooth) {
    const Light l = walk({ray, {1, 1, 1}, 0, false, 0}, first, true, known);
    const float limit = settings_.clamp_indirect, peak = max_component(l.indirect);
    const Vec3f clamped = limit > 0 && peak > limit ? l.indirect * (limit / peak) : l.indirect;
    if (smooth) *smooth = l.soft + clamped;
    return l.direct + l.soft + clamped;
  }

 private:
  // What reaches `origin` from infinitely far along wi: zero when blocked,
  // else the medium's transmittance. `past_clear`: clear refracting bodies
  // do not block it (see Path::past_clear).
  Vec3f visibility(Vec3f origin, Vec3f wi, float time, bool past_clear) {
    ++rays_;
    if (world_.rays.occluded(origin, wi, 0.0f, kInfinity, time, past_clear)) return {};
    if (!medium_) return {1, 1, 1};
    return transmittance(*medium_, length_in_medium(*medium_, origin, wi, kInfinity));
  }
  // A path in progress.
  struct Path {
    Ray ray;  // the segment about to be traced
    Vec3f throughput;
    int depth;          // scattering events so far
    bool after_vertex;  // the ray leaves a scattering vertex (not the camera)
    float scatter_pdf;  // the density with which that vertex chose the ray
    // That vertex's light from the suns and the environment was estimated
    // along the camera ray (line_scattering): the suns' discs the ray finds
    // are left out, and the environment is weighted against the line's
    // samples, whose density at the vertex over the vertex's own density is
    // line_density.
    bool lights_on_line = false;
    float line_density = 0;
    // A clear refracting body (an eye's cornea) is seen by the camera and
    // through itself: by the path while it has met nothing else. Once the
    // path has scattered anywhere else, its rays and its vertices' shadow
    // rays pass through such bodies, as a production renderer's per-ray
    // visibility does: what lies inside (the iris) is lit by the sun
    // directly, both by next-event estimation and by the rays its BSDF
    // draws, rather than by a caustic that only those rays could find
    // (fireflies). The bodies cast no shadow.
    bool past_clear = false;
    // Per channel, the share of the ray's weight at that vertex from lobes
    // that blur the environment, where it is soft (Received::soft); zero
    // for a camera ray.
    Vec3f soft_share;
  };
  // Light arriving at a vertex or along a ray, for the denoiser's split
  // (LightSplit): `soft` is the environment's, when it is soft, through the
  // lobes that blur it; `sharp` the rest.
  struct Received {
    Vec3f sharp, soft;
  };
  // Light a path brings back, by how many scattering vertices it passed.
  struct Light {
    Vec3f direct;    // at most one vertex: light seen directly or reflected once, but for
    Vec3f soft;      // Received::soft after one vertex (see trace_radiance)
    Vec3f indirect;  // two or more
    void add(Vec3f c, int vertices) { (vertices <= 1 ? direct : indirect) += c; }
    void add(const Received& r, Vec3f throughput, int vertices) {
      if (vertices == 1) {
        direct += throughput * r.sharp, soft += throughput * r.soft;
      } else {
        add(throughput * (r.sharp + r.soft), vertices);
      }
    }
  };
  // What the environment and the suns send along a ray that meets nothing,
  // weighted against the chance that light sampling found it (per unit throughput).
  Received escaped(const Path& path) const {
    LightParts l;
    if (path.lights_on_line) {
      // The suns' discs are left out. The environment: found by this path
      // alone when it is not sampled as a light, by the line alone when only
      // lights are sampled, else weighted against the line (balance heuristic).
      const EnvironmentLight& env = lights_.environment;
      const Vec3f dir = path.ray.dir;
      if (!sample_environment_) l.environment = env.radiance(dir);
      else if (settings_.light_sampling == LightSampling::mis)
        l.environment = env.radiance(dir) * (path.scatter_pdf / (path.scatter_pdf + path.line_density * env.pdf(dir)));
    } else {
      l = escaped_light(lights_, path.ray.origin, path.ray.dir, sample_environment_,
                        [&](auto light_pdf) { return escape_weight(path.after_vertex, path.scatter_pdf, light_pdf); });
    }
    const Vec3f soft = l.environment * path.soft_share;
    return {l.lights + l.environment - soft, soft};
  }
  // Follows the path to its end; `first` receives its first surface; `split`
  // splits its first segment through the medium (see there); `known` is the
  // first segment's closest hit, when it was traced already.
  Light walk(Path path, FirstSurface* first, bool split, const KnownHit* known = nullptr);
  // walk's steps, a segment at a time: the segment's closest hit (`known`'s,
  // once, else traced into `traced`; null: it escapes); its way through the
  // water; its end.
  const Hit* closest_hit(const Path& path, const KnownHit*& known, Hit& traced);
  // How a path goes on past a segment through the water: from the
  // segment's end, times end_goes_on (0: not), or from a scattering point
  // on it (point_path); `dark`: not at all.
  struct Segment {
    float end_goes_on = 1;
    std::optional<Path> point_path;
    bool dark = false;
  };
  // The segment's part [t0, t1] in the water, transmittance `through`: the
  // camera's own segment split (`split`, then cleared), a later one's both
  // vertices lit. Attenuates the path's throughput.
  Segment through_water(Path& path, float t0, float t1, bool& split, Light& light);
  void split_segment(Path& path, float t0, float t1, Vec3f through, Light& light);
  Segment later_segment(Path& path, float t0, float t1, Vec3f through, Light& light);
  // The segment's end: the light it escapes to, or what it meets (an
  // emitter's light, the surface's next-event estimate), and whether the
  // path goes on from there (its throughput times end_goes_on).
  bool segment_end(Path& path, const Hit* hit, const SurfacePoint& sp, float end_goes_on, Light& light);
  // Next-event estimation at v, then a new direction from it. `on_line`:
  // the vertex's light from the suns and the environment is estimated along
  // the camera ray instead (line_scattering). False: the path ends.
  bool scatter(Path& path, const Vertex& v, Light& light, bool on_line = false) {
    next_event(path, v, light, on_line);
    return go_on(path, v);
  }
  // scatter()'s two halves: the light v receives from the lights, added to
  // `light`, and the path's next direction from v.
  void next_event(Path& path, const Vertex& v, Light& light, bool on_line = false);
  bool go_on(Path& path, const Vertex& v);
  // The points along the segment [t0, t1] of a ray through the water at
  // which line_scattering estimates the lights, kLineStrata per channel.
  ChannelMixture line_points(const Ray& ray, float t0, float t1) const;
  static float line_density(const ChannelMixture& line, float t) {
    return float(kLineStrata * line.count()) * line.pdf(t);
  }
  // The suns' and the environment's single scattering along that segment,
  // per unit throughput; `own` is the density of the segment's own
  // scattering point, which may find the environment too (see there).
  Received line_scattering(const Ray& ray, float t0, float t1, const ChannelMixture& line, const ChannelMixture& own);
  static constexpr int kLineStrata = 1;
  // A scattering point on the segment [t0, t1] of a ray through the water,
  // drawn from `own` (the extinction truncated to the segment): its
  // distance, its density (zero: none) and its weight sigma_s T / density.
  struct ScatteringPoint {
    float t = 0, pdf = 0;
    Vec3f weight;
  };
  ScatteringPoint scattering_point(const ChannelMixture& own, float t0, float t1) {
    if (own.count() == 0) return {t0, 0, {}};
    const float u_channel = sampler_.next();
    const float t = std::min(own.sample(u_channel, sampler_.next()), t1);
    const float pdf = own.pdf(t);
    return {t, pdf, pdf > 0 ? medium_->scattering * transmittance(*medium_, t - t0) / pdf : Vec3f{}};
  }
  // Russian roulette, survival by throughput (at most 0.95). It starts after
  // five bounces: in the water, where every scattering halves the
  // throughput, it cost more noise than it saved time from the first bounce,
  // and still from the fourth (the unclamped water frame's noise 0.25
  // against 0.22 without it, in the same time; docs/performance.md, "Under
  // water"). Paths that may go deeper than five still end by it.
  bool survives_roulette(Vec3f& throughput) {
    const float q = std::min(0.95f, max_component(throughput));
    if (!(q > 0) || sampler_.next() >= q) return false;
    throughput = throughput / q;
    return true;
  }
  // The FirstSurface of a camera ray that meets sp (its `hit`).
  FirstSurface first_surface(const Ray& ray, const Hit& hit, const SurfacePoint& sp);
  // FirstSurface::sun at sp.
  float sun_share(const SurfacePoint& sp) const {
    const float cos_sun = sun_ ? dot(sp.ns, sun_->axis) : 0.0f;
    if (!(cos_sun > 0)) return 0;
    float share = cos_sun * (sun_->caustics ? sun_->caustics->at(sp.p) : 1.0f);
    if (medium_) share *= luminance(transmittance(*medium_, length_in_medium(*medium_, sp.p, sun_->axis, kInfinity)));
    return share;
  }
  Vec3f emitter_light(const Vertex& v, float time, bool past_clear);
  // Next-event estimation at a vertex: one sample of each sun and of the
  // environment (unless they are estimated along the camera ray: `on_line`),
  // and of the emissive triangles.
  Received direct_light(const Vertex& v, float time, bool on_line, bool past_clear);

  // The weight, for a ray that left a scattering vertex by its own sampling
  // with density scatter_pdf, of light it finds that light sampling could
  // have found with the density light_pdf() (called only when needed).
  template <class LightPdf>
  float escape_weight(bool after_vertex, float scatter_pdf, LightPdf light_pdf) const {
    if (!after_vertex) return 1;
    switch (settings_.light_sampling) {
      case LightSampling::mis:
        return power_heuristic(scatter_pdf, light_pdf());
      case LightSampling::lights_only:
        return 0;
      case LightSampling::bsdf_only:
        return 1;
    }
    return 1;
  }
  float nee_weight(float light_pdf, float scatter_pdf) const {
    return settings_.light_sampling == LightSampling::mis ? power_heuristic(light_pdf, scatter_pdf) : 1.0f;
  }

  const World& world_;
  const PreparedLights& lights_;
  const RenderSettings& settings_;
  Sampler& sampler_;
  std::uint64_t& rays_;
  const Medium* medium_;
  // Whether next-event estimation samples the environment (EnvironmentLight::
  // sampled_as_light, and always when only lights are sampled).
  const bool sample_environment_;
  // Whether the single scattering of the suns and the sampled environment
  // along camera rays is estimated by line_scattering (then not at the ray's
  // scattering vertex): always, unless only BSDF and phase sampling may find
  // the lights.
  const bool lights_along_rays_;
  // EnvironmentLight::soft: its light after lobes that blur it is smooth
  // across the picture (Received::soft).
  const bool soft_environment_;
  const SunCone* sun_ = nullptr;  // the brightest sun, if any
  const Vec3f* guide_ = nullptr;  // toward it
};

// One point of the emissive triangles (sample_emitter), its light and its
// MIS weight against the BSDF's or the phase function's sampling.
Vec3f PathTracer::emitter_light(const Vertex& v, float time, bool past_clear) {
  const float u = sampler_.next();
  const Vec2f uv = sampler_.next2();
  const EmitterPoint point = sample_emitter(world_, u, uv);
  const Vec3f origin = v.origin_toward(normalize(point.p - v.p()));
  const Vec3f to = point.p - origin;
  const float d2 = dot(to, to), d = std::sqrt(d2);
  if (!(d > 0)) return {};
  const Vec3f wi = to / d;
  const float cos_light = std::abs(dot(point.normal, wi));
  if (!(cos_light > 0)) return {};
  const float pdf = world_.emitters.density(point.triangle) * d2 / cos_light;
  const auto [f, scatter_pdf, sharp] = v.value(wi);
  if (max_component(f) <= 0 || !(pdf > 0)) return {};
  ++rays_;
  if (world_.rays.occluded(origin, wi, 0.0f, d * (1 - 1e-4f), time, past_clear)) return {};
  const Vec3f tr = medium_ ? transmittance(*medium_, length_in_medium(*medium_, origin, wi, d)) : Vec3f{1, 1, 1};
  return f * tr * emission_at(world_, point) * (nee_weight(pdf, scatter_pdf) / pdf);
}

// A clear refracting body (an eye's cornea) is seen through: its distance
// and part are the first surface's, but its albedo, normal and sun's share
// are those of the surface the ray meets refracted straight through it (and
// through up to three more such boundaries), so that the denoiser keeps the
// iris and the pupil behind a cornea. (The paths themselves are scattered
// both ways by the rough boundary, and the reflected ones would leave the
// body's white in a pixel's mean albedo as speckles.)
FirstSurface PathTracer::first_surface(const Ray& ray, const Hit& hit, const SurfacePoint& sp) {
  auto albedo = [](const SurfacePoint& at) { return at.material->base_color * at.in.color; };
  FirstSurface out{true, hit.t, albedo(sp), sp.ns, sp.part, sun_share(sp)};
  if (!(sp.material->refraction_ior > 0)) return out;
  SurfacePoint at = sp;  // copied only here: most first surfaces are not clear
  Ray r = ray;
  float t = hit.t;  // the length of r up to `at`
  for (int k = 0; k < 4 && at.material->refraction_ior > 0; ++k) {
    // About the shading normal (it faces the ray), from outside the body
    // into it or back out.
    const float ior = at.material->refraction_ior;
    Vec3f dir;
    if (!refract(r.dir, at.ns, at.in.from_inside ? ior : 1 / ior, dir)) break;  // total internal reflection
    dir = normalize(dir);
    const float offset = dot(dir, at.ng) > 0 ? ray_offset(at.p) : -ray_offset(at.p);
    r = {at.p + at.ng * offset, dir, r.time, r.cone_width + r.cone_spread * t, r.cone_spread};
    Hit behind;
    ++rays_;
    if (!world_.rays.intersect(r.origin, r.dir, 0.0f, kInfinity, r.time, behind, false)) break;
    t = behind.t;
    at = make_surface_point(world_, r, behind, r.cone_width + r.cone_spread * t);
    out.albedo = albedo(at), out.normal = at.ns, out.sun = sun_share(at);
  }
  return out;
}

PathTracer::Received PathTracer::direct_light(const Vertex& v, float time, bool on_line, bool past_clear) {
  Received out;
  if (settings_.light_sampling == LightSampling::bsdf_only) return out;
  for (const SunCone& sun : on_line ? std::span<const SunCone>() : std::span(lights_.suns)) {
    const Vec3f wi = sample_cone(sun, sampler_.next2());
    const auto [f, scatter_pdf, sharp] = v.value(wi);
    if (max_component(f) <= 0) continue;
    const Vec3f tr = visibility(v.origin_toward(wi), wi, time, past_clear);
    if (max_component(tr) <= 0) continue;
    // Uniform cone sampling: pdf = 1 / solid angle, so L / pdf = the irradiance.
    out.sharp += f * tr * sun_radiance(sun, v.p()) * (sun.solid_angle * nee_weight(1 / sun.solid_angle, scatter_pdf));
  }
  if (!world_.emitters.triangles.empty()) out.sharp += emitter_light(v, time, past_clear);
  const EnvironmentLight& env = lights_.environment;
  if (sample_environment_ && !on_line) {
    float pdf = 0;
    const Vec3f wi = env.sample(sampler_.next2(), pdf);
    if (pdf > 0) {
      const auto [f, scatter_pdf, sharp] = v.value(wi);
      if (max_component(f) > 0) {
        const Vec3f tr = visibility(v.origin_toward(wi), wi, time, past_clear);
        if (max_component(tr) > 0) {
          const Vec3f l = tr * env.radiance(wi) * (nee_weight(pdf, scatter_pdf) / pdf);
          const Vec3f soft = soft_environment_ ? (f - sharp) * l : Vec3f{};
          out.sharp += f * l - soft, out.soft += soft;
        }
      }
    }
  }
  return out;
}

// Single scattering along a camera ray through the water is most of what it
// glows with, and the sun's draws the shafts: the caustic pattern and the
// fish's shadow vary along the ray, so one point per ray leaves every pixel
// grainy. The sunlight scattered at distance t is
//   sigma_s T(t) phase E_sun caustics(p) V(p) T_sun(p),
// where T is the water's transmittance back to the camera and T_sun its
// transmittance up the sun's ray to the surface: both are exponentials in t
// (the depth of p is linear in t), so their product is one, of rate
// sigma_t (1 - dir.y / sun.y) per channel, and that is sampled exactly for
// the brightest sun, leaving only the caustics and the shadow to vary. Each
// channel's density gets kLineStrata points (stratified, when more than one), and the points of all
// three are weighted by the balance heuristic (multi-sample MIS over the
// channels, as spectral MIS does), so a red-absorbing water adds no noise to
// the blue.
ChannelMixture PathTracer::line_points(const Ray& ray, float t0, float t1) const {
  const Medium& m = *medium_;
  const bool below_surface = guide_ && std::isfinite(m.region.hi.y) && guide_->y > 1e-3f;
  const float slant = below_surface ? 1 - ray.dir.y / guide_->y : 1;
  return ChannelMixture(t0, t1, extinction(m) * slant);
}

// Each point traces one shadow ray toward a point of each sun's disc, and one
// toward a direction drawn from the environment. The environment's light
// there may also be found by the segment's own scattering point, drawn with
// the density `own`, when its direction, drawn from its phase function,
// escapes: the two are weighted by the balance heuristic over the pair
// (distance, direction), the line counting kLineStrata points per channel.
// So the sky seen through Snell's window, the other half of the water's
// glow, gets the line's several points too, and no shadow ray at the
// scattering point itself.
PathTracer::Received PathTracer::line_scattering(const Ray& ray, float t0, float t1, const ChannelMixture& line,
                                                 const ChannelMixture& own) {
  const Medium& m = *medium_;
  const EnvironmentLight& env = lights_.environment;
  const bool weigh_against_own = settings_.light_sampling == LightSampling::mis;
  Received sum;
  Vec3f& environment = soft_environment_ ? sum.soft : sum.sharp;  // the phase function blurs it
  if (max_component(m.scattering) <= 0) return sum;
  for (int k = 0; k < line.count(); ++k) {
    const float xi = sampler_.next();
    for (int j = 0; j < kLineStrata; ++j) {
      const float t = std::min(line.part(k).sample((float(j) + xi) / kLineStrata), t1);
      const float density = line_density(line, t);
      if (!(density > 0)) continue;
      const Vec3f p = ray.origin + ray.dir * t;
      const Vec3f scattered = m.scattering * transmittance(m, t - t0);
      for (const SunCone& sun : lights_.suns) {
        const Vec3f wi = sample_cone(sun, sampler_.next2());
        const Vec3f tr = visibility(p, wi, ray.time, true);
        if (max_component(tr) <= 0) continue;
        const float phase = hg_phase(m.anisotropy, dot(ray.dir, wi));
        sum.sharp += scattered * tr * sun_radiance(sun, p) * (phase * sun.solid_angle / density);
      }
      if (!sample_environment_) continue;
      float env_pdf = 0;
      const Vec3f wi = env.sample(sampler_.next2(), env_pdf);
      if (!(env_pdf > 0)) continue;
      const auto [phase, own_pdf, sharp] = Vertex::in_water(p, ray.dir, guide_, m.anisotropy).value(wi);
      if (max_component(phase) <= 0) continue;
      const Vec3f tr = visibility(p, wi, ray.time, true);
      if (max_component(tr) <= 0) continue;
      const float others = weigh_against_own ? own.pdf(t) * own_pdf : 0.0f;
      environment += scattered * phase * tr * env.radiance(wi) / (density * env_pdf + others);
    }
  }
  return sum;
}

void PathTracer::next_event(Path& path, const Vertex& v, Light& light, bool on_line) {
  path.past_clear = path.past_clear || !v.clear();
  light.add(direct_light(v, path.ray.time, on_line, path.past_clear), path.throughput, path.depth + 1);
  path.lights_on_line = on_line;
}

bool PathTracer::go_on(Path& path, const Vertex& v) {
  const auto [wi, weight, scatter_pdf, sharp] = v.sample(sampler_);
  path.scatter_pdf = scatter_pdf;
  if (!(path.scatter_pdf > 0)) return false;
  auto share = [](float part, float all) { return all > 0 ? std::clamp(part / all, 0.0f, 1.0f) : 0.0f; };
  path.soft_share = soft_environment_ ? Vec3f{share(weight.x - sharp.x, weight.x), share(weight.y - sharp.y, weight.y),
                                              share(weight.z - sharp.z, weight.z)}
                                      : Vec3f{};
  path.throughput *= weight;
  // The cone goes on from its footprint here, spread wider by the scattering
  // (kBounceConeSpread: after a bounce, textures are seen blurred).
  const float width = path.ray.cone_width + path.ray.cone_spread * distance(path.ray.origin, v.p());
  path.ray = {v.origin_toward(wi), wi, path.ray.time, width, path.ray.cone_spread + kBounceConeSpread};
  path.after_vertex = true;
  return ++path.depth <= kRouletteFromDepth || survives_roulette(path.throughput);
}

const Hit* PathTracer::closest_hit(const Path& path, const KnownHit*& known, Hit& traced) {
  if (known) {
    const Hit* hit = known->hit;
    known = nullptr;
    return hit;
  }
  ++rays_;
  const Ray& ray = path.ray;
  return world_.rays.intersect(ray.origin, ray.dir, 0.0f, kInfinity, ray.time, traced, path.past_clear) ? &traced
                                                                                                        : nullptr;
}

PathTracer::Segment PathTracer::through_water(Path& path, float t0, float t1, bool& split, Light& light) {
  const Vec3f through = transmittance(*medium_, t1 - t0);
  if (split) {
    split = false;
    split_segment(path, t0, t1, through, light);
    return {.dark = max_component(path.throughput) <= 0};
  }
  if (path.depth < settings_.max_depth) return later_segment(path, t0, t1, through, light);
  path.throughput *= through;  // the last vertex: no scattering point
  return {};
}

// The camera's own segment is split, so that what lies beyond the water and
// the water's glow are both estimated by every path (instead of one or the
// other): the light from beyond, attenuated exactly; the suns' and the
// environment's single scattering along the segment, from several points
// (line_scattering); and one scattering point drawn from the extinction
// truncated to the segment, which samples the other lights and whose path
// goes on by itself.
void PathTracer::split_segment(Path& path, float t0, float t1, Vec3f through, Light& light) {
  const Ray& ray = path.ray;
  if (path.depth < settings_.max_depth) {
    const ChannelMixture own(t0, t1, extinction(*medium_));
    const ChannelMixture line = line_points(ray, t0, t1);
    if (lights_along_rays_) light.add(line_scattering(ray, t0, t1, line, own), path.throughput, path.depth + 1);
    if (const auto [t, pdf, weight] = scattering_point(own, t0, t1); pdf > 0) {
      Path branch = path;
      branch.throughput *= weight;
      branch.line_density = lights_along_rays_ ? line_density(line, t) / pdf : 0.0f;
      if (scatter(branch, Vertex::in_water(ray.origin + ray.dir * t, ray.dir, guide_, medium_->anisotropy), light,
                  lights_along_rays_)) {
        const Light more = walk(branch, nullptr, false);
        light.direct += more.direct, light.soft += more.soft, light.indirect += more.indirect;
      }
    }
  }
  path.throughput *= through;
}

// Every later segment through the water has both its vertices' light
// estimated, and the path goes on from one of them. A scattering point,
// drawn from the extinction truncated to the segment, gets its next-event
// estimate, and what the segment meets (or the light it escapes to),
// attenuated exactly, gets its own. The path then goes on from the
// scattering point with free flight's chance to scatter, 1 - mean
// transmittance, and from the segment's end otherwise, each weighted by one
// over its chance. Free flight took one vertex or the other: the light of a
// bright floor beyond the water was found or not, by chance. With both
// vertices lit (and kGuidedMedium), the water frame's variance falls 2.2
// times, the second order's 2.5 times, for 1.5 times the time a sample
// (docs/performance.md, "Both vertices of every later segment").
PathTracer::Segment PathTracer::later_segment(Path& path, float t0, float t1, Vec3f through, Light& light) {
  const Ray& ray = path.ray;
  Segment out;
  const ChannelMixture own(t0, t1, extinction(*medium_));
  const bool scatters = own.count() > 0 && max_component(medium_->scattering) > 0;
  const float to_point = scatters ? 1 - mean(through) : 0.0f;
  const bool from_point = sampler_.next() < to_point;
  if (const auto [t, pdf, weight] = scatters ? scattering_point(own, t0, t1) : ScatteringPoint{}; pdf > 0) {
    Path branch = path;
    branch.throughput *= weight;
    const Vertex v = Vertex::in_water(ray.origin + ray.dir * t, ray.dir, guide_, medium_->anisotropy);
    next_event(branch, v, light);
    if (from_point) {
      branch.throughput = branch.throughput / to_point;
      if (go_on(branch, v)) out.point_path = branch;
    }
  }
  path.throughput *= through;
  out.end_goes_on = from_point ? 0.0f : 1 / (1 - to_point);
  return out;
}

bool PathTracer::segment_end(Path& path, const Hit* hit, const SurfacePoint& sp, float end_goes_on, Light& light) {
  if (!hit) {
    light.add(escaped(path), path.throughput, path.depth);
    return false;
  }
  // An emitter met by the path: weighted against the chance that next-event
  // estimation would have found it.
  if (max_component(sp.emission) > 0)
    light.add(
        path.throughput * sp.emission *
            escape_weight(path.after_vertex, path.scatter_pdf, [&] { return emitter_pdf(world_, *hit, path.ray.dir); }),
        path.depth);
  if (path.depth >= settings_.max_depth) return false;
  const bool wet = medium_ && guide_ && medium_->region.contains(sp.p);
  const Vertex v =
      wet ? Vertex::on_surface(sp, path.ray.dir, guide_, medium_->anisotropy) : Vertex::on_surface(sp, path.ray.dir);
  if (end_goes_on > 0) {
    next_event(path, v, light);
    path.throughput *= end_goes_on;
    return go_on(path, v);
  }
  Path end = path;  // the path goes on from the segment's scattering point instead
  next_event(end, v, light);
  return false;
}

// A path, segment by segment: trace it, light and cross the water on it,
// light its end and choose the next segment (from the end, or from a
// scattering point in the water), until it escapes, is absorbed or ends.
PathTracer::Light PathTracer::walk(Path path, FirstSurface* first, bool split, const KnownHit* known) {
  Light light;
  for (;;) {
    // The hit and the surface are used where they are, not copied: a copy
    // of a just-written struct stalls on store forwarding.
    Hit traced;
    const Hit* hit = closest_hit(path, known, traced);
    const Ray& ray = path.ray;
    const SurfacePoint sp =
        hit ? make_surface_point(world_, ray, *hit, ray.cone_width + ray.cone_spread * hit->t) : SurfacePoint{};
    if (first && hit) *first = first_surface(ray, *hit, sp);
    first = nullptr;

    Segment segment;
    float t0, t1;
    if (medium_ && clip_to_box(medium_->region, ray.origin, ray.dir, 0, hit ? hit->t : kInfinity, t0, t1) && t1 > t0)
      segment = through_water(path, t0, t1, split, light);
    if (segment.dark) break;
    const bool goes_on = segment_end(path, hit, sp, segment.end_goes_on, light);
    if (segment.point_path) {
      path = *segment.point_path;
      continue;
    }
    if (!goes_on) break;
  }
  return light;
}

}  // namespace

Vec3f trace_path(const World& world, const PreparedLights& lights, const Ray& ray, const RenderSettings& settings,
                 Sampler& sampler, std::uint64_t& rays, FirstSurface* first, const KnownHit* known, Vec3f* smooth) {
  return PathTracer(world, lights, settings, sampler, rays).trace(ray, first, known, smooth);
}

}  // namespace finray::render
