#include "renderer/bsdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

namespace finray::render {
namespace {

struct Estimate {
  double pdf_integral = 0;  // ∫ pdf dω, should be 1
  Vec3f albedo;             // ∫ f cos dω by uniform sampling
  Vec3f sampled_albedo;     // mean of sample_bsdf weights: the same integral, importance sampled
};

Estimate estimate(const Material& m, Vec3f wo, int n) {
  const SurfaceParams s = make_surface(m);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0, 1);
  Estimate e;
  for (int i = 0; i < n; ++i) {
    // Uniform hemisphere: pdf 1/(2π).
    const float z = u(rng), r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u(rng);
    const Vec3f wi{r * std::cos(phi), r * std::sin(phi), z};
    e.pdf_integral += double(pdf_bsdf(s, wo, wi)) * 2 * kPi / n;
    e.albedo += eval_bsdf(s, wo, wi) * (wi.z * 2 * kPi / float(n));
    const float lobe = u(rng);
    const float a = u(rng);
    const BsdfSample bs = sample_bsdf(s, wo, lobe, {a, u(rng)});
    if (bs.pdf > 0) e.sampled_albedo += bs.weight / float(n);
  }
  return e;
}

TEST(Bsdf, PdfIntegratesToOneAndSamplingMatchesEvaluation) {
  for (float roughness : {0.3f, 0.6f, 1.0f})
    for (float metallic : {0.0f, 1.0f})
      for (float cos_o : {0.9f, 0.5f}) {
        Material m{.base_color = {0.7f, 0.5f, 0.3f}, .metallic = metallic, .roughness = roughness};
        const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
        const Estimate e = estimate(m, wo, 400000);
        // Half-vectors drawn from D(h) cos θh that reflect below the horizon are
        // lost, so the pdf integrates to under 1 over the upper hemisphere: far
        // under for rough metals at grazing wo, barely for the diffuse-dominated.
        EXPECT_LE(e.pdf_integral, 1.01) << roughness << " " << metallic;
        EXPECT_GT(e.pdf_integral, metallic > 0 ? 0.45 : 0.85) << roughness << " " << metallic;
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(e.sampled_albedo[c], e.albedo[c], 0.01 + 0.02 * e.albedo[c]) << roughness << " " << metallic;
          EXPECT_LE(e.albedo[c], 1.0f);  // no energy gain
        }
      }
}

TEST(Bsdf, ZeroSpecularIsLambertian) {
  const Material m{.base_color = {0.4f, 0.4f, 0.4f}, .specular = 0};
  const SurfaceParams s = make_surface(m);
  for (float a : {0.1f, 0.5f, 0.99f}) {
    const Vec3f wo{std::sqrt(1 - a * a), 0, a}, wi{0, std::sqrt(1 - a * a * 0.25f), a * 0.5f};
    EXPECT_NEAR(eval_bsdf(s, wo, wi).x, 0.4f / kPi, 1e-6f);
    EXPECT_NEAR(eval_bsdf(s, wo, wi).x, eval_bsdf(s, wi, wo).x, 1e-7f);  // reciprocal
  }
  const BsdfSample bs = sample_bsdf(s, {0, 0, 1}, 0.05f, {0.3f, 0.6f});
  EXPECT_NEAR(bs.weight.x, 0.4f, 1e-5f);  // cosine sampling of Lambert: weight = albedo
}

TEST(Bsdf, VertexColourMultipliesBase) {
  const Material m{.base_color = {0.5f, 0.5f, 0.5f}, .specular = 0};
  const SurfaceParams s = make_surface(m, {.color = {1, 0.5f, 0}});
  EXPECT_FLOAT_EQ(s.diffuse.x, 0.5f);
  EXPECT_FLOAT_EQ(s.diffuse.y, 0.25f);
  EXPECT_FLOAT_EQ(s.diffuse.z, 0.0f);
}

