#include "renderer/bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace finray::render {
namespace {

struct Estimate {
  double pdf_integral = 0;  // ∫ pdf dω, should be 1
  Vec3f albedo;             // ∫ f cos dω by uniform sampling
  Vec3f sampled_albedo;     // mean of sample_bsdf weights: the same integral, importance sampled
};

Estimate estimate(const Material& m, Vec3f wo, int n) {
  const SurfaceParams s = make_surface(m, {1, 1, 1});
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
  const SurfaceParams s = make_surface(m, {1, 1, 1});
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
  const SurfaceParams s = make_surface(m, {1, 0.5f, 0});
  EXPECT_FLOAT_EQ(s.diffuse.x, 0.5f);
  EXPECT_FLOAT_EQ(s.diffuse.y, 0.25f);
  EXPECT_FLOAT_EQ(s.diffuse.z, 0.0f);
}

// Directional albedo ∫ f |cos| dω over the whole sphere (reflection and
// transmission), by the sampler's own weights: an exact expectation whose
// Monte Carlo error is small for every roughness, however sharp the lobe.
Vec3f sampled_albedo(const Material& m, Vec3f wo, int n) {
  const SurfaceParams s = make_surface(m, {1, 1, 1});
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

// A thin sheet with diffuse transmission sends the share `transmission` of a
// Lambertian base to the far side, cosine-distributed, and the rest back.
TEST(Bsdf, ThinSheetTransmitsItsShare) {
  const Material m{.base_color = {0.8f, 0.8f, 0.8f}, .specular = 0, .transmission = 0.25f};
  const SurfaceParams s = make_surface(m, {1, 1, 1});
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
  EXPECT_NEAR(transmitted, 0.8 * 0.25, 0.01);
  EXPECT_NEAR(pdf_integral, 1.0, 0.01);
  EXPECT_NEAR(sampled_albedo(m, wo, 100000).x, 0.8f, 0.01f);
}

}  // namespace
}  // namespace finray::render
