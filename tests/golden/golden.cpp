#include "golden.h"

#include <cmath>
#include <stdexcept>

#include "app/jobs/figures.h"
#include "app/shot/scene_fish.h"
#include "app/jobs/render_job.h"
#include "app/scene/scene_file.h"
#include "renderer/denoise.h"
#include "renderer/image_io.h"

namespace finray::golden {
namespace fs = std::filesystem;

namespace {
const fs::path kSource = FINRAY_SOURCE_DIR;
}

std::vector<Case> cases() {
  const fs::path scenes = kSource / "tests/golden/scenes";
  std::vector<Case> out = {
      {"tuna_swim", scenes / "tuna.json", 5},        {"fin_closeup", scenes / "fin_closeup.json", 8},
      {"barramundi", scenes / "barramundi.json", 5}, {"water", scenes / "water.json", 10},
      {"fig_3_1", scenes / "fig_3_1.json", 0, 0},    {"fig_4_3", scenes / "fig_4_3.json", 0, 1},
  };
  // The look close-ups (docs/look.md): three species, each from the side, against the light and under water.
  for (const char* species : {"tuna", "horse_mackerel", "squirrelfish"})
    for (const char* light : {"side", "backlit", "underwater"}) {
      const std::string name = std::string("look_") + species + "_" + light;
      out.push_back({name, scenes / (name + ".json"), 0});
    }
  return out;
}

Render render_case(const Case& c, int spp, std::uint64_t seed_offset, const render::AdaptiveSampling& adaptive) {
  const app::Scene scene = app::load_scene(c.scene);
  render::RenderSettings settings = scene.settings;
  settings.spp = spp;
  settings.seed += seed_offset;
  settings.adaptive = adaptive;
  if (c.panel >= 0) {
    app::PanelRender panel = app::render_panel(scene.figure.value().panels.at(std::size_t(c.panel)), settings, 0);
    return {std::move(panel.image), std::move(panel.variance)};
  }
  const swim::Rig rig = app::make_scene_fish(scene.fish).rig;
  app::FrameRenderer renderer(scene, rig, 0);
  app::FrameReport report;
  Render r;
  render::RenderedFrame f = renderer.render(
      {.frame = c.frame, .settings = settings, .extras = {.variance = true, .layers = true, .split = true}}, report);
  r.mean = std::move(f.image), r.variance = std::move(f.variance), r.layers = std::move(f.layers);
  r.split = std::move(f.split);
  r.camera_paths = f.stats.camera_paths;
  return r;
}

Case denoise_case() {
  for (const Case& c : cases())
    if (c.name == "water") return c;
  throw std::logic_error("golden: no water case");
}

fs::path denoise_path(bool output) {
  return kSource / "tests/golden" / (output ? "denoise_output.exr" : "denoise_input.exr");
}

DenoiseInput read_denoise_input() {
  const render::ImageChannels ch = render::read_channels(denoise_path(false));
  auto image = [&] { return render::make_image(ch.width, ch.height); };
  DenoiseInput in{image(), image(), {}, {image(), image(), image()}};
  const std::size_t n = std::size_t(ch.width) * std::size_t(ch.height);
  in.layers = {std::vector<float>(n),
               render::make_image(ch.width, ch.height),
               render::make_image(ch.width, ch.height),
               std::vector<float>(n),
               std::vector<float>(n),
               {},
               std::vector<float>(n)};
  auto channel = [&](const char* name) {
    const int k = ch.find(name);
    if (k < 0) throw std::runtime_error(denoise_path(false).string() + " has no channel " + name);
    return k;
  };
  const int rgb[] = {channel("R"), channel("G"), channel("B")};
  const int var[] = {channel("variance.R"), channel("variance.G"), channel("variance.B")};
  const int smooth[] = {channel("smooth.R"), channel("smooth.G"), channel("smooth.B")};
  const int sharp_var[] = {channel("sharp_variance.R"), channel("sharp_variance.G"), channel("sharp_variance.B")};
  const int smooth_var[] = {channel("smooth_variance.R"), channel("smooth_variance.G"), channel("smooth_variance.B")};
  const int albedo[] = {channel("albedo.R"), channel("albedo.G"), channel("albedo.B")};
  const int normal[] = {channel("N.X"), channel("N.Y"), channel("N.Z")};
  const int alpha = channel("A"), depth = channel("Z"), part = channel("id"), sun = channel("sun");
  for (int y = 0; y < ch.height; ++y)
    for (int x = 0; x < ch.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(ch.width) + std::size_t(x);
      for (int c = 0; c < 3; ++c) {
        in.beauty.at(x, y)[c] = ch.at(x, y, rgb[c]);
        in.variance.at(x, y)[c] = ch.at(x, y, var[c]);
        in.split.smooth.at(x, y)[c] = ch.at(x, y, smooth[c]);
        in.split.sharp_variance.at(x, y)[c] = ch.at(x, y, sharp_var[c]);
        in.split.smooth_variance.at(x, y)[c] = ch.at(x, y, smooth_var[c]);
        in.layers.albedo.at(x, y)[c] = ch.at(x, y, albedo[c]);
        in.layers.normal.at(x, y)[c] = ch.at(x, y, normal[c]);
      }
      in.layers.alpha[i] = ch.at(x, y, alpha);
      in.layers.depth[i] = ch.at(x, y, depth);
      in.layers.part[i] = ch.at(x, y, part);
      in.layers.sun[i] = ch.at(x, y, sun);
    }
  return in;
}

void write_denoise_golden() {
  const Render noisy = render_case(denoise_case(), kDenoiseSpp, 2000);
  const render::NamedImage extra[] = {{"variance", &noisy.variance},
                                      {"smooth", &noisy.split.smooth},
                                      {"sharp_variance", &noisy.split.sharp_variance},
                                      {"smooth_variance", &noisy.split.smooth_variance}};
  render::write_exr_layers(denoise_path(false), noisy.mean, noisy.layers, {}, extra);
  const DenoiseInput in = read_denoise_input();
  render::write_exr(denoise_path(true), render::denoise(in.beauty, in.layers, in.split, kDenoiseSettings),
                    render::ExrPrecision::full);
}

fs::path reference_path(const Case& c, bool variance) {
  return kSource / "tests/golden" / (c.name + (variance ? ".var.exr" : ".exr"));
}

Render read_reference(const Case& c) {
  return {render::read_image(reference_path(c, false)), render::read_image(reference_path(c, true))};
}

void write_reference(const Case& c, const Render& r) {
  render::write_exr(reference_path(c, false), r.mean, render::ExrPrecision::full);
  render::write_exr(reference_path(c, true), r.variance, render::ExrPrecision::full);
}

ZTest z_test(const Render& test, const Render& reference, double alpha) {
  if (test.mean.pixels.size() != reference.mean.pixels.size() ||
      reference.variance.pixels.size() != reference.mean.pixels.size())
    throw std::invalid_argument("golden: the render and the reference differ in size");
  const std::size_t n = test.mean.pixels.size();
  // Šidák: the per-test alpha that keeps the family-wise rate at alpha over 3n tests.
  const double per_test = 1 - std::pow(1 - alpha, 1.0 / double(3 * n));
  // Two-sided normal quantile by bisection on erfc (no table needed).
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > per_test ? lo : hi) = mid;
  }
  ZTest out;
  out.z_critical = hi;
  std::size_t passing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const double d = double(test.mean.pixels[i][k]) - double(reference.mean.pixels[i][k]);
      const double v = double(test.variance.pixels[i][k]) + double(reference.variance.pixels[i][k]);
      // A floor for pixels of (almost) no variance, such as open water: 1e-4 relative.
      const double floor = 1e-4 * (1e-3 + std::abs(double(reference.mean.pixels[i][k])));
      ok &= std::abs(d) <= out.z_critical * std::sqrt(v) + floor;
    }
    passing += ok;
  }
  out.passing = double(passing) / double(n);
  return out;
}

double fraction_within(const render::Image& test, const render::Image& reference, double tolerance) {
  std::size_t ok = 0, n = 0;
  for (std::size_t i = 0; i < test.pixels.size() && i < reference.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k, ++n) {
      const double r = reference.pixels[i][k];
      ok += std::abs(double(test.pixels[i][k]) - r) <= tolerance * std::abs(r) + 1e-4;
    }
  return n ? double(ok) / double(n) : 0;
}

fs::path write_failure(const Case& c, const Render& test, const Render& reference) {
  const fs::path dir = kSource / "out/test-failures";
  fs::create_directories(dir);
  render::Image diff = render::make_image(test.mean.width, test.mean.height);
  for (std::size_t i = 0; i < diff.pixels.size() && i < reference.mean.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k) diff.pixels[i][k] = std::abs(test.mean.pixels[i][k] - reference.mean.pixels[i][k]);
  render::write_exr(dir / (c.name + "_render.exr"), test.mean, render::ExrPrecision::full);
  render::write_exr(dir / (c.name + "_reference.exr"), reference.mean, render::ExrPrecision::full);
  render::write_exr(dir / (c.name + "_difference.exr"), diff, render::ExrPrecision::full);
  return dir;
}

}  // namespace finray::golden