// Directional albedo ∫ f |cos| dω over the whole sphere (reflection and
// transmission), by the sampler's own weights: an exact expectation whose
// Monte Carlo error is small for every roughness, however sharp the lobe.
Vec3f sampled_albedo(const Material& m, Vec3f wo, int n) {
  const SurfaceParams s = make_surface(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  Vec3f sum;
  for (int i = 0; i < n; ++i) {
    const float lobe = u(rng), a = u(rng);
    const BsdfSample bs = sample_bsdf(s, wo, lobe, {a, u(rng)});
    if (bs.pdf > 0) sum += bs.weight;
  }
  return sum / float(n);
}

// Single-scattering GGX with height-correlated Smith masking loses energy at
// high roughness but never gains it: a white metal reflects at most 1 at any
// roughness and angle, and so does a white dielectric under a full coat, its
// transmitted and reflected light together.
TEST(Bsdf, GgxReflectanceNeverExceedsOne) {
  for (float roughness : {0.0f, 0.05f, 0.1f, 0.2f, 0.4f, 0.7f, 1.0f})
    for (float cos_o : {1.0f, 0.7f, 0.4f, 0.15f, 0.03f}) {
      const Vec3f wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
      const Material metal{.base_color = {1, 1, 1}, .metallic = 1, .roughness = roughness};
      const Material coated{.base_color = {1, 1, 1},
                            .roughness = roughness,
                            .specular = 1,
                            .transmission = 0.5f,
                            .coat = 1,
                            .coat_roughness = roughness};
      for (const Material& m : {metal, coated}) {
        const Vec3f a = sampled_albedo(m, wo, 60000);
        EXPECT_LE(max_component(a), 1.005f) << "roughness " << roughness << ", cos " << cos_o;
        EXPECT_GT(a.x, 0.05f) << "roughness " << roughness << ", cos " << cos_o;  // and it reflects something
      }
    }
  // A smooth white metal seen head-on reflects everything.
  EXPECT_NEAR(sampled_albedo({.base_color = {1, 1, 1}, .metallic = 1, .roughness = 0}, {0, 0, 1}, 20000).x, 1.0f,
              0.01f);
}

// The sharp part of a BSDF (BsdfValue::sharp, for the denoiser's split) is
// its lobes of GGX alpha under kSharpAlpha: a polished coat's reflection and
// a smooth dielectric's, never the diffuse base or a rough lobe. Evaluated
// and sampled alike, it is at most the whole.
TEST(Bsdf, TheSharpPartIsTheNearMirrorLobes) {
  const Vec3f wo{0.6f, 0, 0.8f}, mirror{-0.6f, 0, 0.8f}, aside{0.3f, 0.5f, std::sqrt(1 - 0.34f)};
  auto coated = [](float coat_roughness) {
    return Material{.base_color = {0.5f, 0.5f, 0.5f}, .roughness = 0.6f, .coat = 1, .coat_roughness = coat_roughness};
  };
  auto value = [&](const Material& m, Vec3f wi) { return evaluate_bsdf(bsdf_at(make_surface(m), wo), wi); };
  // Polished: toward the mirror direction nearly all of it is the coat's;
  // aside, only the base (and the rough specular) is left, none of it sharp.
  const BsdfValue polished = value(coated(0.05f), mirror), polished_aside = value(coated(0.05f), aside);
  EXPECT_GT(polished.sharp.x, 0.9f * polished.f.x);
  EXPECT_LE(polished.sharp.x, polished.f.x);
  EXPECT_LT(polished_aside.sharp.x, 1e-3f * polished_aside.f.x);
  // A rough coat (alpha 0.25), a rough specular layer (alpha 0.25) and the base: none sharp.
  EXPECT_EQ(value(coated(0.5f), mirror).sharp, Vec3f{});
  EXPECT_EQ(value(Material{.roughness = 0.5f}, mirror).sharp, Vec3f{});
  // A smooth dielectric is all sharp; a frosted one none.
  const BsdfValue glass = value(Material{.roughness = 0.05f, .refraction_ior = 1.5f}, mirror);
  EXPECT_GT(glass.f.x, 0);
  EXPECT_EQ(glass.sharp, glass.f);
  EXPECT_EQ(value(Material{.roughness = 0.6f, .refraction_ior = 1.5f}, mirror).sharp, Vec3f{});
  // Sampled, the sharp part's mean is the coat's share of the albedo.
  const BsdfAt b = bsdf_at(make_surface(coated(0.05f)), wo);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  Vec3f all, sharp;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const float lobe = u(rng), a = u(rng);
    const BsdfSample bs = sample_bsdf(b, lobe, {a, u(rng)});
    if (!(bs.pdf > 0)) continue;
    EXPECT_LE(bs.sharp.x, bs.weight.x * (1 + 1e-5f));
    all += bs.weight / float(n), sharp += bs.sharp / float(n);
  }
  // The coat's reflectance seen at cos 0.8: its Fresnel, about 0.04 to 0.05.
  EXPECT_GT(sharp.x, 0.03f);
  EXPECT_LT(sharp.x, 0.07f);
  EXPECT_GT(all.x, 0.3f);
}

