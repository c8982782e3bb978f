// Scenery around the fish: a sea floor of sand ripples or rock.
#pragma once

#include "app/scene/scene_file.h"
#include "core/material.h"
#include "core/mesh.h"

namespace finray::app {

// A square grid centred at (centre.x, desc.height, centre.z), displaced by
// the kind's height field, with per-vertex colour variation; its one part
// ("floor") uses material `material`. Deterministic.
Mesh make_floor_mesh(const FloorDesc& desc, Vec3f centre, std::uint32_t material);
Material floor_material(FloorKind kind);

}  // namespace finray::app
