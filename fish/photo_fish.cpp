// The photo fish (fish/photo.h): the photograph brought into the canonical
// frame (level, facing left, cropped), its silhouette split
// (photo_silhouette.h), then the body, the eyes and the fins built in
// body-plan space (fish/procedural.h) and moved into fish space.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fish/fins.h"
#include "fish/photo.h"
#include "fish/photo_eye.h"
#include "fish/photo_fin_base.h"
#include "fish/photo_parts.h"
#include "fish/photo_silhouette.h"
#include "fish/procedural.h"
#include "fish/skin.h"

namespace finray::fish {
namespace {

constexpr int kWorkPixels = 1280;        // the silhouette is found at most this many pixels across
constexpr float kLevelDeg = 0.3f;        // a tilt under this is left alone
constexpr float kResplitDeg = 0.05f;     // the axis' level turning the fish by less is not split again
constexpr float kEyeFacingRatio = 1.5f;  // an eye at the other end this much darker turns the fish
constexpr float kMaxTiltDeg = 25;        // past this, the photograph is not a side view of a level fish
constexpr float kAxisLead = 0.02f;       // the body axis starts this far in front of the snout, as the species'

// The photograph's pixels to the canonical frame's: turned level, the head
// to the left, cropped to the fish with a margin.
struct Frame {
  cv::Matx23d to_canonical;  // from the working image's pixels
  cv::Size size;
};

cv::Point2f apply(const cv::Matx23d& m, double x, double y) {
  return {float(m(0, 0) * x + m(0, 1) * y + m(0, 2)), float(m(1, 0) * x + m(1, 1) * y + m(1, 2))};
}

cv::Matx23d compose(const cv::Matx23d& a, const cv::Matx23d& b) {  // a after b
  const cv::Matx33d A(a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2), 0, 0, 1);
  const cv::Matx33d B(b(0, 0), b(0, 1), b(0, 2), b(1, 0), b(1, 1), b(1, 2), 0, 0, 1);
  const cv::Matx33d C = A * B;
  return {C(0, 0), C(0, 1), C(0, 2), C(1, 0), C(1, 1), C(1, 2)};
}

cv::Mat1b warp_mask(const cv::Mat1b& mask, const cv::Matx23d& m, cv::Size size) {
  cv::Mat1f soft, in;
  mask.convertTo(in, CV_32F);
  cv::warpAffine(in, soft, m, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  return soft > 0.5f;
}

Frame make_frame(const cv::Mat1b& mask, float tilt_deg, bool flip) {
  const cv::Moments mo = cv::moments(mask, true);
  const cv::Point2f centre(float(mo.m10 / mo.m00), float(mo.m01 / mo.m00));
  // Level: turned by the tilt (OpenCV's angle is counter-clockwise as seen, about the centre).
  cv::Matx23d turn = cv::getRotationMatrix2D(centre, -double(tilt_deg), 1.0);
  const double diagonal = std::hypot(double(mask.cols), double(mask.rows));
  turn(0, 2) += diagonal / 2 - centre.x, turn(1, 2) += diagonal / 2 - centre.y;
  const cv::Size big(int(diagonal) + 1, int(diagonal) + 1);
  const cv::Rect box = cv::boundingRect(warp_mask(mask, turn, big));
  const int margin = 4 + int(0.04f * float(std::max(box.width, box.height)));
  cv::Matx23d crop(1, 0, double(margin - box.x), 0, 1, double(margin - box.y));
  Frame f{compose(crop, turn), {box.width + 2 * margin, box.height + 2 * margin}};
  if (flip) f.to_canonical = compose(cv::Matx23d(-1, 0, double(f.size.width), 0, 1, 0), f.to_canonical);
  return f;
}

// The angle (degrees, counter-clockwise as seen in the working image) of the
// line from the snout's tip to the peduncle's middle.
float axis_tilt_deg(const Silhouette& s, const Frame& frame) {
  cv::Matx23d back;
  cv::invertAffineTransform(frame.to_canonical, back);
  const cv::Point2f snout = apply(back, s.snout, s.centre(float(s.snout))),
                    peduncle = apply(back, s.peduncle, s.centre(float(s.peduncle)));
  double deg = std::atan2(-(peduncle.y - snout.y), peduncle.x - snout.x) * 180 / CV_PI;
  while (deg > 90) deg -= 180;
  while (deg <= -90) deg += 180;
  return float(deg);
}

// The silhouette of `mask` (the working image's), levelled and facing left.
struct Canonical {
  Frame frame;
  Silhouette s;
  bool head_right = false;
  float tilt = 0;
};
// The photograph's lightness (sRGB-encoded luminance) in the canonical frame.
cv::Mat1f canonical_lightness(const PhotoImage& work, const Frame& frame) {
  cv::Mat3f rgb;
  cv::warpAffine(to_mat(work), rgb, frame.to_canonical, frame.size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat1f lum(rgb.size());
  for (int i = 0; i < int(rgb.total()); ++i)
    lum(i) = std::pow(std::max(luminance({rgb(i)[0], rgb(i)[1], rgb(i)[2]}), 0.0f), 1 / 2.2f);
  return lum;
}

// The fish's silhouette in its canonical frame, split, with the photograph
// (`photo`, the working image) where its outline cannot say (a flatfish's
// fringes' bases, an eel's body's end).
Canonical canonical_silhouette(const cv::Mat1b& mask, const PhotoImage& photo, bool flatfish, View view, HeadSide head,
                               const std::string& name, std::vector<std::string>& warnings) {
  Canonical c;
  auto split = [&](const cv::Mat1b& level) {
    const PhotoGradients g([&] { return canonical_lightness(photo, c.frame); });
    return split_silhouette(level, view, &g, flatfish);
  };
  c.tilt = body_tilt_deg(mask);
  if (std::abs(c.tilt) > kMaxTiltDeg) {
    char m[200];
    std::snprintf(m, sizeof m,
                  ": the fish's body is %.0f degrees from level; it is taken as it lies (a side view "
                  "of a level fish is expected: turn the photograph)",
                  double(c.tilt));
    warnings.push_back(name + m);
    c.tilt = 0;
  }
  if (std::abs(c.tilt) < kLevelDeg) c.tilt = 0;
  c.frame = make_frame(mask, c.tilt, false);
  cv::Mat1b level = warp_mask(mask, c.frame.to_canonical, c.frame.size) / 255;
  c.head_right = head == HeadSide::right || (head == HeadSide::found && head_on_right(level));
  if (c.head_right) {
    c.frame = make_frame(mask, c.tilt, true);
    level = warp_mask(mask, c.frame.to_canonical, c.frame.size) / 255;
  }
  c.s = split(level);
  // The body's principal axis is only near its axis (a humped back, a deep
  // head tilt it): the axis runs from the snout's tip to the peduncle's
  // middle, as a standard length is measured. Level by that.
  const float axis = axis_tilt_deg(c.s, c.frame), levelled = std::abs(axis) < kLevelDeg ? 0 : axis;
  if (std::abs(axis) <= kMaxTiltDeg && std::abs(levelled - c.tilt) > kResplitDeg) {
    c.tilt = levelled;
    c.frame = make_frame(mask, c.tilt, c.head_right);
    c.s = split(warp_mask(mask, c.frame.to_canonical, c.frame.size) / 255);
  }
  return c;
}

cv::Mat1b mask_of(const Cutout& cut) {
  return cv::Mat1b(cut.height, cut.width, const_cast<std::uint8_t*>(cut.mask.data())).clone();
}

PhotoImage scaled(const PhotoImage& p, cv::Size size) {
  if (size.width == p.width && size.height == p.height) return p;
  PhotoImage out{size.width, size.height, {}, {}, p.name};
  cv::Mat3f rgb;
  cv::resize(to_mat(p), rgb, size, 0, 0, cv::INTER_AREA);
  out.rgb.assign(reinterpret_cast<const Vec3f*>(rgb.data), reinterpret_cast<const Vec3f*>(rgb.data) + rgb.total());
  if (!p.alpha.empty()) {
    cv::Mat1f a;
    cv::resize(cv::Mat1f(p.height, p.width, const_cast<float*>(p.alpha.data())), a, size, 0, 0, cv::INTER_AREA);
    out.alpha.assign(a.begin(), a.end());
  }
  return out;
}

// Pixel centres of an image scaled by s: x' = (x + 0.5) s - 0.5.
cv::Matx23d scaling(double s) { return {s, 0, 0.5 * s - 0.5, 0, s, 0.5 * s - 0.5}; }

// Colours past `known` filled from inside it (push-pull: the pyramid of the
// known colours' averages, read back from the coarsest level), so that
// filtering at the outline never mixes in the background.
void bleed(cv::Mat3f& rgb, const cv::Mat1b& known) {
  std::vector<cv::Mat3f> colour{cv::Mat3f(rgb.size(), cv::Vec3f())};
  std::vector<cv::Mat1f> weight;
  known.convertTo(weight.emplace_back(), CV_32F);
  rgb.copyTo(colour[0], known);
  while (colour.back().cols > 1 || colour.back().rows > 1) {
    const cv::Size half((colour.back().cols + 1) / 2, (colour.back().rows + 1) / 2);
    cv::Mat3f c;
    cv::Mat1f w;
    cv::resize(colour.back(), c, half, 0, 0, cv::INTER_AREA);
    cv::resize(weight.back(), w, half, 0, 0, cv::INTER_AREA);
    colour.push_back(c), weight.push_back(w);
  }
  cv::Mat3f filled;
  const double total = std::max(1e-12, cv::sum(weight.back())[0]);
  const cv::Scalar mean = cv::sum(colour.back()) / total;
  filled = cv::Mat3f(colour.back().size(), cv::Vec3f(float(mean[0]), float(mean[1]), float(mean[2])));
  for (int level = int(colour.size()) - 1; level >= 0; --level) {
    cv::Mat3f up;
    cv::resize(filled, up, colour[std::size_t(level)].size(), 0, 0, cv::INTER_LINEAR);
    const cv::Mat3f& c = colour[std::size_t(level)];
    const cv::Mat1f& w = weight[std::size_t(level)];
    filled = cv::Mat3f(c.size());
    for (int i = 0; i < int(c.total()); ++i) {
      const float wi = std::min(w(i), 1.0f);
      filled(i) = wi > 1e-6f ? c(i) / std::max(w(i), 1e-6f) * wi + up(i) * (1 - wi) : up(i);
    }
  }
  filled.copyTo(rgb, 1 - known);
}

// The texture: the photograph in the canonical frame at `k` texels a
// canonical pixel, bled past the outline; its alpha the silhouette.
PhotoTexture make_texture(const PhotoImage& side, double work_scale, const Frame& frame, const cv::Mat1b& fish,
                          double k) {
  const cv::Size size(std::max(1, int(std::lround(frame.size.width * k))),
                      std::max(1, int(std::lround(frame.size.height * k))));
  cv::Mat3f src = to_mat(side);
  double src_scale = 1;  // of the photograph, before the warp
  if (k * work_scale < 0.7) {
    cv::resize(src.clone(), src, {}, k * work_scale, k * work_scale, cv::INTER_AREA);
    src_scale = double(src.cols) / double(side.width);
  }
  const cv::Matx23d to_texture = compose(scaling(k), compose(frame.to_canonical, scaling(work_scale / src_scale)));
  cv::Mat3f rgb;
  cv::warpAffine(src, rgb, to_texture, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Mat1f alpha;
  fish.convertTo(alpha, CV_32F);
  cv::resize(alpha.clone(), alpha, size, 0, 0, cv::INTER_LINEAR);
  const cv::Mat1b inside = alpha > 0.5f;
  cv::Mat1b core;
  cv::erode(inside, core, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  bleed(rgb, core / 255);
  PhotoTexture t{size.width, size.height, {}, {}};
  t.rgb.assign(reinterpret_cast<const Vec3f*>(rgb.data), reinterpret_cast<const Vec3f*>(rgb.data) + rgb.total());
  t.alpha.assign(alpha.begin(), alpha.end());
  return t;
}

// The photograph's colours are the fish's own: the skin a wet satin under a
// thin coat, the fins passing light in their own colour (`fins`, the mean
// of the fins photographed: a dark fin stays dark against the light).
std::vector<Material> photo_materials(Vec3f fins) {
  std::vector<Material> m = fish_materials(0.5f, 0.3f, 0.25f);
  m[kSkin].coat_roughness = 0.3f;
  m[kFin].transmission_color = min(fins * 2.0f, Vec3f{1, 1, 1});
  m[kFin].alpha_mode = AlphaMode::mask;
  Material added = m[kFin];
  added.name = "added_fin";
  added.alpha_mode = AlphaMode::opaque;
  return {m[kSkin], m[kFin], added, m[kCornea]};
}

// The eye's centre (canonical pixels) and radius: given, found, or where a fish's usually is.
struct EyePlace {
  cv::Point2f centre;
  float radius = 0;
  bool found = false;
};
EyePlace place_eye(const Canonical& c, const std::optional<EyeFound>& found, const PhotoOptions& o, double ws) {
  const Silhouette& s = c.s;
  // Not given nor found: 0.07 of the body's depth (a tuna's eye, fish/tuna.cpp).
  const float given_radius = o.eye_radius ? float(*o.eye_radius * ws) : 0.0f;  // 0: none
  const float placed_radius = given_radius > 0 ? given_radius : 0.07f * s.greatest_depth();
  if (o.eye)  // pixel indices to the canonical frame's continuous coordinates
    return {apply(compose(c.frame.to_canonical, scaling(ws)), o.eye->x, o.eye->y) + cv::Point2f(0.5f, 0.5f),
            placed_radius};
  if (found) return {found->centre, given_radius > 0 ? given_radius : found->radius / kPupilShare, true};
  const float x = float(s.snout) + 0.25f * s.greatest_depth();
  return {{x, s.centre(x) - 0.3f * s.half_depth(x)}, placed_radius};
}

// The photograph at the working resolution, and its fish's canonical silhouette.
struct WorkSilhouette {
  double scale = 1;  // working pixels per photograph pixel
  PhotoImage image;
  Cutout cut;
  Canonical canonical;
  std::optional<EyeFound> eye;         // a side view's, in the canonical frame
  std::optional<EyeFound> second_eye;  // a flatfish's other eye, on the same flank
  bool flatfish = false;               // its fringes' bases read from the image (PhotoOptions::flatfish)
};
// The same cut-out's silhouette facing the other way (its warnings were said the first time).
Canonical facing_the_other_way(const WorkSilhouette& w, View view, const std::string& name) {
  std::vector<std::string> again;
  return canonical_silhouette(mask_of(w.cut), w.image, w.flatfish, view,
                              w.canonical.head_right ? HeadSide::left : HeadSide::right, name, again);
}

WorkSilhouette work_silhouette(const PhotoImage& photo, const PhotoImage* mask, View view, HeadSide head,
                               bool drop_shadow, bool flatfish, std::vector<std::string>& warnings) {
  WorkSilhouette w;
  w.flatfish = flatfish;
  w.scale = std::min(1.0, double(kWorkPixels) / double(std::max(photo.width, photo.height)));
  const cv::Size size(std::max(1, int(std::lround(photo.width * w.scale))),
                      std::max(1, int(std::lround(photo.height * w.scale))));
  w.image = scaled(photo, size);
  std::optional<PhotoImage> work_mask;
  if (mask) {
    const double aspect = double(photo.width) / photo.height, mask_aspect = double(mask->width) / mask->height;
    if (std::abs(mask_aspect / aspect - 1) > 0.01)
      throw std::runtime_error(mask->name + ": the mask is " + std::to_string(mask->width) + " x " +
                               std::to_string(mask->height) + " pixels, the photograph " + photo.name + " " +
                               std::to_string(photo.width) + " x " + std::to_string(photo.height) +
                               ": give a mask of the photograph's size (white where the fish is)");
    if (mask->width != photo.width || mask->height != photo.height)
      warnings.push_back(mask->name + ": the mask is resized to the photograph's size");
    work_mask = scaled(*mask, size);
  }
  w.cut = cut_out(w.image, work_mask ? &*work_mask : nullptr, drop_shadow);
  warnings.insert(warnings.end(), w.cut.warnings.begin(), w.cut.warnings.end());
  w.canonical = canonical_silhouette(mask_of(w.cut), w.image, flatfish, view, head, photo.name, warnings);
  cv::Mat1f lum;  // the canonical frame's lightness, for the eyes
  if (view == View::side) lum = canonical_lightness(w.image, w.canonical.frame), w.eye = find_eye(lum, w.canonical.s);
  // Where fins run the body's length (an eel's) the thin parts may tell the
  // facing wrong: an eye found at the other end, clearly darker, tells better.
  if (view == View::side && head == HeadSide::found) {
    Canonical other = facing_the_other_way(w, view, photo.name);
    // Beside a clear eye here, only a clear one there could turn the fish.
    cv::Mat1f there_lum = canonical_lightness(w.image, other.frame);
    std::optional<EyeFound> there =
        w.eye && w.eye->score >= kEyeClear ? eye_on_the_flank(there_lum, other.s) : find_eye(there_lum, other.s);
    if (there && (!w.eye || there->score > kEyeFacingRatio * w.eye->score))
      w.canonical = std::move(other), w.eye = there, lum = std::move(there_lum);
  }
  if (flatfish && w.eye) w.second_eye = second_eye(lum, w.canonical.s, *w.eye);
  return w;
}

// The eyes, one each side: an eyeball painted with the photograph, just
// proud of the flank, under a clear cornea. A flatfish's both on its eyed
// (photographed, +z) flank: `eye` and, where found, `second`; none on its blind side.
void add_eyes(Mesh& mesh, const BodyPlan& plan, const PlanSpace& space, const EyePlace& eye,
              const std::optional<EyePlace>& second, bool flatfish) {
  auto add = [&](const std::string& name, const EyePlace& at, float sd) {
    const Vec3f e = space.to_plan(at.centre.x, at.centre.y);
    const float r = at.radius / space.length;
    const auto part = std::uint32_t(mesh.parts.size());
    mesh.parts.push_back({name, kPhotoSkin});
    mesh.parts.push_back({name + "_cornea", kPhotoCornea});
    const Vec3f centre = {e.x, e.y, sd * (surface_z(plan, e.x, e.y) - 0.7f * r)};
    append_geometry(mesh, make_eye_at(part, centre, r, normalize(Vec3f{-0.15f, 0, sd}), 16, {1, 1, 1}));
  };
  add("eye_left", eye, 1);
  if (!flatfish) add("eye_right", eye, -1);
  else if (second) add("eye_right", *second, 1);
}

// A flatfish laid on its blind side: turned a quarter about its axis so that
// the photographed flank (+z) faces up, its dorsal and anal fringes level.
// Its up is then that flank, so a dorsoventral gait undulates it as a
// flatfish swims.
void lay_flat(FishModel& model) {
  auto turn = [](Vec3f v) { return Vec3f{v.x, v.z, -v.y}; };
  for (Vec3f& p : model.mesh.positions) p = turn(p);
  for (Vec3f& n : model.mesh.normals) n = turn(n);
  model.axis_start = turn(model.axis_start), model.axis_end = turn(model.axis_end);
  for (FinAxis& f : model.fins)
    f.root = turn(f.root), f.tip = turn(f.tip), f.reference = turn(f.reference), f.hinge = turn(f.hinge);
}

// Into fish space, `metres` long; the uvs the canonical frame's (`size`).
void place_photo_fish(FishModel& model, const PlanSpace& space, cv::Size size, float metres) {
  to_fish_space(model, metres, kAxisLead);
  Mesh& mesh = model.mesh;
  mesh.uvs.clear();
  for (const Vec3f& p : mesh.positions) {
    const Vec2f c = space.to_canonical({p.x / metres + 0.5f, p.y / metres, 0});
    mesh.uvs.push_back({c.x / float(size.width), c.y / float(size.height)});
  }
}

// The flukes painted with the top photograph: its texels about them, at the
// side's density, put below the side's in one texture, and the flukes' uvs
// there (the rest's rescaled to the side's part).
void paint_flukes_from_top(PhotoFish& out, const PhotoImage& top, const WorkSilhouette& t, const TopSpace& ts,
                           double texels_per_plan, float metres) {
  const double k = std::min(1 / t.scale, texels_per_plan * ts.plan_per_px);
  const PhotoTexture from_top = make_texture(top, t.scale, t.canonical.frame, t.canonical.s.fish, k);
  Mesh& mesh = out.model.mesh;
  const std::vector<std::uint32_t> flukes = part_vertices(mesh, "flukes");
  if (flukes.empty()) return;  // a top view's caudal fin too small for a cell of the sheet
  auto texel = [&](std::uint32_t v) {
    const Vec3f p = mesh.positions[v];
    const Vec2f c = ts.to_top(p.x / metres + 0.5f, p.z / metres);
    return Vec2f{float(c.x * k), float(c.y * k)};
  };
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (std::uint32_t v : flukes) {
    const Vec2f c = texel(v);
    x0 = std::min(x0, c.x), y0 = std::min(y0, c.y), x1 = std::max(x1, c.x), y1 = std::max(y1, c.y);
  }
  const int cx = std::clamp(int(x0) - 2, 0, from_top.width - 1), cy = std::clamp(int(y0) - 2, 0, from_top.height - 1);
  const int cw = std::clamp(int(x1) + 3, cx + 1, from_top.width) - cx,
            ch = std::clamp(int(y1) + 3, cy + 1, from_top.height) - cy;
  const PhotoTexture& side = out.texture;
  PhotoTexture atlas{std::max(side.width, cw), side.height + ch, {}, {}};
  atlas.rgb.resize(std::size_t(atlas.width) * std::size_t(atlas.height));
  atlas.alpha.assign(atlas.rgb.size(), 0.0f);
  auto put = [&](const PhotoTexture& from, int fx, int fy, int w, int h, int at) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < atlas.width; ++x) {  // past the part's width, its edge's colour
        const std::size_t i = std::size_t(fy + y) * std::size_t(from.width) + std::size_t(fx + std::min(x, w - 1)),
                          j = std::size_t(at + y) * std::size_t(atlas.width) + std::size_t(x);
        atlas.rgb[j] = from.rgb[i], atlas.alpha[j] = x < w ? from.alpha[i] : 0;
      }
  };
  put(side, 0, 0, side.width, side.height, 0);
  put(from_top, cx, cy, cw, ch, side.height);
  const float su = float(side.width) / float(atlas.width), sv = float(side.height) / float(atlas.height);
  for (Vec2f& uv : mesh.uvs) uv = {uv.x * su, uv.y * sv};
  for (std::uint32_t v : flukes) {
    const Vec2f c = texel(v);
    mesh.uvs[v] = {(c.x - float(cx)) / float(atlas.width),
                   (c.y - float(cy) + float(side.height)) / float(atlas.height)};
  }
  out.texture = std::move(atlas);
}

// Every fin's axis, in fish space: the added ones' vertices, the
// photograph's fitted (a fin that cannot be is a warning and rides on the body).
void rig_fins(FishModel& model, const std::vector<NamedFinPart>& fins, const std::string& file,
              std::vector<std::string>& warnings) {
  for (FinAxis& f : model.fins) f.vertices = part_vertices(model.mesh, f.part);
  for (const NamedFinPart& f : fins) {
    try {
      model.fins.push_back(fit_fin_axis(model, f.kind, part_vertices(model.mesh, f.part), f.part, f.side));
    } catch (const std::invalid_argument& err) {
      warnings.push_back(file + ": fin \"" + f.part + "\" cannot be rigged (" + err.what() + "): it rides on the body");
    }
  }
}

// The skin and the fins painted with the photograph, the fins cut out by its alpha.
void paint(std::vector<Material>& materials, const PhotoTexture& t) {
  auto texture = std::make_shared<const Texture>(t.width, t.height, t.rgb);
  std::vector<Vec3f> alpha(t.alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = Vec3f{1, 1, 1} * t.alpha[i];
  materials[kPhotoSkin].base_color_texture = texture;
  materials[kPhotoFin].base_color_texture = texture;
  materials[kPhotoFin].alpha_texture = std::make_shared<const Texture>(t.width, t.height, std::move(alpha));
  materials[kPhotoAddedFin].pattern = make_fin_pattern({});
}

// What the photograph gave, besides the fins' list (add_photo_fins fills it).
void report_found(PhotoReport& rep, const WorkSilhouette& w, const PhotoOptions& o, const EyePlace& eye,
                  float metres_per_canonical_pixel, float fork_fraction) {
  rep.head_found = o.head == HeadSide::found, rep.head_right = w.canonical.head_right;
  rep.tilt_deg = w.canonical.tilt;
  rep.metres_per_pixel = float(metres_per_canonical_pixel * w.scale);
  rep.fork_fraction = fork_fraction;
  rep.eye_found = eye.found;
  cv::Matx23d back;
  cv::invertAffineTransform(compose(w.canonical.frame.to_canonical, scaling(w.scale)), back);
  auto in_photograph = [&](cv::Point2f c) {
    const cv::Point2f p = apply(back, c.x - 0.5, c.y - 0.5);  // to pixel indices
    return Vec2f{p.x, p.y};
  };
  rep.eye = in_photograph(eye.centre);
  if (w.second_eye) rep.second_eye = in_photograph(w.second_eye->centre);
  rep.eye_radius = float(eye.radius / w.scale);
  rep.mask_source = w.cut.source;
}

}  // namespace

// A top view's end this much broader than the other (front_over_back) is its head.
constexpr float kBroaderFront = 1.3f;

PhotoFish make_photo_fish(const PhotoImage& side, const PhotoOptions& o, const PhotoImage* mask,
                          const PhotoImage* top) {
  if (!(o.length > 0) || !std::isfinite(o.length))
    throw std::runtime_error(side.name + ": the fish's length must be a positive number of metres");
  if (o.width && !(*o.width >= 0.05f && *o.width <= 3))
    throw std::runtime_error(side.name + ": the body's width must be 0.05 to 3 times its depth");
  PhotoFish out;
  const WorkSilhouette w = work_silhouette(side, mask, View::side, o.head, o.drop_shadow, o.flatfish, out.warnings);
  const Silhouette s = o.flukes ? flukes_seen_edge_on(w.canonical.s) : w.canonical.s;
  std::optional<WorkSilhouette> t;
  if (top) {
    t = work_silhouette(*top, nullptr, View::top, HeadSide::found, o.drop_shadow, false, out.warnings);
    // A top view's thin parts do not tell its tail (the pectorals stand out
    // near the head). Seen from above a fish is broader in its front quarter
    // than in its back one, where it tapers to the peduncle: where one end is
    // clearly the broader, it is the head. Else the top view faces the way its
    // width runs as the side's depth does (an eel's depth, its median fins
    // included, grows toward its tail, and faced its top view backward so).
    Canonical other = facing_the_other_way(*t, View::top, top->name);
    const float broader = front_over_back(t->canonical.s);
    const bool clear = broader < 1 / kBroaderFront || broader > kBroaderFront;
    if (clear ? broader < 1 : profile_agreement(s, other.s) > profile_agreement(s, t->canonical.s))
      t->canonical = std::move(other);
  }
  const PlanSpace space = plan_space(s);
  const BodyShape shape = o.flatfish ? BodyShape::flat : o.shape == BodyShape::found ? shape_of(s) : o.shape;
  const float width = o.width ? *o.width : default_width(shape);
  const BodyPlan plan = body_plan(s, space, width, shape, o.flukes, t ? &t->canonical.s : nullptr);

  // The texture, at most max_texture texels along the fish and no finer than the photograph.
  const double k = std::min(1 / w.scale, double(std::max(16, o.max_texture)) / double(space.length));
  out.texture = make_texture(side, w.scale, w.canonical.frame, s.fish, k);
  if (o.parts_picture) out.parts = parts_picture(out.texture, s, k, o.flukes);

  FishModel& model = out.model;
  const Vec3f fins_colour = fin_colour(out.texture, s, float(k));
  model.materials = photo_materials(fins_colour);
  model.mesh.parts.push_back({"body", kPhotoSkin});
  append_geometry(model.mesh, make_body(plan, std::clamp((s.peduncle - s.snout) / 5, 48, 160), 64, 0));
  const EyePlace eye = place_eye(w.canonical, w.eye, o, w.scale);
  std::optional<EyePlace> second;
  if (w.second_eye) second = EyePlace{w.second_eye->centre, w.second_eye->radius / kPupilShare, true};
  add_eyes(model.mesh, plan, space, eye, second, o.flatfish);
  std::vector<NamedFinPart> fins;
  add_photo_fins(model, s, space, plan, o.flukes, fins, out.report);
  const TopSpace ts = t ? top_space(t->canonical.s, s, space) : TopSpace{};
  const float flukes_fork =
      o.flukes ? add_flukes(model, plan, t ? &t->canonical.s : nullptr, ts, fins_colour, out.report) : 0.0f;
  const bool flukes_from_top = o.flukes && !out.report.fins.back().added;
  if (o.add_pectorals && !o.flatfish) {
    add_pectorals(model, plan, shape, o.flukes, pectoral_colour(out.texture, plan, shape, o.flukes, space, float(k)));
    out.report.fins.push_back({FinKind::pectoral, "pectoral_fin_left", 0, true});
    out.report.fins.push_back({FinKind::pectoral, "pectoral_fin_right", 0, true});
  }

  // The length the photograph's fork gives (or the flukes' notch).
  const float fork = o.flukes ? flukes_fork * space.length : s.fork + 1 - float(s.snout);
  const float metres = o.length * space.length / fork;
  place_photo_fish(model, space, w.canonical.frame.size, metres);
  if (flukes_from_top) paint_flukes_from_top(out, *top, *t, ts, k * space.length, metres);
  rig_fins(model, fins, side.name, out.warnings);
  if (o.flatfish) lay_flat(model);
  paint(model.materials, out.texture);
  validate_mesh(model.mesh);

  for (PhotoFin& f : out.report.fins) f.area *= metres * metres;
  out.report.width = width, out.report.width_from_top = t.has_value();
  report_found(out.report, w, o, eye, metres / space.length, fork / space.length);
  return out;
}

}  // namespace finray::fish
