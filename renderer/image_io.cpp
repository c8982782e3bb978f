#include "renderer/image_io.h"

#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/atomic_file.h"
#include "renderer/tonemap.h"

namespace finray::render {
namespace fs = std::filesystem;
namespace {

// Writes `pixels` of type `type` to a temporary file beside `path`, then renames it.
void write_atomically(const fs::path& path, const Image& image, OIIO::TypeDesc file_type, const char* format,
                      OIIO::TypeDesc pixel_type, const void* pixels) {
  const fs::path tmp = temporary_path_for(path);
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error("cannot write " + path.string() + ": no " + format + " writer in OpenImageIO");
  OIIO::ImageSpec spec(image.width, image.height, 3, file_type);
  spec.attribute("Software", "finray");
  if (std::string(format) == "openexr") spec.attribute("compression", "zip");
  const bool ok = out->open(tmp.string(), spec) && out->write_image(pixel_type, pixels) && out->close();
  if (!ok) {
    const std::string why = out->geterror();
    discard_temporary(tmp);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  }
  commit_temporary(tmp, path);
}

void check_size(const fs::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
    throw std::invalid_argument("cannot write " + path.string() + ": the image is empty or its size is wrong");
}

}  // namespace

void write_png(const fs::path& path, const Image& image, float exposure_stops) {
  check_size(path, image);
  std::vector<std::uint8_t> bytes(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Vec3f c = tonemap(image.pixels[i], exposure_stops);
    for (int k = 0; k < 3; ++k) bytes[3 * i + std::size_t(k)] = std::uint8_t(std::lround(c[k] * 255.0f));
  }
  write_atomically(path, image, OIIO::TypeDesc::UINT8, "png", OIIO::TypeDesc::UINT8, bytes.data());
}

void write_exr(const fs::path& path, const Image& image, ExrPrecision precision) {
  check_size(path, image);
  write_atomically(path, image, precision == ExrPrecision::half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT,
                   "openexr", OIIO::TypeDesc::FLOAT, image.pixels.data());
}

Image read_image(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<float> data(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data()))
    throw std::runtime_error("cannot read " + path.string() + ": " + in->geterror());
  const bool srgb = spec.get_string_attribute("oiio:ColorSpace") == "sRGB" ||
                    spec.format == OIIO::TypeDesc::UINT8;
  Image image = make_image(spec.width, spec.height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      float v = data[i * std::size_t(spec.nchannels) + std::size_t(std::min(k, spec.nchannels - 1))];
      if (srgb) v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
      image.pixels[i][k] = v;
    }
  return image;
}

}  // namespace finray::render
