#include "renderer/image_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "renderer/tonemap.h"

namespace finray::render {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("finray_io_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

Image gradient() {
  Image img = make_image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img.at(x, y) = {float(x) * 0.3f, float(y) * 0.25f, 0.125f};
  return img;
}

TEST(ImageIo, ExrRoundTripsLinearValuesAtHalfPrecision) {
  TempDir dir;
  const Image img = gradient();
  write_exr(dir.path / "a.exr", img);
  const Image back = read_image(dir.path / "a.exr");
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.pixels[i][c], img.pixels[i][c], 1e-3f * (1 + img.pixels[i][c]));
}

TEST(ImageIo, PngIsTonemappedSrgb) {
  TempDir dir;
  const Image img = gradient();
  write_png(dir.path / "a.png", img, 1.0f);
  const Image back = read_image(dir.path / "a.png");  // decoded back to linear
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float encoded = std::round(tonemap(img.pixels[i], 1.0f)[c] * 255) / 255;
      const float linear = encoded <= 0.04045f ? encoded / 12.92f : std::pow((encoded + 0.055f) / 1.055f, 2.4f);
      EXPECT_NEAR(back.pixels[i][c], linear, 1e-4f);
    }
}

TEST(ImageIo, WritesLeaveNoTemporaryAndFailuresNameThePath) {
  TempDir dir;
  write_png(dir.path / "frame.png", gradient());
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "frame.png");
  }
  EXPECT_EQ(files, 1);
  try {
    write_exr(dir.path / "missing" / "frame.exr", gradient());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/frame.exr"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png(dir.path / "x.png", Image{}), std::invalid_argument);
}

TEST(Tonemap, FilmicIsMonotoneAndBounded) {
  float prev = -1;
  for (float x = 0; x < 50; x += 0.01f) {
    const float y = filmic(x);
    EXPECT_GE(y, prev);
    EXPECT_LE(y, 1.0f);
    prev = y;
  }
  EXPECT_EQ(filmic(0), 0.0f);
  EXPECT_NEAR(srgb_encode(1), 1.0f, 1e-6f);
  EXPECT_NEAR(srgb_encode(0.0031308f), 0.0404499f, 1e-5f);
}

}  // namespace
}  // namespace finray::render
