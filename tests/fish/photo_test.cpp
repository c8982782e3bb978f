// The photo fish (fish/photo.h) on photographs with a known answer: a fish
// drawn on backgrounds of every kind, and the shipped barramundi.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "app/scene/photo_source.h"
#include "fish/gltf_model.h"
#include "fish/gltf_writer.h"
#include "fish/photo.h"
#include "test_photos.h"

namespace finray::fish {
namespace {

// A fish facing left: an elliptic body, a triangular dorsal fin, a forked
// caudal fin behind a narrow peduncle; truth[i] says where it is.
struct Drawn {
  PhotoImage image;
  std::vector<std::uint8_t> truth;
};

bool inside_triangle(float px, float py, Vec2f a, Vec2f b, Vec2f c) {
  auto side = [&](Vec2f p, Vec2f q) { return (q.x - p.x) * (py - p.y) - (q.y - p.y) * (px - p.x); };
  const float d1 = side(a, b), d2 = side(b, c), d3 = side(c, a);
  return !((d1 < 0 || d2 < 0 || d3 < 0) && (d1 > 0 || d2 > 0 || d3 > 0));
}

enum class Background { white, dark_noisy_gradient, vignette };

Drawn draw_fish(int w, int h, Background bg, bool facing_right = false, float scale = 1, unsigned seed = 1) {
  Drawn d;
  d.image = {w, h, std::vector<Vec3f>(std::size_t(w) * std::size_t(h)), {}, "drawn fish"};
  d.truth.assign(d.image.rgb.size(), 0);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, 0.02f);
  const float cx = 0.45f * float(w), cy = 0.5f * float(h), a = 0.3f * float(w) * scale, b = 0.09f * float(w) * scale;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float fx = facing_right ? float(w - 1 - x) : float(x), fy = float(y);
      const float ex = (fx - cx) / a, ey = (fy - cy) / b;
      const bool body = ex * ex + ey * ey <= 1;
      const bool peduncle = fx > cx + 0.8f * a && fx < cx + 1.12f * a && std::abs(fy - cy) < 0.22f * b;
      const bool dorsal = inside_triangle(fx, fy, {cx - 0.3f * a, cy - 0.9f * b}, {cx + 0.2f * a, cy - 0.8f * b},
                                          {cx + 0.1f * a, cy - 1.7f * b});
      const bool caudal =
          inside_triangle(fx, fy, {cx + 1.05f * a, cy}, {cx + 1.35f * a, cy - 0.9f * b}, {cx + 1.25f * a, cy}) ||
          inside_triangle(fx, fy, {cx + 1.05f * a, cy}, {cx + 1.35f * a, cy + 0.9f * b}, {cx + 1.25f * a, cy});
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      d.truth[i] = body || peduncle || dorsal || caudal;
      const float u = float(x) / float(w), v = float(y) / float(h);
      Vec3f back;
      if (bg == Background::white) back = {1, 1, 1};
      if (bg == Background::dark_noisy_gradient)
        back = Vec3f{0.02f, 0.03f, 0.05f} * (1 + 2 * u) + Vec3f{1, 1, 1} * noise(rng) * 0.2f;
      if (bg == Background::vignette) {
        const float r2 = (u - 0.5f) * (u - 0.5f) + (v - 0.5f) * (v - 0.5f);
        back = Vec3f{0.7f, 0.72f, 0.75f} * (1 - 1.2f * r2);
      }
      const Vec3f skin = lerp(Vec3f{0.15f, 0.18f, 0.2f}, Vec3f{0.5f, 0.45f, 0.4f}, clamp(0.5f + ey, 0.0f, 1.0f));
      d.image.rgb[i] = body || peduncle ? skin : dorsal || caudal ? Vec3f{0.25f, 0.2f, 0.12f} : back;
    }
  return d;
}

float iou(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) both += a[i] && b[i], either += a[i] || b[i];
  return either ? float(both) / float(either) : 0;
}

