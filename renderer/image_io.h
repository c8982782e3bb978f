// Writing and reading images through OpenImageIO (the only file that includes it).
//
// Writes are atomic: the image goes to a hidden temporary file in the target
// folder, which is renamed over the target only once it is complete, so an
// interrupted render never leaves a half-written frame.
#pragma once

#include <filesystem>

#include "renderer/image.h"

namespace finray::render {

// 8-bit sRGB PNG through tonemap() with the given exposure (stops).
void write_png(const std::filesystem::path& path, const Image& image, float exposure_stops = 0);
// Linear RGB OpenEXR, half float (frames) or full float (references, where
// half's 3 significant digits would hide differences).
enum class ExrPrecision { half, full };
void write_exr(const std::filesystem::path& path, const Image& image, ExrPrecision precision = ExrPrecision::half);
// Any format OpenImageIO reads, as linear float RGB (PNG/JPEG are decoded from sRGB).
Image read_image(const std::filesystem::path& path);

}  // namespace finray::render