// A thin sheet with diffuse transmission sends the share `transmission` of
// the light to the far side, cosine-distributed, in its transmission colour
// (white here), and reflects the rest in its base colour.
TEST(Bsdf, ThinSheetTransmitsItsShare) {
  const Material m{.base_color = {0.8f, 0.8f, 0.8f}, .specular = 0, .transmission = 0.25f};
  const SurfaceParams s = make_surface(m);
  const Vec3f wo{0.6f, 0, 0.8f};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  double reflected = 0, transmitted = 0, pdf_integral = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    // Uniform sphere: pdf 1/(4π).
    const float z = 2 * u(rng) - 1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u(rng);
    const Vec3f wi{r * std::cos(phi), r * std::sin(phi), z};
    const double w = 4 * kPi / n;
    (z > 0 ? reflected : transmitted) += eval_bsdf(s, wo, wi).x * std::abs(z) * w;
    pdf_integral += pdf_bsdf(s, wo, wi) * w;
  }
  EXPECT_NEAR(reflected, 0.8 * 0.75, 0.01);
  EXPECT_NEAR(transmitted, 0.25, 0.01);
  EXPECT_NEAR(pdf_integral, 1.0, 0.01);
  EXPECT_NEAR(sampled_albedo(m, wo, 100000).x, 0.85f, 0.01f);
}

// ---- The thin film, the fins' coloured transmission and the dielectric ----

Vec3f direction(float cos_theta, float phi) {
  const float s = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
  return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}
Vec3f flip(Vec3f v) { return {v.x, v.y, -v.z}; }

// The materials every property below holds for: a silvered skin (a film over
// a bright specular layer under a coat), a coloured translucent fin, and a
// cornea seen from outside and from inside.
struct Case {
  const char* name;
  Material material;
  SurfaceInputs in;
};
std::vector<Case> cases() {
  const Material silver{.base_color = {0.9f, 0.92f, 0.95f},
                        .metallic = 0.8f,
                        .roughness = 0.35f,
                        .iridescence = 1,
                        .iridescence_ior = 1.83f,
                        .iridescence_thickness_min = 150,
                        .iridescence_thickness_max = 450,
                        .coat = 0.5f,
                        .coat_roughness = 0.2f};
  const Material fin{.base_color = {0.8f, 0.7f, 0.5f},
                     .roughness = 0.5f,
                     .specular = 0.4f,
                     .transmission = 0.6f,
                     .transmission_color = {1.0f, 0.8f, 0.6f}};
  const Material cornea{.base_color = {1, 1, 1}, .roughness = 0.3f, .refraction_ior = 1.37f};
  return {{"silver", silver, {.film = 0.6f}},
          {"fin", fin, {}},
          {"cornea outside", cornea, {}},
          {"cornea inside", cornea, {.from_inside = true}}};
}

// Light arriving from wi and leaving toward wo is, reversed, light arriving
// from wo and leaving toward wi. Reflection is symmetric; a thin sheet's
// transmission too (both faces alike); a refraction is symmetric after the
// radiance's compression by eta^2 (Veach 1997, §5.2).
TEST(BsdfProperties, Reciprocity) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1);
  for (const Case& c : cases()) {
    const SurfaceParams s = make_surface(c.material, c.in);
    SurfaceInputs reversed_in = c.in;
    reversed_in.from_inside = !c.in.from_inside;
    const SurfaceParams reversed = make_surface(c.material, reversed_in);
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vec3f wo = direction(0.05f + 0.95f * u(rng), 2 * kPi * u(rng));
      const Vec3f wi = direction(2 * u(rng) - 1, 2 * kPi * u(rng));
      const Vec3f f = eval_bsdf(s, wo, wi);
      Vec3f back;
      if (wi.z > 0) {
        back = eval_bsdf(s, wi, wo);
      } else {
        back = eval_bsdf(s.eta > 0 ? reversed : s, flip(wi), flip(wo));
        if (s.eta > 0) back = back / (s.eta * s.eta);
      }
      if (max_component(f) < 1e-6f && max_component(back) < 1e-6f) continue;
      ++checked;
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(f[k], back[k], 2e-3f * std::max(f[k], 1.0f)) << c.name << " wo.z " << wo.z << " wi.z " << wi.z;
    }
    EXPECT_GT(checked, 800) << c.name;
  }
}

