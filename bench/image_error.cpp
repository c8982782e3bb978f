// The error of a render against a reference that is itself a render, the
// measure behind bench/water_noise and bench/noise_vs_time:
//
//   image_error IMAGE REFERENCE [SECOND_REFERENCE] [--json]
//
// Relative RMSE: the RMS difference of R, G and B over the reference's mean,
// over the 99.9 % of pixels with the smallest error (a handful of fireflies,
// in either image, would otherwise decide the measure, and they do not fall
// as 1/sqrt(samples)).
//
// A reference of finite samples has noise of its own, which the plain RMSE
// counts as the image's. Given a second reference of another seed, the
// image is compared with the mean of the two, and the noise of that mean,
// a quarter of the mean squared difference of the two references, is
// taken off: E[(I - (R1 + R2)/2)^2] = E[(I - R)^2] + Var(R1)/2, and
// E[(R1 - R2)^2] = 2 Var(R1). Both are trimmed at the same pixels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "renderer/image_io.h"

namespace {

using finray::render::ImageChannels;

struct Rgb {
  std::vector<float> values;  // width * height * 3
  int width = 0, height = 0;
};

Rgb read_rgb(const char* path) {
  const ImageChannels c = finray::render::read_channels(path);
  const int r = c.find("R"), g = c.find("G"), b = c.find("B");
  if (r < 0 || g < 0 || b < 0) throw std::runtime_error(std::string(path) + ": no R, G and B channels");
  Rgb out{std::vector<float>(std::size_t(c.width) * std::size_t(c.height) * 3), c.width, c.height};
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      float* o = &out.values[(std::size_t(y) * std::size_t(c.width) + std::size_t(x)) * 3];
      o[0] = c.at(x, y, r), o[1] = c.at(x, y, g), o[2] = c.at(x, y, b);
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<const char*> files;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else files.push_back(argv[i]);
  }
  if (files.size() < 2 || files.size() > 3) {
    std::fprintf(stderr, "usage: image_error IMAGE REFERENCE [SECOND_REFERENCE] [--json]\n");
    return 2;
  }
  try {
    const Rgb image = read_rgb(files[0]);
    std::vector<Rgb> refs;
    for (std::size_t k = 1; k < files.size(); ++k) refs.push_back(read_rgb(files[k]));
    for (const Rgb& r : refs)
      if (r.width != image.width || r.height != image.height) throw std::runtime_error("the images differ in size");
    const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
    // Per pixel: the image's squared error against the references' mean, and
    // the references' own squared difference (mean over R, G, B).
    std::vector<double> error(pixels), ref_noise(pixels, 0.0);
    double ref_sum = 0;
    for (std::size_t p = 0; p < pixels; ++p) {
      double e = 0, n = 0;
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = p * 3 + std::size_t(c);
        double ref = 0;
        for (const Rgb& r : refs) ref += r.values[i];
        ref /= double(refs.size());
        ref_sum += ref;
        e += (image.values[i] - ref) * (image.values[i] - ref);
        if (refs.size() == 2) n += (refs[0].values[i] - refs[1].values[i]) * (refs[0].values[i] - refs[1].values[i]);
      }
      error[p] = e / 3, ref_noise[p] = n / 3;
    }
    const double mean = ref_sum / double(pixels * 3);
    std::vector<std::size_t> order(pixels);
    std::iota(order.begin(), order.end(), 0);
    const std::size_t kept = std::max<std::size_t>(1, pixels * 999 / 1000);
    std::nth_element(order.begin(), order.begin() + std::ptrdiff_t(kept), order.end(),
                     [&](std::size_t a, std::size_t b) { return error[a] < error[b]; });
    double mse = 0, noise = 0;
    for (std::size_t k = 0; k < kept; ++k) mse += error[order[k]], noise += ref_noise[order[k]];
    mse /= double(kept), noise /= double(kept);
    const double reference_var = noise / 4;  // the variance of the references' mean
    const double corrected = std::max(0.0, mse - reference_var);
    const double rel = std::sqrt(corrected) / mean, rel_plain = std::sqrt(mse) / mean;
    const double rel_ref = std::sqrt(reference_var) / mean;
    if (json)
      std::printf(
          "{\"relative_rmse\": %.6g, \"relative_rmse_uncorrected\": %.6g, \"reference_relative_rmse\": %.6g, "
          "\"reference_mean\": %.6g}\n",
          rel, rel_plain, rel_ref, mean);
    else
      std::printf(
          "relative RMSE %.5f (uncorrected %.5f; the references' mean has %.5f of its own), reference mean %.5g\n", rel,
          rel_plain, rel_ref, mean);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "image_error: %s\n", e.what());
    return 1;
  }
  return 0;
}
