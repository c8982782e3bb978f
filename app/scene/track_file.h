// Tracking files read (docs/tracks.md; app/export/track_export.h writes them): the CSV layouts trackers
// write (DeepLabCut's keypoints, SLEAP's analysis CSV, trajectories of
// idtracker.ai, TRex or ToxTrac, midlines, larval tail angles), found from
// the header or named, brought into the world (units, the tracked image's
// plane, the track's place) as swim::TrackedFish. Every refusal names the
// file, line and column; every assumption is a warning.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/scene/json_reader.h"
#include "core/vecmath.h"
#include "swim/track.h"

namespace finray::app {

enum class TrackFormat { automatic, keypoints, sleap, midline, trajectory, tail_angles };
// The plane the tracked image lies in: a tank seen from above (image x, y
// are the world's x, z), from the side (x, -y), or the world itself (x, y, z).
enum class TrackPlane { top, side, world };

// The scene's "track" section (or what a file finray wrote says of itself).
struct TrackDesc {
  std::filesystem::path file;
  TrackFormat format = TrackFormat::automatic;
  std::map<std::string, std::string> columns;  // "time", "frame", "id", "x", "y", "z", "heading" -> the file's name
  std::vector<std::string> points;             // keypoints on the midline, snout to tail (empty: all, in order)
  std::string individual;                      // the one fish a single fish replays ("": the first)
  std::string units;                           // "m", "cm", "mm", "px" ("": not given)
  double metres_per_pixel = 0;                 // with units "px"
  double fps = 0;                              // the tracked frame rate, for a file of frames (0: not given)
  std::optional<TrackPlane> plane;             // (not given: the file's, else top)
  std::optional<Vec3d> origin;   // where the tracked (0, 0) lies (not given: the track centred on the fish)
  double start = 0;              // seconds into the track where the shot begins
  double likelihood = 0.6;       // keypoints less likely than this are missing
  bool heading_degrees = false;  // a heading column in degrees (else radians)
  // Tail angles: the share of the body ahead of the first segment (held
  // straight), and whether each angle is the segment's own against the
  // heading (cumulative) or against the segment before (relative).
  double head = 0.3;
  bool relative_angles = false;
  bool angle_degrees = false;
  swim::TrackOptions options;
};

constexpr Named<TrackFormat> kTrackFormats[] = {
    {"auto", TrackFormat::automatic},        {"keypoints", TrackFormat::keypoints},
    {"sleap", TrackFormat::sleap},           {"midline", TrackFormat::midline},
    {"trajectory", TrackFormat::trajectory}, {"tail_angles", TrackFormat::tail_angles}};
constexpr Named<TrackPlane> kTrackPlanes[] = {
    {"top", TrackPlane::top}, {"side", TrackPlane::side}, {"world", TrackPlane::world}};

// What a file held: every individual, in the world.
struct TrackFile {
  std::vector<swim::TrackedFish> fish;
  std::vector<std::string> warnings;  // each assumption made, and each gap bridged
  TrackFormat format = TrackFormat::automatic;
  bool finray = false;  // written by finray (its "# finray" line): exact, not smoothed unless asked
};

// The file of `desc` read, for a fish `fish_length` metres long placed at
// `centre`, in a shot of `frame_rate` (a file of frames without its rate is
// taken at the shot's). Throws SceneError "FILE:LINE:COL: error: ..." for
// what it cannot read.
TrackFile read_track(const TrackDesc& desc, double fish_length, Vec3d centre, double frame_rate);
// The same from text in memory (`name` stands for the file in messages).
TrackFile parse_track(std::string_view text, const std::string& name, const TrackDesc& desc, double fish_length,
                      Vec3d centre, double frame_rate);

// The scene's "track" object.
TrackDesc read_track_desc(JsonReader track);

}  // namespace finray::app