// A white furnace: with nothing absorbed, a sheet sends on at most all the
// light it receives, and a clear dielectric all of it but what its
// microfacets' single scattering loses; and no material gains energy. A
// refraction's weight carries radiance, compressed by eta^2 into a denser
// medium: the flux is that weight times eta^2.
TEST(BsdfProperties, WhiteFurnaceAndNoEnergyGain) {
  for (const Case& c : cases())
    for (float cos_o : {1.0f, 0.7f, 0.3f, 0.08f}) {
      const Vec3f wo = direction(cos_o, 0.4f);
      const SurfaceParams s = make_surface(c.material, c.in);
      std::mt19937 rng(5);
      std::uniform_real_distribution<float> u(0, 1);
      Vec3f sum;
      const int n = 200000;
      for (int i = 0; i < n; ++i) {
        const float lobe = u(rng), a = u(rng);
        const BsdfSample bs = sample_bsdf(s, wo, lobe, {a, u(rng)});
        if (bs.pdf > 0) sum += bs.weight * (s.eta > 0 && bs.wi.z < 0 ? s.eta * s.eta : 1.0f);
      }
      const Vec3f albedo = sum / float(n);
      EXPECT_LE(max_component(albedo), 1.01f) << c.name << " cos " << cos_o;
      if (s.eta > 0 && !(c.in.from_inside && cos_o < 0.7f)) {  // from inside past the critical angle: all reflected
        EXPECT_GT(albedo.x, cos_o > 0.2f ? 0.95f : 0.85f) << c.name << " cos " << cos_o;
      }
    }
  // A white sheet without specular passes or reflects everything.
  const Material white_sheet{.base_color = {1, 1, 1}, .specular = 0, .transmission = 0.5f};
  EXPECT_NEAR(sampled_albedo(white_sheet, direction(0.6f, 0), 100000).x, 1.0f, 0.01f);
}

