// Tracking files read and written (docs/tracks.md): the CSV layouts trackers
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

#include "app/json_reader.h"
#include "core/vecmath.h"
#include "swim/pose.h"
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
  std::optional<Vec3d> origin;                 // where the tracked (0, 0) lies (not given: the track centred on the fish)
  double start = 0;                            // seconds into the track where the shot begins
  double likelihood = 0.6;                     // keypoints less likely than this are missing
  bool heading_degrees = false;                // a heading column in degrees (else radians)
  // Tail angles: the share of the body ahead of the first segment (held
  // straight), and whether each angle is the segment's own against the
  // heading (cumulative) or against the segment before (relative).
  double head = 0.3;
  bool relative_angles = false;
  bool angle_degrees = false;
  swim::TrackOptions options;
};

constexpr Named<TrackFormat> kTrackFormats[] = {{"auto", TrackFormat::automatic},
                                                {"keypoints", TrackFormat::keypoints},
                                                {"sleap", TrackFormat::sleap},
                                                {"midline", TrackFormat::midline},
                                                {"trajectory", TrackFormat::trajectory},
                                                {"tail_angles", TrackFormat::tail_angles}};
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

// What finray writes of a swim (finray export --midlines): per frame, the
// posed midline (`midline_points` from snout to tail tip) and the named
// keypoints, in world metres.
struct PosedFrame {
  double time = 0;
  std::vector<Vec3d> midline;
  Vec3d middle;  // the body axis' middle, which a trajectory carries (swim::body_middle)
  std::vector<std::pair<std::string, Vec3d>> keypoints;
};
struct PosedFish {
  std::string id;
  std::vector<PosedFrame> frames;
};
// The layout written: DeepLabCut-style keypoints (x, y, z per body part:
// the midline's points, then the other keypoints), a midline per row, or a
// trajectory (the body's middle). Each starts with a "# finray" line that
// says its frame rate, units and plane, so it replays with no other key.
std::string write_track(std::span<const PosedFish> fish, TrackFormat format, double frame_rate);

// A keypoint off the spine: the posed mean of these vertices of the rig's mesh.
struct MeshKeypoint {
  std::string name;
  std::vector<std::uint32_t> vertices;
};
// The rig's, found once on its rest mesh for every frame posed after: the
// eyes (the parts that name them), the pectoral roots, the dorsal fin's
// origin and the caudal peduncle.
std::vector<MeshKeypoint> mesh_keypoints(const swim::Rig& rig);

// A posed fish's midline: `count` points from the snout to the tail tip on
// its spine, and its keypoints (the snout, `keypoints`, the tail tip).
// `scale`: a school's fish, posed at its rig's size and grown by it.
PosedFrame posed_frame(const swim::Rig& rig, std::span<const MeshKeypoint> keypoints, const swim::FishPose& pose,
                       int count, double time, double scale);

}  // namespace finray::app
