// Writing and reading images through OpenImageIO (the only file that includes it).
//
// Writes are atomic: the image goes to a hidden temporary file in the target
// folder, which is renamed over the target only once it is complete, so an
// interrupted render never leaves a half-written frame.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "renderer/image.h"

namespace finray::render {

// sRGB PNG through tonemap() with the given exposure (stops), 8 or 16 bits per channel.
void write_png(const std::filesystem::path& path, const Image& image, float exposure_stops = 0, int bits = 8);
// An 8-bit sRGB PNG of a linear colour texture, as it is (no tonemap), with
// `alpha` (0 .. 1, one per pixel) as a fourth channel when given.
void write_texture_png(const std::filesystem::path& path, const Image& image, const std::vector<float>& alpha = {});
// A file's width and height, without decoding its pixels.
std::pair<int, int> read_image_size(const std::filesystem::path& path);
// Linear RGB OpenEXR, half float (frames) or full float (references, where
// half's 3 significant digits would hide differences).
enum class ExrPrecision { half, full };
void write_exr(const std::filesystem::path& path, const Image& image, ExrPrecision precision = ExrPrecision::half);

// Header attributes of an EXR, e.g. {"finray:spp", 64}.
using ExrAttribute = std::pair<std::string, std::variant<int, float, std::string>>;

// One multi-layer OpenEXR per frame, in one part: R, G, B (half) and A (the
// coverage) for the beauty, albedo.{R,G,B} and N.{X,Y,Z} (half), Z (depth)
// and id (part id; float, exact for ids below 2^24); `attributes` go in the header.
// `extra` adds RGB layers by name (name.R, name.G, name.B; half), and
// layers.samples, when it is filled, is written as "spp" (float).
// `data` adds single channels by name in full float (labels, motion vectors).
struct NamedImage {
  std::string name;
  const Image* image;
};
struct NamedChannel {
  std::string name;
  std::vector<float> values;  // one a pixel, row-major
};
void write_exr_layers(const std::filesystem::path& path, const Image& beauty, const Layers& layers,
                      const std::vector<ExrAttribute>& attributes, std::span<const NamedImage> extra = {},
                      std::span<const NamedChannel> data = {});

// What read_image found beside the pixels, when asked.
struct ImageNotes {
  // What the decoder said of a file it read to the end of what was there (a
  // truncated JPEG's "Premature end of JPEG file", its missing rows grey);
  // empty for a sound file.
  std::string damage;
  int file_width = 0, file_height = 0;  // the file's own size, before max_side
};

// Any format OpenImageIO reads, as linear float RGB: 8- and 16-bit files are
// decoded from sRGB, unless they hold data (normal maps and other non-colour
// textures: `as_data`), when their values are taken as they are, scaled to
// [0, 1]. `alpha`, when given, receives the alpha channel in every channel
// of an image, or nothing when the file has none. With `max_side`, an image
// longer than that on a side is box-filtered down by a whole factor as it is
// read, a band of scanlines at a time (a 16,384-pixel texture takes a band's
// memory, not the 4 GB of its floats).
Image read_image(const std::filesystem::path& path, bool as_data = false, std::optional<Image>* alpha = nullptr,
                 ImageNotes* notes = nullptr, int max_side = 0);
// The same from an encoded image in memory of MIME type `mime` ("image/png",
// "image/jpeg", ...); `name` is for messages.
Image read_image(std::span<const unsigned char> bytes, const std::string& mime, const std::string& name,
                 bool as_data = false, std::optional<Image>* alpha = nullptr, ImageNotes* notes = nullptr,
                 int max_side = 0);

// Every channel of a file by name, for tests and tools.
struct ImageChannels {
  int width = 0, height = 0;
  std::vector<std::string> names;
  std::vector<float> values;                                    // interleaved, names.size() per pixel
  std::vector<std::pair<std::string, std::string>> attributes;  // the header, as text
  // The index of a channel, or -1.
  int find(const std::string& name) const;
  float at(int x, int y, int channel) const {
    return values[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * names.size() + std::size_t(channel)];
  }
};
ImageChannels read_channels(const std::filesystem::path& path);

// A file's header attributes as text (an EXR's "finray:render_ms", ...),
// without reading its pixels.
std::vector<std::pair<std::string, std::string>> read_attributes(const std::filesystem::path& path);

}  // namespace finray::render
