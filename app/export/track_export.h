// What finray writes of a swim in the trackers' layouts (docs/tracks.md):
// the posed midline and keypoints frame by frame, so that a tracker can be
// checked against them and a swim replayed from them (app/scene/track_file.h
// reads them back).
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "app/scene/track_file.h"
#include "core/vecmath.h"
#include "swim/pose.h"
#include "swim/rig.h"

namespace finray::app {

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
