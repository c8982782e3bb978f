// Fuzz target for the photo fish's image path (app::build_photo_fish): any
// bytes must end in a fish or a std::runtime_error / std::invalid_argument
// naming the image, never a crash, a hang or another exception. The bytes
// are written to a file named as a user's photograph of that content would
// be (PNG's signature a .png, JPEG's a .jpg, anything else a .tif), read by
// OpenImageIO as every image is. Declared sizes over 4 Mpixel are skipped:
// read_photo refuses 100 Mpixel before decoding (tests/fish/photo_test.cpp),
// and the fuzzer's time is better spent on small images. Inputs of odd size
// are built with a drop shadow said to be on the background; one in three
// with flukes, one in four with the same image as its top view too, one in
// five as a flatfish (its fringes' bases read from the image), one in seven
// with its parts picture drawn.
// Built like model_fuzz.cpp (replay_main.cpp, or libFuzzer by run_libfuzzer's target "photo").
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "app/scene/photo_source.h"
#include "renderer/image_io.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const char* ext = bytes.rfind("\x89PNG", 0) == 0 ? ".png" : bytes.rfind("\xFF\xD8", 0) == 0 ? ".jpg" : ".tif";
  const finray::fuzz::InputFile input("photo", std::string("photo") + ext, bytes);
  const std::filesystem::path& file = input.path;
  try {
    const auto [w, h] = finray::render::read_image_size(file);
    // With a drop shadow said to be there, or not, flukes, a top view, a
    // flatfish, the parts picture (by the file's size: each is tried over a corpus).
    if (double(w) * double(h) <= 4e6)
      finray::app::build_photo_fish({.image = file,
                                     .top = size % 4 == 0 ? file : std::filesystem::path{},
                                     .options = {.length = 0.3f,
                                                 .drop_shadow = size % 2 == 1,
                                                 .flukes = size % 3 == 0,
                                                 .flatfish = size % 5 == 0,
                                                 .parts_picture = size % 7 == 0}});
  } catch (const std::runtime_error&) {
    // The expected outcome for most inputs: a message naming the file.
  } catch (const std::invalid_argument&) {
    // A fish that read but cannot be built (a degenerate mesh: validate_mesh).
  }
  return 0;
}