std::string error_of(const PhotoImage& image) {
  try {
    cut_out(image);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PhotoCutout, FindsTheFishOnEveryKindOfBackground) {
  for (Background bg : {Background::white, Background::dark_noisy_gradient, Background::vignette}) {
    const Drawn d = draw_fish(640, 320, bg);
    const Cutout c = cut_out(d.image);
    EXPECT_EQ(c.source, Cutout::Source::background);
    EXPECT_GT(iou(c.mask, d.truth), 0.97f) << "background " << int(bg);
  }
}

TEST(PhotoCutout, TakesTheAlphaWhereThereIsOne) {
  Drawn d = draw_fish(400, 200, Background::white);
  for (std::uint8_t t : d.truth) d.image.alpha.push_back(t ? 1.0f : 0.0f);
  for (Vec3f& c : d.image.rgb) c = {0.5f, 0.5f, 0.5f};  // nothing to see but the alpha
  const Cutout c = cut_out(d.image);
  EXPECT_EQ(c.source, Cutout::Source::alpha);
  EXPECT_GT(iou(c.mask, d.truth), 0.99f);
}

TEST(PhotoCutout, BadPhotographsAreErrorsThatSayWhatToDo) {
  PhotoImage plain{300, 200, std::vector<Vec3f>(60000, Vec3f{1, 1, 1}), {}, "plain.png"};
  EXPECT_NE(error_of(plain).find("plain.png: no fish found"), std::string::npos) << error_of(plain);

  const Drawn tiny = draw_fish(400, 200, Background::white, false, 0.12f);
  EXPECT_NE(error_of(tiny.image).find("pixels long"), std::string::npos) << error_of(tiny.image);

  // Two fish side by side.
  const Drawn one = draw_fish(300, 150, Background::white);
  PhotoImage two{600, 150, std::vector<Vec3f>(600 * 150), {}, "two.png"};
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 600; ++x) two.rgb[std::size_t(y * 600 + x)] = one.image.rgb[std::size_t(y * 300 + x % 300)];
  EXPECT_NE(error_of(two).find("two fish"), std::string::npos) << error_of(two);

  // A fish cut by the image's left edge.
  const Drawn whole = draw_fish(400, 200, Background::white);
  PhotoImage cut{300, 200, {}, {}, "cut.png"};
  for (int y = 0; y < 200; ++y)
    for (int x = 100; x < 400; ++x) cut.rgb.push_back(whole.image.rgb[std::size_t(y * 400 + x)]);
  EXPECT_NE(error_of(cut).find("left edge"), std::string::npos) << error_of(cut);

  // A mask of another shape than the photograph.
  PhotoImage mask{100, 100, std::vector<Vec3f>(10000, Vec3f{1, 1, 1}), {}, "mask.png"};
  EXPECT_THROW(make_photo_fish(whole.image, {}, &mask), std::runtime_error);
}

