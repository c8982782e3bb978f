#include "renderer/image_io.h"

#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <fstream>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/atomic_file.h"
#include "renderer/tonemap.h"

namespace finray::render {
namespace fs = std::filesystem;
namespace {

// Writes `pixels` of type `pixel_type` under `spec` to a temporary file
// beside `path`, then renames it.
void write_atomically(const fs::path& path, OIIO::ImageSpec spec, const char* format, OIIO::TypeDesc pixel_type,
                      const void* pixels) {
  const fs::path tmp = temporary_path_for(path);
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error("cannot write " + path.string() + ": no " + format + " writer in OpenImageIO");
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

void write_png(const fs::path& path, const Image& image, float exposure_stops, int bits) {
  check_size(path, image);
  if (bits != 8 && bits != 16) throw std::invalid_argument("cannot write " + path.string() + ": PNG is 8 or 16 bit");
  const float top = bits == 8 ? 255.0f : 65535.0f;
  std::vector<std::uint16_t> wide(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Vec3f c = tonemap(image.pixels[i], exposure_stops);
    for (int k = 0; k < 3; ++k) wide[3 * i + std::size_t(k)] = std::uint16_t(std::lround(c[k] * top));
  }
  const OIIO::TypeDesc type = bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
  const OIIO::ImageSpec spec(image.width, image.height, 3, type);
  if (bits == 16) {
    write_atomically(path, spec, "png", OIIO::TypeDesc::UINT16, wide.data());
    return;
  }
  const std::vector<std::uint8_t> bytes(wide.begin(), wide.end());
  write_atomically(path, spec, "png", OIIO::TypeDesc::UINT8, bytes.data());
}

void write_texture_png(const fs::path& path, const Image& image, const std::vector<float>& alpha) {
  check_size(path, image);
  const bool has_alpha = !alpha.empty();
  if (has_alpha && alpha.size() != image.pixels.size())
    throw std::invalid_argument("cannot write " + path.string() + ": the alpha is not the image's size");
  const int channels = has_alpha ? 4 : 3;
  std::vector<std::uint8_t> bytes(image.pixels.size() * std::size_t(channels));
  auto encode = [](float v) {  // linear to sRGB's curve
    v = std::clamp(v, 0.0f, 1.0f);
    return std::uint8_t(std::lround(255 * (v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f)));
  };
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    for (int k = 0; k < 3; ++k) bytes[i * std::size_t(channels) + std::size_t(k)] = encode(image.pixels[i][k]);
    if (has_alpha) bytes[i * 4 + 3] = std::uint8_t(std::lround(255 * std::clamp(alpha[i], 0.0f, 1.0f)));
  }
  OIIO::ImageSpec spec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
  if (has_alpha) {
    spec.alpha_channel = 3;
    // The colours are straight, as PNG stores them: not to be divided by the alpha.
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  write_atomically(path, spec, "png", OIIO::TypeDesc::UINT8, bytes.data());
}

std::pair<int, int> read_image_size(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + OIIO::geterror());
  return {in->spec().width, in->spec().height};
}

void write_exr(const fs::path& path, const Image& image, ExrPrecision precision) {
  check_size(path, image);
  const OIIO::ImageSpec spec(image.width, image.height, 3,
                             precision == ExrPrecision::half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  write_atomically(path, spec, "openexr", OIIO::TypeDesc::FLOAT, image.pixels.data());
}

void write_exr_layers(const fs::path& path, const Image& beauty, const Layers& layers,
                      const std::vector<ExrAttribute>& attributes, std::span<const NamedImage> extra,
                      std::span<const NamedChannel> data) {
  check_size(path, beauty);
  const std::size_t n = beauty.pixels.size();
  bool sizes_match = layers.alpha.size() == n && layers.albedo.pixels.size() == n && layers.normal.pixels.size() == n &&
                     layers.depth.size() == n && layers.part.size() == n &&
                     (layers.samples.empty() || layers.samples.size() == n) &&
                     (layers.sun.empty() || layers.sun.size() == n);
  for (const NamedImage& e : extra) sizes_match = sizes_match && e.image->pixels.size() == n;
  for (const NamedChannel& d : data) sizes_match = sizes_match && d.values.size() == n;
  if (!sizes_match)
    throw std::invalid_argument("cannot write " + path.string() + ": the layers and the image differ in size");
  std::vector<std::string> names = {"R",        "G",   "B",   "A",   "albedo.R", "albedo.G",
                                    "albedo.B", "N.X", "N.Y", "N.Z", "Z",        "id"};
  const std::size_t spp_channel = names.size();
  if (!layers.samples.empty()) names.push_back("spp");
  if (!layers.sun.empty()) names.push_back("sun");
  for (const NamedImage& e : extra)
    for (const char* c : {".R", ".G", ".B"}) names.push_back(e.name + c);
  const std::size_t first_data = names.size();
  for (const NamedChannel& d : data) names.push_back(d.name);
  const std::size_t c = names.size();
  std::vector<float> pixels(n * c);
  for (std::size_t i = 0; i < n; ++i) {
    float* p = &pixels[i * c];
    const Vec3f b = beauty.pixels[i], a = layers.albedo.pixels[i], nn = layers.normal.pixels[i];
    const float values[] = {b.x,  b.y,  b.z,  layers.alpha[i], a.x,           a.y, a.z,
                            nn.x, nn.y, nn.z, layers.depth[i], layers.part[i]};
    p = std::copy(std::begin(values), std::end(values), p);
    if (!layers.samples.empty()) *p++ = layers.samples[i];
    if (!layers.sun.empty()) *p++ = layers.sun[i];
    for (const NamedImage& e : extra) {
      const Vec3f v = e.image->pixels[i];
      *p++ = v.x, *p++ = v.y, *p++ = v.z;
    }
    for (const NamedChannel& d : data) *p++ = d.values[i];
  }
  OIIO::ImageSpec spec(beauty.width, beauty.height, int(c), OIIO::TypeDesc::HALF);
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.z_channel = 10;
  spec.channelformats.assign(c, OIIO::TypeDesc::HALF);
  spec.channelformats[10] = spec.channelformats[11] = OIIO::TypeDesc::FLOAT;  // depth and ids need 24 bits
  if (!layers.samples.empty()) spec.channelformats[spp_channel] = OIIO::TypeDesc::FLOAT;
  std::fill(spec.channelformats.begin() + std::ptrdiff_t(first_data), spec.channelformats.end(), OIIO::TypeDesc::FLOAT);
  for (const auto& [key, value] : attributes) {
    if (const int* i = std::get_if<int>(&value)) spec.attribute(key, *i);
    else if (const float* f = std::get_if<float>(&value)) spec.attribute(key, *f);
    else spec.attribute(key, std::get<std::string>(value));
  }
  write_atomically(path, spec, "openexr", OIIO::TypeDesc::FLOAT, pixels.data());
}

namespace {

// sRGB's decoding to linear light.
float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

// An opened image's pixels as floats, its channels per pixel, the colour
// channels decoded from sRGB when `srgb` (alpha as it is): the whole, or
// box-filtered down by `factor` (in linear light) a band of `factor`
// scanlines at a time.
std::vector<float> read_pixels(OIIO::ImageInput* in, const std::string& name, bool srgb, int factor, int& width,
                               int& height) {
  const OIIO::ImageSpec& spec = in->spec();
  const std::size_t c = std::size_t(spec.nchannels);
  const int alpha = spec.alpha_channel >= 0 ? spec.alpha_channel : (c == 2 || c == 4 ? int(c) - 1 : -1);
  // Downsampled 8-bit files by table (a 16,384-pixel texture has 268 million
  // samples); a file read whole as before, sample by sample.
  std::array<float, 256> table{};
  for (int i = 0; i < 256; ++i) table[std::size_t(i)] = srgb_to_linear(float(i) / 255);
  const bool bytes = factor > 1 && spec.format == OIIO::TypeDesc::UINT8;
  auto decode_sample = [&](float v, std::size_t k) {
    if (!srgb || int(k) == alpha) return v;
    return bytes ? table[std::size_t(std::clamp(std::lround(v * 255), 0L, 255L))] : srgb_to_linear(v);
  };
  if (factor <= 1) {
    width = spec.width, height = spec.height;
    std::vector<float> data(std::size_t(width) * std::size_t(height) * c);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data()))
      throw std::runtime_error("cannot read " + name + ": " + in->geterror());
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = decode_sample(data[i], i % c);
    return data;
  }
  width = (spec.width + factor - 1) / factor, height = (spec.height + factor - 1) / factor;
  std::vector<float> out(std::size_t(width) * std::size_t(height) * c, 0.0f);
  std::vector<float> band(std::size_t(spec.width) * std::size_t(factor) * c);
  for (int y0 = 0; y0 < spec.height; y0 += factor) {
    const int rows = std::min(factor, spec.height - y0);
    if (!in->read_scanlines(0, 0, spec.y + y0, spec.y + y0 + rows, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT,
                            band.data()))
      throw std::runtime_error("cannot read " + name + ": " + in->geterror());
    float* row = &out[std::size_t(y0 / factor) * std::size_t(width) * c];
    for (int r = 0; r < rows; ++r)
      for (int x = 0; x < spec.width; ++x)
        for (std::size_t k = 0; k < c; ++k)
          row[std::size_t(x / factor) * c + k] +=
              decode_sample(band[(std::size_t(r) * std::size_t(spec.width) + std::size_t(x)) * c + k], k);
    for (int x = 0; x < width; ++x) {
      const int cols = std::min(factor, spec.width - x * factor);
      for (std::size_t k = 0; k < c; ++k) row[std::size_t(x) * c + k] /= float(rows * cols);
    }
  }
  return out;
}

// An image opened for its colours as they are stored: a PNG's (and glTF's)
// alpha is straight, so its colours are not multiplied by it on reading
// (OpenImageIO's default), which would darken a texture wherever its alpha
// falls (a cut-out's outline) though the material never blends by it.
std::unique_ptr<OIIO::ImageInput> open_straight(const fs::path& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  return OIIO::ImageInput::open(path.string(), &config);
}

// An opened image as read_image returns it; `name` for messages.
Image decode(OIIO::ImageInput* in, const std::string& name, bool as_data, std::optional<Image>* alpha,
             ImageNotes* notes, int max_side) {
  if (!in) throw std::runtime_error("cannot read " + name + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int longest = std::max(spec.width, spec.height);
  const int factor = max_side > 0 && longest > max_side ? (longest + max_side - 1) / max_side : 1;
  const bool srgb = !as_data && (spec.get_string_attribute("oiio:ColorSpace") == "sRGB" ||
                                 spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16);
  int width = 0, height = 0;
  const std::vector<float> data = read_pixels(in, name, srgb, factor, width, height);
  // A decoder that read what there was may still have said it was damaged
  // (OpenImageIO keeps the message without has_error()).
  if (std::string said = in->geterror(); notes) *notes = {std::move(said), spec.width, spec.height};
  const std::size_t c = std::size_t(spec.nchannels);
  Image image = make_image(width, height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int k = 0; k < 3; ++k)  // a grey image (with or without alpha) grey in every channel
      image.pixels[i][k] = data[i * c + std::size_t(spec.nchannels >= 3 ? k : 0)];
  if (alpha) {
    const int a = spec.alpha_channel >= 0 ? spec.alpha_channel
                                          : (spec.nchannels == 2 || spec.nchannels == 4 ? spec.nchannels - 1 : -1);
    alpha->reset();
    if (a >= 0) {
      Image& out = alpha->emplace(make_image(width, height));
      for (std::size_t i = 0; i < out.pixels.size(); ++i) {
        const float v = data[i * c + std::size_t(a)];
        out.pixels[i] = {v, v, v};
      }
    }
  }
  return image;
}

}  // namespace

Image read_image(const fs::path& path, bool as_data, std::optional<Image>* alpha, ImageNotes* notes, int max_side) {
  return decode(open_straight(path).get(), path.string(), as_data, alpha, notes, max_side);
}

Image read_image(std::span<const unsigned char> bytes, const std::string& mime, const std::string& name, bool as_data,
                 std::optional<Image>* alpha, ImageNotes* notes, int max_side) {
  // OpenImageIO picks its reader by a file's extension, and this build's
  // PNG and JPEG readers take no in-memory source: the bytes go through a
  // private temporary file.
  const std::string subtype = mime.rfind("image/", 0) == 0 ? mime.substr(6) : "";
  if (subtype.empty() || subtype.find_first_of("/\\.") != std::string::npos)
    throw std::runtime_error("cannot read " + name + ": not an image type (\"" + mime + "\")");
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = fs::temp_directory_path() /
                       ("finray_image_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "." + subtype);
  struct Remove {
    fs::path path;
    ~Remove() {
      std::error_code ec;
      fs::remove(path, ec);
    }
  } remove{tmp};
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out)
      throw std::runtime_error("cannot read " + name + ": cannot write a temporary file in " +
                               tmp.parent_path().string());
  }
  return decode(open_straight(tmp).get(), name, as_data, alpha, notes, max_side);
}

int ImageChannels::find(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : int(it - names.begin());
}

namespace {

std::unique_ptr<OIIO::ImageInput> open_input(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + OIIO::geterror());
  return in;
}

std::vector<std::pair<std::string, std::string>> attributes_of(const OIIO::ImageSpec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const OIIO::ParamValue& p : spec.extra_attribs) out.emplace_back(p.name().string(), p.get_string());
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> read_attributes(const fs::path& path) {
  return attributes_of(open_input(path)->spec());
}

ImageChannels read_channels(const fs::path& path) {
  const auto in = open_input(path);
  const OIIO::ImageSpec& spec = in->spec();
  ImageChannels out;
  out.width = spec.width, out.height = spec.height;
  out.names = spec.channelnames;
  out.values.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.values.data()))
    throw std::runtime_error("cannot read " + path.string() + ": " + in->geterror());
  out.attributes = attributes_of(spec);
  return out;
}

}  // namespace finray::render
