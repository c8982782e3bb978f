#include "app/scene/photo_source.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "renderer/image_io.h"

namespace finray::app {
namespace fs = std::filesystem;

fish::PhotoImage read_photo(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path.string() + ": no such image file");
  const auto [w, h] = render::read_image_size(path);
  if (double(w) * double(h) > kMaxPhotoPixels) {
    char m[300];
    std::snprintf(m, sizeof m,
                  ": the image is %d x %d pixels (%.0f Mpixel); finray reads photographs of up to %.0f Mpixel: "
                  "scale it down (oiiotool IN --resize 2048x0 -o OUT)",
                  w, h, double(w) * h / 1e6, kMaxPhotoPixels / 1e6);
    throw std::runtime_error(path.string() + m);
  }
  std::optional<render::Image> alpha;
  render::ImageNotes notes;
  render::Image rgb = render::read_image(path, false, &alpha, &notes);
  if (!notes.damage.empty())
    throw std::runtime_error(path.string() + ": the image is damaged or cut short (" + notes.damage +
                             "): its missing part would be read as the fish's; copy the file again");
  fish::PhotoImage out{rgb.width, rgb.height, std::move(rgb.pixels), {}, path.string()};
  if (alpha)
    for (const Vec3f& a : alpha->pixels) out.alpha.push_back(a.x);
  return out;
}

// The texture as PNG bytes, through a private temporary file.
std::vector<fish::GltfFish::MaterialTextures> photo_texture_files(const fish::PhotoTexture& t, std::size_t materials) {
  const fs::path tmp = fs::temp_directory_path() / ("finray_photo_" + std::to_string(::getpid()) + ".png");
  render::write_texture_png(tmp, {t.width, t.height, t.rgb}, t.alpha);
  std::ifstream in(tmp, std::ios::binary);
  auto bytes = std::make_shared<std::vector<unsigned char>>(std::istreambuf_iterator<char>(in),
                                                            std::istreambuf_iterator<char>());
  in.close();
  std::error_code ec;
  fs::remove(tmp, ec);
  std::vector<fish::GltfFish::MaterialTextures> files(materials);
  for (std::uint32_t m : {fish::kPhotoSkin, fish::kPhotoFin})
    files[m].base_color = {.bytes = bytes, .mime = "image/png", .name = "photo texture"};
  return files;
}

fish::PhotoFish build_photo_fish(const PhotoDesc& desc) {
  const fish::PhotoImage side = read_photo(desc.image);
  std::optional<fish::PhotoImage> mask, top;
  if (!desc.mask.empty()) mask = read_photo(desc.mask);
  if (!desc.top.empty()) top = read_photo(desc.top);
  return fish::make_photo_fish(side, desc.options, mask ? &*mask : nullptr, top ? &*top : nullptr);
}

}  // namespace finray::app