// The files themselves: a truncated JPEG, and a 30,000 x 30,000 image (its
// header alone: refused before a pixel is decoded), each an error naming the file.
TEST(PhotoFile, BadFilesAreErrorsNamingThem) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "finray_photo_files";
  std::filesystem::create_directories(dir);
  auto error_reading = [](const std::filesystem::path& file) {
    try {
      app::read_photo(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::ifstream jpg(std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(jpg)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "truncated.jpg", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
  const std::string truncated = error_reading(dir / "truncated.jpg");
  EXPECT_NE(truncated.find("truncated.jpg"), std::string::npos) << truncated;

  std::ofstream(dir / "huge.ppm", std::ios::binary) << "P6\n30000 30000\n255\n" << std::string(64, '\x80');
  const std::string huge = error_reading(dir / "huge.ppm");
  EXPECT_NE(huge.find("huge.ppm: the image is 30000 x 30000 pixels"), std::string::npos) << huge;
  EXPECT_THROW(app::build_photo_fish({.image = dir / "missing.jpg", .options = {.length = 0.3f}}), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(PhotoFish, BuildsARiggedFishOfTheGivenLengthFacingEitherWay) {
  for (bool right : {false, true}) {
    const Drawn d = draw_fish(800, 400, Background::white, right);
    const PhotoFish f = make_photo_fish(d.image, {.length = 0.5f});
    EXPECT_EQ(f.report.head_right, right);
    validate_mesh(f.model.mesh);
    // The fork is the caudal's trailing edge at the axis: the length given is
    // snout to fork, so the fish (snout to tips) is longer.
    EXPECT_GT(f.model.length, 0.5f);
    EXPECT_LT(f.model.length, 0.56f);
    bool caudal = false, dorsal = false;
    for (const PhotoFin& fin : f.report.fins)
      caudal |= fin.kind == FinKind::caudal, dorsal |= fin.kind == FinKind::dorsal;
    EXPECT_TRUE(caudal && dorsal);
    // Every fin rigged: the caudal, the dorsal and the two added pectorals at
    // least (the belly's outline behind the shoulder may read as an anal
    // fin: docs/photo.md, what it does not do yet).
    EXPECT_GE(f.model.fins.size(), 4u);
    for (const FinAxis& a : f.model.fins) EXPECT_FALSE(a.vertices.empty()) << a.part;
    EXPECT_EQ(f.model.mesh.uvs.size(), f.model.mesh.positions.size());
  }
}

TEST(PhotoFish, AModelFileWrittenFromItRigsTheSameWhenReadBack) {
  const Drawn d = draw_fish(600, 300, Background::white);
  const PhotoFish f = make_photo_fish(d.image, {.length = 0.4f});
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "finray_photo_fish.glb";
  GltfAnimation anim{.mesh = f.model.mesh,
                     .materials = f.model.materials,
                     .positions = {f.model.mesh.positions},
                     .normals = {f.model.mesh.normals},
                     .times = {0},
                     .fins = f.model.fins};
  write_gltf(file, anim);
  const GltfFish back = load_gltf_fish(file);
  ASSERT_EQ(back.model.fins.size(), f.model.fins.size());
  for (std::size_t i = 0; i < f.model.fins.size(); ++i) {
    EXPECT_EQ(back.model.fins[i].part, f.model.fins[i].part);
    EXPECT_EQ(back.model.fins[i].kind, f.model.fins[i].kind);
    EXPECT_EQ(back.model.fins[i].vertices.size(), f.model.fins[i].vertices.size());
  }
  EXPECT_NEAR(back.model.length, f.model.length, 0.01f * f.model.length);
  std::filesystem::remove(file);
}

// The eye is found at its size whatever the margin about the fish: with
// more white about it the photograph is scaled down further for the search,
// and at 300 pixels more each side the pupil is 3.75 working pixels across,
// where discs of whole pixels found 0.63 of it.
TEST(PhotoFish, TheEyeIsFoundAtItsSizeWhateverTheMargin) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  const PhotoImage photo = app::read_photo(jpg);
  const PhotoReport alone = make_photo_fish(photo, {.length = 0.6f}).report;
  ASSERT_TRUE(alone.eye_found);
  for (int margin : {100, 200, 300, 450}) {
    PhotoImage wide{photo.width + 2 * margin, photo.height + 800, {}, {}, "wide.jpg"};
    wide.rgb.assign(std::size_t(wide.width) * std::size_t(wide.height), Vec3f{1, 1, 1});
    for (int y = 0; y < photo.height; ++y)
      for (int x = 0; x < photo.width; ++x)
        wide.rgb[std::size_t(y + 400) * std::size_t(wide.width) + std::size_t(x + margin)] =
            photo.rgb[std::size_t(y) * std::size_t(photo.width) + std::size_t(x)];
    const PhotoReport r = make_photo_fish(wide, {.length = 0.6f}).report;
    ASSERT_TRUE(r.eye_found) << "margin " << margin;
    EXPECT_NEAR(r.eye_radius, alone.eye_radius, 0.1f * alone.eye_radius) << "margin " << margin;
    EXPECT_NEAR(r.eye.x - float(margin), alone.eye.x, 0.25f * alone.eye_radius) << "margin " << margin;
    EXPECT_NEAR(r.eye.y - 400, alone.eye.y, 0.25f * alone.eye_radius) << "margin " << margin;
  }
}

// A soft drop shadow, as catalogue photographs have, is the background
// darkened. Said to be there (drop_shadow), it is not cut out with the fish
// (it is by default: the silhouette swells into it). Neither is a pale fin
// on a pale background, nearly its grey, taken for one.
TEST(PhotoCutout, ASoftDropShadowSaidToBeThereIsNotTheFish) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  const PhotoImage original = app::read_photo(jpg);
  PhotoImage photo{original.width, original.height + 200, {}, {}, "shadowed.jpg"};  // room below for the shadow
  photo.rgb.assign(std::size_t(photo.width) * std::size_t(photo.height), Vec3f{1, 1, 1});
  std::copy(original.rgb.begin(), original.rgb.end(), photo.rgb.begin() + std::ptrdiff_t(100 * photo.width));
  const Cutout white = cut_out(photo);
  for (const float darkening : {0.45f, 0.6f}) {
    PhotoImage shadowed = photo;
    testing::put_drop_shadow(shadowed, white, 0, 30, 7, darkening);  // 30 px down, blurred by about 10 px
    const float taken = iou(cut_out(shadowed, nullptr, true).mask, white.mask),
                left = iou(cut_out(shadowed).mask, white.mask);
    std::printf("darkening %.2f: IoU against the fish on white %.4f, %.4f with the shadow left in\n", darkening, taken,
                left);
    EXPECT_GT(taken, 0.99f) << "darkening " << darkening;
    EXPECT_LT(left, 0.95f) << "darkening " << darkening;
  }
  PhotoImage grey = photo;
  testing::put_on_light_gradient(grey, white);
  EXPECT_GT(iou(cut_out(grey, nullptr, true).mask, white.mask), 0.99f);
}

TEST(PhotoFish, TheBarramundiPhotographAndTheSameOnADarkNoisyGradient) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  PhotoImage photo = app::read_photo(jpg);
  const PhotoFish white = make_photo_fish(photo, {.length = 0.6f});
  EXPECT_FALSE(white.report.head_right);
  EXPECT_TRUE(white.report.eye_found);
  // The same fish composited on a dark, noisy gradient by its own mask.
  const Cutout cut = cut_out(photo);
  testing::put_on_dark_gradient(photo, cut);
  const Cutout dark = cut_out(photo);
  EXPECT_GT(iou(dark.mask, cut.mask), 0.97f);
  const PhotoFish on_dark = make_photo_fish(photo, {.length = 0.6f});
  EXPECT_NEAR(on_dark.model.length, white.model.length, 0.01f * white.model.length);
  EXPECT_EQ(on_dark.report.fins.size(), white.report.fins.size());
}

// The fins of two photographs of one fish, kind by kind, each within 15 %.
void expect_same_fins(const PhotoFish& a, const PhotoFish& b) {
  ASSERT_EQ(b.report.fins.size(), a.report.fins.size());
  for (std::size_t i = 0; i < a.report.fins.size(); ++i) {
    const PhotoFin &f = a.report.fins[i], &g = b.report.fins[i];
    SCOPED_TRACE(f.part);
    EXPECT_EQ(g.part, f.part);
    EXPECT_NEAR(g.area, f.area, 0.15f * f.area);
  }
}

// The barramundi's anal fin turns the belly's outline by 30.0 degrees over
// the corner's window, its threshold: mirrored, or with 200 px more white
// about it, its photograph gave an anal fin of 26 cm2 against 58, its broad
// part left in the body. A corner rounded over that window turns by as much
// over a wider one.
TEST(PhotoFish, TheBarramundiMirroredOrWithAWiderMarginHasTheSameFins) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  const PhotoImage as_shipped = app::read_photo(jpg);
  const PhotoFish original = make_photo_fish(as_shipped, {.length = 0.6f});
  for (int margin : {0, 200}) {
    const PhotoImage photo = testing::with_margin(as_shipped, margin);
    PhotoImage mirrored = photo;
    for (int y = 0; y < photo.height; ++y)
      for (int x = 0; x < photo.width; ++x)
        mirrored.rgb[std::size_t(y) * std::size_t(photo.width) + std::size_t(x)] =
            photo.rgb[std::size_t(y) * std::size_t(photo.width) + std::size_t(photo.width - 1 - x)];
    SCOPED_TRACE("margin " + std::to_string(margin));
    if (margin > 0) expect_same_fins(original, make_photo_fish(photo, {.length = 0.6f}));
    const PhotoFish flipped = make_photo_fish(mirrored, {.length = 0.6f});
    EXPECT_TRUE(flipped.report.head_right);
    expect_same_fins(original, flipped);
  }
}

// On a grey gradient the barramundi's throat and gill line come within the
// cut-out's thresholds of the grey in places: the background used to reach
// into the fish by channels along them and bite the throat away, and the
// fins came out wrong (a pelvic fin 8 times its size). The same fins as on
// white, each within 15 %.
TEST(PhotoFish, TheBarramundiOnAGreyGradientTheColoursOfItsThroatComeNearIsCutOutWhole) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  PhotoImage photo = testing::with_margin(app::read_photo(jpg), 300);
  const PhotoFish white = make_photo_fish(photo, {.length = 0.6f});
  testing::put_on_grey_gradient(photo, cut_out(photo));
  expect_same_fins(white, make_photo_fish(photo, {.length = 0.6f}));
}

