// Golden-image tests: the default shot, a fin close-up and the BarramundiFish
// glTF against their references (see golden.h for the statistics).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "renderer/denoise.h"
#include "renderer/image_io.h"

#include "golden.h"

namespace finray::golden {
namespace {

class Golden : public ::testing::TestWithParam<Case> {};

TEST_P(Golden, MatchesTheReference) {
  const Case& c = GetParam();
  ASSERT_TRUE(std::filesystem::exists(reference_path(c, false)))
      << reference_path(c, false) << " is missing: run `make goldens`";
  const Render reference = read_reference(c);

  // Same build and seed: the same image, up to floating point across CPUs.
  const Render same = render_case(c, kReferenceSpp, 0);
  const double within = fraction_within(same.mean, reference.mean, 1e-3);
  // Another seed: a statistical test against the reference's mean and variance.
  const Render other = render_case(c, kTestSpp, 1000);
  const ZTest z = z_test(other, reference);
  std::printf("%s: same seed %.3f %% of channels within 1e-3, other seed %.3f %% of pixels pass |z| <= %.2f\n",
              c.name.c_str(), 100 * within, 100 * z.passing, z.z_critical);
  if (within < 0.995 || z.passing < 0.9975)
    ADD_FAILURE() << c.name << ": " << 100 * within << " % of channels match the reference at the same seed, "
                  << 100 * z.passing << " % of pixels pass the z-test (|z| <= " << z.z_critical
                  << "); render, reference and difference written to " << write_failure(c, other, reference)
                  << ". After a deliberate change, run `make goldens` and review the image diff.";
}

INSTANTIATE_TEST_SUITE_P(References, Golden, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// The test must be able to fail: a visibly different image does not pass.
TEST(GoldenStatistics, RejectsADifferentImage) {
  const Case c = cases()[0];
  if (!std::filesystem::exists(reference_path(c, false))) GTEST_SKIP() << "no reference";
  const Render reference = read_reference(c);
  Render brighter = render_case(c, kTestSpp, 1000);
  for (Vec3f& p : brighter.mean.pixels) p *= 1.05f;  // 5 % brighter
  EXPECT_LT(z_test(brighter, reference).passing, 0.9975);
  EXPECT_LT(fraction_within(brighter.mean, reference.mean, 1e-3), 0.995);
}

// Adaptive sampling on the water: fewer camera paths, and the image still
// passes the z-test against the full-spp reference.
TEST(GoldenAdaptive, StopsEarlyAndStaysUnbiasedOnTheWater) {
  const Case c = denoise_case();
  const Render reference = read_reference(c);
  const Render adaptive = render_case(c, kTestSpp, 1000, {.noise_threshold = 0.15f, .min_spp = 32});
  const std::uint64_t full = std::uint64_t(reference.mean.width) * std::uint64_t(reference.mean.height) * kTestSpp;
  std::printf("water, adaptive: %.1f %% of the camera paths, %.3f %% of pixels pass the z-test\n",
              100.0 * double(adaptive.camera_paths) / double(full), 100 * z_test(adaptive, reference).passing);
  EXPECT_LT(adaptive.camera_paths, full * 3 / 4);
  EXPECT_GE(z_test(adaptive, reference).passing, 0.9975);
}

// The denoiser: the fixed input gives the fixed output, and that output is
// nearer the water's reference than its noisy input, and nearer than the
// non-local means filter alone makes it (the light split pays).
TEST(GoldenDenoise, FixedInputGivesTheFixedOutput) {
  ASSERT_TRUE(std::filesystem::exists(denoise_path(true))) << "run `make goldens`";
  const DenoiseInput in = read_denoise_input();
  const render::Image out = render::denoise(in.beauty, in.layers, in.split, kDenoiseSettings);
  const render::Image expected = render::read_image(denoise_path(true));
  EXPECT_GE(fraction_within(out, expected, 1e-4), 0.999);

  const Render reference = read_reference(denoise_case());
  auto rmse = [&](const render::Image& image) {
    double sum = 0;
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const double d = double(image.pixels[i][k]) - double(reference.mean.pixels[i][k]);
        sum += d * d;
      }
    return std::sqrt(sum / double(3 * image.pixels.size()));
  };
  const double noisy = rmse(in.beauty), denoised = rmse(out);
  const double whole = rmse(render::denoise(in.beauty, in.variance, in.layers));
  std::printf("water at %d spp: RMSE %.5f noisy, %.5f denoised (%.5f by non-local means alone)\n", kDenoiseSpp, noisy,
              denoised, whole);
  EXPECT_LT(denoised, noisy / 2);
  // 0.0053 against 0.0090 since the indirect light is filtered by local
  // linear regression (0.0074 by the a-trous filter before it).
  EXPECT_LT(denoised, whole * 0.7);
}

}  // namespace
}  // namespace finray::golden
