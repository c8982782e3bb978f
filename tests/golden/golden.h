// Golden-image references and their comparison, shared by the test
// (golden_test.cpp) and the tool that regenerates them (golden_tool.cpp,
// `make goldens`).
//
// A reference is the mean and the variance of the mean of each pixel, as
// float EXR: tests/golden/NAME.exr and NAME.var.exr, rendered at
// kReferenceSpp with the scene's seed. A test render is compared two ways:
// - another seed at kTestSpp: a per-pixel z-test against the reference mean
//   and both variances at α = 0.01 with a Šidák correction over all pixel
//   channels, passing when at least 99.75 % of pixels pass (Mitsuba 3's
//   render tests, references.md);
// - the reference's seed and spp: a tight threshold, since the same build and
//   seed give the same image up to floating-point differences between CPUs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "renderer/denoise.h"
#include "renderer/image.h"
#include "renderer/scene.h"

namespace finray::golden {

inline constexpr int kReferenceSpp = 1024;
inline constexpr int kTestSpp = 128;

struct Case {
  std::string name;             // reference file stem
  std::filesystem::path scene;  // tests/golden/scenes/NAME.json
  int frame = 0;                // which frame of the shot
  int panel = -1;               // a figure's scene: this panel of it (app/jobs/figures.h), not a frame
};
std::vector<Case> cases();
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // for gtest's messages

struct Render {
  render::Image mean, variance;
  render::Layers layers;
  render::LightSplit split;
  std::uint64_t camera_paths = 0;
};
// `adaptive`: adaptive sampling's settings for this render (off by default).
Render render_case(const Case& c, int spp, std::uint64_t seed_offset, const render::AdaptiveSampling& adaptive = {});

std::filesystem::path reference_path(const Case& c, bool variance);
Render read_reference(const Case& c);
void write_reference(const Case& c, const Render& r);

struct ZTest {
  double passing = 0;     // fraction of pixels whose every channel passes
  double z_critical = 0;  // the Šidák-corrected two-sided threshold
};
ZTest z_test(const Render& test, const Render& reference, double alpha = 0.01);

// The denoiser's golden: a fixed noisy input, the water case at kDenoiseSpp
// with its variance, layers and light split (tests/golden/denoise_input.exr,
// half floats), and what the denoiser makes of it (denoise_output.exr).
inline constexpr int kDenoiseSpp = 16;
struct DenoiseInput {
  render::Image beauty, variance;
  render::Layers layers;
  render::LightSplit split;
};
Case denoise_case();  // the water case
// The denoiser's settings for it: as a render of water has them.
inline constexpr render::DenoiseSettings kDenoiseSettings{.open_water = true};
std::filesystem::path denoise_path(bool output);
DenoiseInput read_denoise_input();
// Renders the input, writes it, and writes the denoiser's output of it as read back.
void write_denoise_golden();

// Fraction of pixel channels within `tolerance` relative (plus 1e-4 absolute) of the reference.
double fraction_within(const render::Image& test, const render::Image& reference, double tolerance);

// out/test-failures/NAME_{render,reference,difference}.exr, and returns the folder.
std::filesystem::path write_failure(const Case& c, const Render& test, const Render& reference);

}  // namespace finray::golden