// The barramundi's spiny dorsal runs into its soft one by a notch. With 75
// or 100 px of white about it, or on the grey gradient as shipped, a notch
// between its last spines passed for the back showing again: the spiny
// dorsal ended there, the last spines stayed in the body as a hump on the
// back, and the dorsal came out as 11 and 28 cm2 against 52. Their gap's
// outline stands off the back's curve: the two are one fin (or, where the
// notch before the soft dorsal reaches the back, two whose areas sum to it).
TEST(PhotoFish, TheBarramundisSpinyDorsalKeepsItsLastSpinesWhateverTheMargin) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  const PhotoImage shipped = app::read_photo(jpg);
  auto dorsal_area = [](const PhotoImage& photo) {
    float sum = 0;
    for (const PhotoFin& fin : make_photo_fish(photo, {.length = 0.45f}).report.fins)
      if (fin.part.starts_with("dorsal_fin")) sum += fin.area;
    return sum;
  };
  const float as_shipped = dorsal_area(shipped);
  for (int margin : {75, 100}) {
    SCOPED_TRACE("margin " + std::to_string(margin));
    EXPECT_NEAR(dorsal_area(testing::with_margin(shipped, margin)), as_shipped, 0.05f * as_shipped);
  }
  PhotoImage grey = shipped;
  testing::put_on_grey_gradient(grey, cut_out(shipped));
  EXPECT_NEAR(dorsal_area(grey), as_shipped, 0.05f * as_shipped);
}