// The upper tail of the chi-square distribution with k degrees of freedom
// at x (Wilson & Hilferty 1931's normal approximation, good for k above ~10).
double chi_square_tail(double x, double k) {
  const double z = (std::cbrt(x / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k));
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

// Sampling against evaluation: directions drawn by sample_bsdf, binned over
// the sphere in (θ, φ), against the counts pdf_bsdf predicts there by
// quadrature (fine enough for the cornea's narrow refracted lobe); bins expecting under 5 are pooled (Pearson's chi-square, as
// Mitsuba's and pbrt's BSDF tests do it). Each sample's weight must also be
// f |cos| / pdf.
TEST(BsdfProperties, SamplingMatchesItsDensityByChiSquare) {
  constexpr int kTheta = 48, kPhi = 48, kSub = 8;
  const int n = 400000;
  const auto all = cases();
  for (const Case& c : all)
    for (float cos_o : {0.9f, 0.45f}) {
      const Vec3f wo = direction(cos_o, 0.0f);
      const SurfaceParams s = make_surface(c.material, c.in);
      const BsdfAt b = bsdf_at(s, wo);
      std::vector<double> observed(kTheta * kPhi, 0), expected(kTheta * kPhi, 0);
      std::mt19937 rng(17);
      std::uniform_real_distribution<float> u(0, 1);
      int drawn = 0;
      for (int i = 0; i < n; ++i) {
        const float lobe = u(rng), a = u(rng);
        const BsdfSample bs = sample_bsdf(b, lobe, {a, u(rng)});
        if (!(bs.pdf > 0)) continue;
        ++drawn;
        const Vec3f f = eval_bsdf(b, bs.wi);
        ASSERT_NEAR(bs.weight.x, f.x * std::abs(bs.wi.z) / bs.pdf, 1e-3f * std::max(1.0f, bs.weight.x)) << c.name;
        const int ti = std::min(kTheta - 1, int(std::acos(std::clamp(bs.wi.z, -1.0f, 1.0f)) / kPi * kTheta));
        float phi = std::atan2(bs.wi.y, bs.wi.x);
        if (phi < 0) phi += 2 * kPi;
        observed[std::size_t(ti * kPhi + std::min(kPhi - 1, int(phi / (2 * kPi) * kPhi)))] += 1;
      }
      // The pdf's integral over each bin, by a kSub x kSub midpoint rule in (θ, φ).
      double total = 0;
      for (int ti = 0; ti < kTheta; ++ti)
        for (int pi = 0; pi < kPhi; ++pi) {
          double sum = 0;
          for (int a = 0; a < kSub; ++a)
            for (int bb = 0; bb < kSub; ++bb) {
              const float theta = kPi * (float(ti) + (float(a) + 0.5f) / kSub) / kTheta;
              const float phi = 2 * kPi * (float(pi) + (float(bb) + 0.5f) / kSub) / kPhi;
              sum += pdf_bsdf(b, direction(std::cos(theta), phi)) * std::sin(theta);
            }
          const double mass = sum / (kSub * kSub) * (kPi / kTheta) * (2 * kPi / kPhi);
          expected[std::size_t(ti * kPhi + pi)] = mass * n;
          total += mass;
        }
      // The density's integral is the share of draws that give a direction.
      EXPECT_NEAR(total, double(drawn) / n, 0.02) << c.name << " cos " << cos_o;
      double chi2 = 0, pooled_observed = 0, pooled_expected = 0;
      int dof = -1;
      for (std::size_t k = 0; k < observed.size(); ++k) {
        if (expected[k] < 5) {
          pooled_observed += observed[k], pooled_expected += expected[k];
          continue;
        }
        chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
        ++dof;
      }
      if (pooled_expected >= 5) {
        chi2 += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
        ++dof;
      }
      ASSERT_GT(dof, 10) << c.name;
      // α = 0.01 over all the cases (Šidák).
      const double alpha = 1 - std::pow(1 - 0.01, 1.0 / double(2 * all.size()));
      EXPECT_GT(chi_square_tail(chi2, dof), alpha)
          << c.name << " cos " << cos_o << ": chi2 " << chi2 << ", dof " << dof;
    }
}

// The fins' diffuse transmission has its own colour, whatever the base's.
TEST(BsdfProperties, TransmissionHasItsColour) {
  const Material m{
      .base_color = {0.8f, 0.8f, 0.8f}, .specular = 0, .transmission = 0.5f, .transmission_color = {1.0f, 0.5f, 0.25f}};
  const SurfaceParams s = make_surface(m);
  const Vec3f f = eval_bsdf(s, {0, 0, 1}, {0, 0, -1});
  EXPECT_NEAR(f.x * kPi, 0.5f, 1e-5f);
  EXPECT_NEAR(f.y * kPi, 0.25f, 1e-5f);
  EXPECT_NEAR(f.z * kPi, 0.125f, 1e-5f);
}

// The CIE 1931 colour matching functions, by Wyman, Sloan & Shirley's
// multi-lobe Gaussian fit (2013, JCGT 2(2)).
Vec3f cie_xyz(double nm) {
  auto g = [nm](double mu, double s1, double s2) {
    const double t = (nm - mu) / (nm < mu ? s1 : s2);
    return std::exp(-0.5 * t * t);
  };
  return {float(1.056 * g(599.8, 37.9, 31.0) + 0.362 * g(442.0, 16.0, 26.7) - 0.065 * g(501.1, 20.4, 26.2)),
          float(0.821 * g(568.8, 46.9, 40.5) + 0.286 * g(530.9, 16.3, 31.1)),
          float(1.217 * g(437.0, 11.8, 36.0) + 0.681 * g(459.0, 26.0, 13.8))};
}

// Belcour & Barla's Fourier-space integration against the brute-force one:
// the Airy reflectance of the film, wavelength by wavelength from 360 to
// 830 nm, weighted by the colour matching functions and turned into linear
// sRGB, with the same interfaces (Fresnel's reflectance into the film,
// Schlick's into the base, and the same phase shifts). The model keeps the Airy function's mean over phase colourless
// (white, where equal energy through the colour matching functions would
// turn it pink), so the reference integrates the difference from that mean
// and adds the mean back. A film of no thickness is its base alone.
TEST(ThinFilm, AgreesWithSpectralIntegrationOfTheAiryReflectance) {
  for (const float film_ior : {1.33f, 1.83f})
    for (const Vec3f f0 : {Vec3f{0.04f, 0.04f, 0.04f}, Vec3f{0.9f, 0.9f, 0.9f}})
      for (const float thickness : {120.0f, 250.0f, 400.0f, 700.0f})
        for (const float cos1 : {1.0f, 0.6f, 0.2f}) {
          auto schlick = [](float r0, float c) { return r0 + (1 - r0) * std::pow(1 - c, 5.0f); };
          const float sin2 = (1 - cos1 * cos1) / (film_ior * film_ior), cos2 = std::sqrt(1 - sin2);
          const float r12 = fresnel_dielectric(cos1, film_ior);
          const float s = std::sqrt(f0.x), eta3 = (1 + s) / (1 - s);
          const float r23 = schlick(std::pow((eta3 - film_ior) / (eta3 + film_ior), 2.0f), cos2);
          const double phi12 = 0, phi21 = kPi, phi23 = eta3 < film_ior ? kPi : 0;
          std::complex<double> a12 = std::polar(std::sqrt(double(r12)), phi12),
                               a21 = std::polar(std::sqrt(double(r12)), phi21),
                               a23 = std::polar(std::sqrt(double(r23)), phi23);
          const double r123 = double(r12) * r23, t121 = 1.0 - r12;
          const double mean = r12 + t121 * t121 * r23 / (1 - r123);
          double xyz[3] = {0, 0, 0}, y_sum = 0;
          for (double nm = 360; nm <= 830; nm += 0.5) {
            const double delta = 2 * 3.14159265358979 * 2 * film_ior * thickness * cos2 / nm;
            const std::complex<double> e = std::polar(1.0, delta);
            const std::complex<double> r = a12 + t121 * a23 * e / (1.0 - a21 * a23 * e);
            const Vec3f cmf = cie_xyz(nm);
            for (int k = 0; k < 3; ++k) xyz[k] += (std::norm(r) - mean) * cmf[k];
            y_sum += cmf.y;
          }
          for (double& v : xyz) v /= y_sum;
          const Vec3f want = Vec3f{float(3.2404542 * xyz[0] - 1.5371385 * xyz[1] - 0.4985314 * xyz[2]),
                                   float(-0.9692660 * xyz[0] + 1.8760108 * xyz[1] + 0.0415560 * xyz[2]),
                                   float(0.0556434 * xyz[0] - 0.2040259 * xyz[1] + 1.0572252 * xyz[2])} +
                             Vec3f{float(mean), float(mean), float(mean)};
          const Vec3f got = thin_film_reflectance(film_ior, thickness, f0, cos1);
          for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(got[k], std::clamp(want[k], 0.0f, 1.0f), 0.03f)
                << "ior " << film_ior << " f0 " << f0.x << " d " << thickness << " cos " << cos1 << " channel " << k;
        }
  // No film: the base's own Schlick reflectance.
  for (const float cos1 : {1.0f, 0.5f, 0.1f}) {
    const float want = 0.5f + 0.5f * std::pow(1 - cos1, 5.0f);
    EXPECT_NEAR(thin_film_reflectance(1.83f, 0, {0.5f, 0.5f, 0.5f}, cos1).y, want, 0.01f);
  }
}

// A silvered skin is nearly colourless head-on and coloured at grazing
// angles, where the film's path difference shortens.
TEST(ThinFilm, ColourVariesWithAngleAndThickness) {
  auto chroma = [](Vec3f c) { return max_component(c) - std::min(c.x, std::min(c.y, c.z)); };
  const Vec3f f0{0.04f, 0.04f, 0.04f};
  const Vec3f a = thin_film_reflectance(1.83f, 300, f0, 1.0f), b = thin_film_reflectance(1.83f, 300, f0, 0.3f);
  EXPECT_GT(chroma(a), 0.02f);
  EXPECT_GT(std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z), 0.02f);
  const Vec3f thin = thin_film_reflectance(1.83f, 200, f0, 1.0f);
  EXPECT_GT(std::abs(a.x - thin.x) + std::abs(a.z - thin.z), 0.02f);
}

}  // namespace
}  // namespace finray::render
