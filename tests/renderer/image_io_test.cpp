#include "renderer/image_io.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <set>

#include "renderer/tonemap.h"

namespace finray::render {
namespace {

namespace fs = std::filesystem;

using test_support::TempDir;

Image gradient() {
  Image img = make_image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img.at(x, y) = {float(x) * 0.3f, float(y) * 0.25f, 0.125f};
  return img;
}

TEST(ImageIo, ExrRoundTripsLinearValuesAtHalfPrecision) {
  TempDir dir("io");
  const Image img = gradient();
  write_exr(dir.path / "a.exr", img);
  const Image back = read_image(dir.path / "a.exr");
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back.pixels[i][c], img.pixels[i][c], 1e-3f * (1 + img.pixels[i][c]));
}

TEST(ImageIo, PngIsTonemappedSrgb) {
  TempDir dir("io");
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
  TempDir dir("io");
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

TEST(ImageIo, SixteenBitPngKeepsFinerSteps) {
  TempDir dir("io");
  Image img = make_image(256, 1);
  for (int x = 0; x < 256; ++x) img.at(x, 0) = Vec3f{1, 1, 1} * (0.05f + 0.0001f * float(x));
  write_png(dir.path / "a.png", img, 0, 16);
  const Image back = read_image(dir.path / "a.png");
  std::set<float> levels;
  for (const Vec3f& p : back.pixels) levels.insert(p.x);
  EXPECT_GT(levels.size(), 200u);  // 8 bits would hold this ramp in a handful of levels
  EXPECT_THROW(write_png(dir.path / "b.png", img, 0, 12), std::invalid_argument);
}

// A texture's alpha is straight (PNG, glTF): its colours read back as they
// were written wherever the alpha falls, not darkened by it (a photo fish's
// texture, whose alpha is its outline, streaked the back of the fish
// loaded from its .glb where they were).
TEST(ImageIo, ATexturesColoursReadBackUnderAnyAlpha) {
  TempDir dir("io");
  const Image img = gradient();
  std::vector<float> alpha(img.pixels.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = float(i % 5) / 4;  // 0, 1/4 .. 1
  write_texture_png(dir.path / "a.png", img, alpha);
  std::optional<Image> back_alpha;
  const Image back = read_image(dir.path / "a.png", false, &back_alpha);
  ASSERT_TRUE(back_alpha);
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    EXPECT_NEAR(back_alpha->pixels[i].x, alpha[i], 1.0f / 255);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(back.pixels[i][c], std::min(img.pixels[i][c], 1.0f), 0.01f * (0.1f + img.pixels[i][c])) << i;
  }
}

TEST(ImageIo, LayeredExrHasEveryLayerNamedWithItsValuesAndHeader) {
  TempDir dir("io");
  const Image beauty = gradient();
  const std::size_t n = beauty.pixels.size();
  Layers layers{std::vector<float>(n, 0.5f),
                gradient(),
                make_image(7, 5),
                std::vector<float>(n, 2.25f),
                std::vector<float>(n, 3.0f),
                {},
                std::vector<float>(n, 0.75f)};
  for (Vec3f& v : layers.normal.pixels) v = {0, 0, 1};
  layers.depth[3] = 123456.5f;  // full float: half would round it
  write_exr_layers(dir.path / "f.exr", beauty, layers, {{"finray:spp", 64}, {"finray:parts", std::string("0=body")}});
  const ImageChannels c = read_channels(dir.path / "f.exr");
  for (const char* name :
       {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y", "N.Z", "Z", "id", "sun"})
    ASSERT_GE(c.find(name), 0) << name;
  EXPECT_LT(c.find("spp"), 0);  // no adaptive sampling, no spp layer
  EXPECT_EQ(c.at(1, 1, c.find("sun")), 0.75f);
  EXPECT_NEAR(c.at(2, 1, c.find("G")), beauty.at(2, 1).y, 1e-3f);
  EXPECT_EQ(c.at(0, 0, c.find("A")), 0.5f);
  EXPECT_EQ(c.at(0, 0, c.find("N.Z")), 1.0f);
  EXPECT_EQ(c.at(3, 0, c.find("Z")), 123456.5f);
  EXPECT_EQ(c.at(4, 4, c.find("id")), 3.0f);
  auto attribute = [&](const std::string& key) {
    for (const auto& [k, v] : c.attributes)
      if (k == key) return v;
    return std::string("(missing)");
  };
  EXPECT_EQ(attribute("finray:spp"), "64");
  EXPECT_EQ(attribute("finray:parts"), "0=body");
  layers.part.pop_back();
  EXPECT_THROW(write_exr_layers(dir.path / "g.exr", beauty, layers, {}), std::invalid_argument);
}

// A texture larger than asked is box-filtered down by a whole factor as it
// is read, in linear light, and says what it was; its alpha comes along.
TEST(ImageIo, ALargeImageIsReadDownToTheSizeAsked) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "finray_large.png";
  // 9,000 x 60: columns alternately black and white in threes, opaque.
  Image im = make_image(9000, 60);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) im.at(x, y) = (x / 3) % 2 ? Vec3f{1, 1, 1} : Vec3f{0, 0, 0};
  write_texture_png(file, im, std::vector<float>(im.pixels.size(), 1.0f));
  ImageNotes notes;
  std::optional<Image> alpha;
  const Image small = read_image(file, false, &alpha, &notes, 4096);
  EXPECT_EQ(notes.file_width, 9000);
  EXPECT_EQ(notes.file_height, 60);
  EXPECT_TRUE(notes.damage.empty()) << notes.damage;
  // ceil(9000 / 4096) = 3: 3,000 x 20, each texel one column of three, black or white.
  ASSERT_EQ(small.width, 3000);
  ASSERT_EQ(small.height, 20);
  EXPECT_NEAR(small.at(0, 0).x, 0.0f, 1e-6f);
  EXPECT_NEAR(small.at(1, 5).y, 1.0f, 1e-6f);
  ASSERT_TRUE(alpha);
  EXPECT_NEAR(alpha->at(7, 7).x, 1.0f, 1e-6f);
  // A factor that straddles black and white averages them in linear light: 0.5, not sRGB's 0.21.
  const Image halves = read_image(file, false, nullptr, nullptr, 2250);  // factor 4
  EXPECT_NEAR(halves.at(1, 0).x, 0.5f, 1e-3f);                           // columns 4-7: two white, two black
  // Under the size asked, it is read whole, as it always was.
  EXPECT_EQ(read_image(file, false, nullptr, nullptr, 9000).width, 9000);
  std::filesystem::remove(file);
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