// The parts picture shows each fin found where it is, in its colour: each
// colour's share of the picture's fin texels is its fin's share of the fins'
// area, and the body, as photographed, is the rest of the fish.
TEST(PhotoFish, ThePartsPictureShowsEachFinFoundInItsColour) {
  const std::filesystem::path jpg = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg";
  const PhotoImage shipped = app::read_photo(jpg);
  EXPECT_TRUE(make_photo_fish(shipped, {.length = 0.45f}).parts.rgb.empty());
  const PhotoFish f = make_photo_fish(shipped, {.length = 0.45f, .parts_picture = true});
  ASSERT_EQ(f.parts.width, f.texture.width);
  ASSERT_EQ(f.parts.height, f.texture.height);
  std::vector<double> area;
  for (const PhotoFin& fin : f.report.fins)
    if (!fin.added) {
      EXPECT_EQ(fin.colour, int(area.size())) << fin.part;
      area.push_back(fin.area);
    }
  ASSERT_EQ(area.size(), 4u);  // caudal, dorsal, anal, pelvic
  std::vector<double> texels(area.size(), 0);
  std::size_t body = 0;
  for (std::size_t i = 0; i < f.parts.rgb.size(); ++i) {
    bool fin = false;
    for (std::size_t n = 0; n < area.size(); ++n)
      if (f.parts.rgb[i] == kPhotoPartColours[n].rgb) texels[n] += 1, fin = true;
    body += !fin && f.texture.alpha[i] > 0.5f;
  }
  double all_area = 0, all_texels = 0;
  for (std::size_t n = 0; n < area.size(); ++n) all_area += area[n], all_texels += texels[n];
  for (std::size_t n = 0; n < area.size(); ++n) {
    SCOPED_TRACE(f.report.fins[n].part);
    EXPECT_NEAR(texels[n] / all_texels, area[n] / all_area, 0.01);
  }
  EXPECT_GT(double(body), 2 * all_texels);
}

}  // namespace
}  // namespace finray::fish
