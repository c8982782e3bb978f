// Where the camera is at a frame: through the scene's camera keys, and
// following a travelling fish.
#pragma once

#include <optional>
#include <string>

#include "app/scene/scene_file.h"
#include "renderer/scene.h"
#include "swim/pose.h"

namespace finray::app {

// The scene's camera at a time of the shot: through its keys (a Catmull-Rom
// spline in time through the positions and look-at points, the field of
// view linear between keys, held before the first and after the last), or
// the fixed camera.
render::Camera camera_at(const Scene& scene, double time);

// The camera of a frame whose fish is at `open` (and at `close` when the
// shutter closes, for motion blur): through its keys, or framing the fish
// (camera.frame: aimed at the middle of the fish at rest, along the scene's
// own view direction, at the distance where the fish fills 90 % of the image
// across or up, whichever it reaches first; an orthographic camera's height
// set likewise), following a travelling fish when the scene says so, with
// what it travels while the shutter is open.
render::Camera frame_camera(const Scene& scene, const swim::Rig& rig, const swim::SwimState& open,
                            const swim::SwimState* close);

// Whether the camera sees the fish at the shot's first frame: a warning when
// the camera is inside the fish, when none of its vertices is in the image,
// or when it is under a hundredth of the image's height across (a model in
// other units, a camera aimed elsewhere), saying where the fish is.
std::optional<std::string> framing_warning(const Scene& scene, const swim::Rig& rig);

}  // namespace finray::app
