// The rig drawn as real geometry over the fish (scene key "helpers"): what
// the thesis' figures show, rendered by the path tracer like anything else.
#pragma once

#include <cstdint>
#include <vector>

#include "swim/pose.h"
#include "app/scene/scene_file.h"

namespace finray::app {

// The helpers' materials, to append to the scene's: red, yellow, white, grey, green, blue.
std::vector<Material> helper_materials();

// The helpers of `desc` for the fish in `pose` (the gait at `state` moves the
// fins' axes), one mesh whose parts use materials from `first_material` on
// (in helper_materials' order). Its topology depends only on `desc` and the
// rig, so a renderer can update it frame by frame. Throws SceneError for a
// fin or vertex the rig does not have.
Mesh helper_mesh(const HelperDesc& desc, const swim::Rig& rig, const swim::SwimState& state, const swim::FishPose& pose,
                 std::uint32_t first_material);

// The edges of a fin's outline: those of the triangles whose vertices are
// all the fin's that only one such triangle has, as vertex pairs.
std::vector<std::pair<std::uint32_t, std::uint32_t>> fin_outline(const Mesh& mesh,
                                                                 const std::vector<std::uint32_t>& vertices);

}  // namespace finray::app
