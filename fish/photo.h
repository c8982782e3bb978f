// A fish from one side-view photograph (docs/photo.md): the fish cut out of
// its background, its silhouette split into the body and the fins (the thin
// parts), the body a closed mesh of cross-sections under the side profile
// with the photograph projected onto both flanks, each fin a sheet in its
// plane cut out by the photograph's alpha, the eye found (or given) under a
// cornea. The image work is OpenCV's (imgproc: connected components, the
// distance transform, morphology, warps), which only the photo fish's own
// sources include (fish/photo_*.cpp, through the private photo_image.h);
// the image itself comes in decoded (fish/ reads no image files).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fish/fish_model.h"

namespace finray::fish {

// A decoded photograph: linear RGB, and its alpha where the file has one.
struct PhotoImage {
  int width = 0, height = 0;
  std::vector<Vec3f> rgb;    // row-major from the top-left
  std::vector<float> alpha;  // empty: the file has none
  std::string name;          // the file, for messages
};

// Which way the fish faces in the photograph.
enum class HeadSide { found, left, right };

// A body shape's default width (greatest width over greatest depth of the
// body), after the body forms of FishBase's glossary and the species'
// FAO sheets: compressed (a squirrelfish, 0.45), fusiform (a tuna or a
// mackerel, 0.65), elongate (an eel, 0.9), globular (a boxfish or a
// porcupinefish, 0.95). `found` picks from the side view's aspect. `flat`
// is a flatfish's from above (PhotoOptions::flatfish sets it; 0.17, the
// procedural olive flounder's thickness over its breadth).
enum class BodyShape { found, compressed, fusiform, elongate, globular, flat };
float default_width(BodyShape shape);

struct PhotoOptions {
  float length = 0.3f;  // metres, snout to tail fork
  HeadSide head = HeadSide::found;
  BodyShape shape = BodyShape::found;
  std::optional<float> width;       // greatest width over greatest depth; unset: the shape's default
  std::optional<Vec2f> eye;         // the eye's centre in the side photograph, pixels; unset: found
  std::optional<float> eye_radius;  // its radius, pixels; unset: found (or from the body's depth)
  bool add_pectorals = true;        // a pair of pectoral fins where the photograph shows none on its outline
  bool drop_shadow = false;         // the background has a soft shadow of the fish on it, to cut away (cut_out)
  bool flukes = false;  // the tail is a pair of horizontal flukes (a dolphin's, a whale's), not a caudal fin
  // A flatfish's eyed side photographed from above: its dorsal and anal
  // fringes run the body's edges, their bases read from the photograph
  // (fish/photo_fin_base.h), and no pectorals are added (a flatfish's lie
  // flat against it).
  bool flatfish = false;
  int max_texture = 2048;  // texels along the fish, at most
  // Draw what the photograph was split into (PhotoFish::parts), for a user
  // to see which part of it became the body and which each fin.
  bool parts_picture = false;
};

// Where the fish and the background are, pixel by pixel.
struct Cutout {
  int width = 0, height = 0;
  std::vector<std::uint8_t> mask;  // 1: the fish (largest component, holes filled)
  enum class Source { alpha, mask_image, background } source = Source::background;
  Vec3f background;  // the background's mean colour (Source::background)
  float noise = 0;   // the background's noise, standard deviation of its luminance
  std::vector<std::string> warnings;
};

// The fish in `photo`: from `mask` when given (white is the fish; of the
// photograph's size, or its aspect and resized), else from the photograph's
// alpha where it has a transparent background, else against the background
// estimated from the image's border (a smooth colour: plain, a gradient, a
// vignette; its noise measured), and the largest component, holes filled.
// `drop_shadow`: the background has a soft shadow of the fish on it (a
// catalogue photograph's), cut away rather than cut out with the fish.
// Throws std::runtime_error naming the file and saying what to do: no fish,
// two fish, a fish cut by the border, a fish under 100 pixels long, a mask
// that does not match.
Cutout cut_out(const PhotoImage& photo, const PhotoImage* mask = nullptr, bool drop_shadow = false);

// What the photograph gave, for `finray info` and the tests.
struct PhotoFin {
  FinKind kind = FinKind::dorsal;
  std::string part;    // the mesh part
  float area = 0;      // in the side view (flukes: from above), m² (the visible sheet beyond the body)
  bool added = false;  // not in the photograph's outline: added (pectorals)
  // Its colour in PhotoFish::parts (kPhotoPartColours[colour %
  // kPhotoPartColourCount]); -1 where the side view's outline did not give
  // it (added, or the flukes from the top view).
  int colour = -1;
};
struct PhotoReport {
  bool head_found = false;  // found rather than given
  bool head_right = false;  // the head was on the right of the photograph
  float tilt_deg = 0;       // the fish's axis turned level by this much
  float metres_per_pixel = 0;
  float fork_fraction = 1;  // snout-to-fork length over snout-to-tail length
  float width = 0;          // the body's width over its depth, as used
  bool width_from_top = false;
  bool eye_found = false;
  Vec2f eye;                        // in the photograph, pixels
  float eye_radius = 0;             // pixels
  std::optional<Vec2f> second_eye;  // a flatfish's other eye (PhotoOptions::flatfish), found: in the photograph, pixels
  std::vector<PhotoFin> fins;
  Cutout::Source mask_source = Cutout::Source::background;
};

// The texture the fish is painted with: the photograph levelled, the fish
// facing left, cropped to it; RGB bled outward past its outline (so that
// filtering never reaches the background) and its alpha the silhouette.
struct PhotoTexture {
  int width = 0, height = 0;
  std::vector<Vec3f> rgb;    // linear
  std::vector<float> alpha;  // 0 .. 1
};

struct PhotoFish {
  FishModel model;       // fish space: head toward -x, up +y, the length of options.length's fork
  PhotoTexture texture;  // every textured material's base colour (the fins' alpha too)
  PhotoReport report;
  std::vector<std::string> warnings;
  // With PhotoOptions::parts_picture, in the texture's frame (the
  // photograph levelled, the fish facing left): the body as photographed,
  // each fin of the outline filled with its colour (PhotoFin::colour), a
  // fringe (a sheet riding on the body) with kPhotoFringeColour, the
  // background light grey; its alpha 1. Empty otherwise.
  PhotoTexture parts;
};

// The parts picture's colours (linear RGB), and their names for a legend.
struct PhotoPartColour {
  const char* name;
  Vec3f rgb;
};
inline constexpr int kPhotoPartColourCount = 8;
inline constexpr PhotoPartColour kPhotoPartColours[kPhotoPartColourCount] = {
    {"red", {0.8f, 0.02f, 0.02f}},    {"green", {0.02f, 0.5f, 0.02f}}, {"blue", {0.02f, 0.08f, 0.8f}},
    {"orange", {0.9f, 0.35f, 0.0f}},  {"magenta", {0.7f, 0.0f, 0.6f}}, {"cyan", {0.0f, 0.6f, 0.7f}},
    {"yellow", {0.85f, 0.75f, 0.0f}}, {"purple", {0.3f, 0.05f, 0.5f}}};
inline constexpr PhotoPartColour kPhotoFringeColour = {"grey", {0.2f, 0.2f, 0.2f}};

// The materials of a photo fish, in this order (each textured one takes
// PhotoFish::texture): the skin, the fins (cut out by the alpha), the added
// pectorals (untextured), the cornea.
enum PhotoMaterial : std::uint32_t { kPhotoSkin, kPhotoFin, kPhotoAddedFin, kPhotoCornea };

// The fish of a side photograph (and, optionally, a top-view photograph
// for the width profile). Throws std::runtime_error naming the file.
PhotoFish make_photo_fish(const PhotoImage& side, const PhotoOptions& options, const PhotoImage* mask = nullptr,
                          const PhotoImage* top = nullptr);

}  // namespace finray::fish
