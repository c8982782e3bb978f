// The scene file: one JSON document describing a shot (see docs/scene-format.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "deform/body_wave.h"
#include "renderer/scene.h"

namespace finray::app {

enum class OutputFormat { png, exr, both };

// How the swimming body keeps its length (method.md §3 and beyond).
enum class LengthPreservation {
  none,           // control points go where the gait puts them; the body stretches (Fig. 3.6)
  control_edges,  // the thesis: every control-polygon edge keeps its rest length (Fig. 3.7)
  arc_length,     // control edges with the tail reaching its amplitude, and vertices keeping their
                  // arc length along the spine (default)
};

struct FishDesc {
  std::string species = "tuna";   // procedural species, when no model is given
  std::filesystem::path model;    // a glTF 2.0 file (.gltf or .glb) instead of a species
  std::string mesh;               // only this mesh or node of the model ("" = all)
  std::optional<Vec3f> head;      // model: direction toward the head in file coordinates (default: found)
  std::optional<Vec3f> up;        // model: dorsal direction in file coordinates (default: +Y)
  float length = 1.0f;            // metres, snout to caudal tip
  int rings = 160;                // body cross-sections
  int ring_vertices = 64;         // vertices per cross-section
  Vec3f position = {0, 0, 0};     // centre of the fish in the world, metres
  float heading_deg = 0;          // turn about +y; 0 swims toward -x
  int control_points = 5;         // body axis control points (method.md §4)
  int degree = 3;                 // body axis B-spline degree
  deform::BodyWave wave;          // the travelling body wave
  double speed = 0;               // body lengths per second, when the scene gives it (0: not given)
  bool travel = false;            // the fish moves forward at `speed` along its heading
  double pectoral_amplitude_deg = 0;  // fore-aft rowing of the pectoral fins about their joints (method.md §5)
  double pectoral_phase_deg = 90;     // rowing phase relative to the body wave; the fins beat at its frequency
  LengthPreservation preserve_length = LengthPreservation::arc_length;
};

struct Scene {
  std::filesystem::path path;        // the scene file, for messages
  int frame_count = 48;              // frames in the shot
  double frame_rate = 24;            // frames per second
  render::RenderSettings settings;   // size, samples, depth, seed
  float exposure = 0;                // stops, applied before tonemapping PNGs
  std::filesystem::path output_dir;  // resolved against the scene file's folder
  OutputFormat format = OutputFormat::png;
  render::Camera camera;
  bool camera_follows = false;       // the camera moves with the fish as it travels
  render::Lights lights;
  FishDesc fish;
};

// "png", "exr" or "both" (as the scene file and --format spell them).
inline OutputFormat output_format(const std::string& name) {
  return name == "png" ? OutputFormat::png : (name == "exr" ? OutputFormat::exr : OutputFormat::both);
}

// The scene file's spelling of a length preservation mode.
inline const char* name_of(LengthPreservation p) {
  return p == LengthPreservation::none ? "none" : (p == LengthPreservation::control_edges ? "control_edges" : "arc_length");
}

// "tuna", or the model's file name, for messages.
inline std::string fish_name(const FishDesc& f) { return f.model.empty() ? f.species : f.model.filename().string(); }

// Throws SceneError naming file, line and column for anything wrong:
// bad JSON, an unknown key, a wrong type, a value out of range.
Scene load_scene(const std::filesystem::path& path);
Scene parse_scene(const std::string& text, const std::filesystem::path& path);

}  // namespace finray::app
