// How a procedural species' skin and fins are painted: the parameters of
// fish/skin.h's patterns, given by each species (fish/procedural.h).
#pragma once

namespace finray::fish {

struct SkinLook {
  float scale_rows = 28;       // rows of scales over the body's whole depth, belly to back
  float scale_aspect = 1.1f;   // a scale's exposed length along the body over its height
  float scale_relief = 0.18f;  // the slope at a scale's free margin
  float scale_margin = 0.25f;  // darkening of the pigmented margins, 0 .. 1
  bool ctenoid = false;        // spiny margins (rougher), as on perch-like fish; cycloid otherwise
  bool plates = false;         // abutting bony plates (a boxfish's carapace), not overlapping scales
  // Where the silvering is, by y over the half-depth: whole below `silver_top`,
  // fading out by `silver_top` + 0.4 (0: a plain skin).
  float silver = 0;
  float silver_top = 0.2f;
  // The lateral line's height (y over the half-depth) at the head and at the
  // peduncle, and how dark it is (0: none).
  float lateral_line_head = 0.45f, lateral_line_tail = 0.0f;
  float lateral_line = 0.3f;
};

struct FinLook {
  float ray_spacing = 0.008f;  // body lengths between rays at the root
  float ray_darkness = 0.35f;  // 0 .. 1
  float edge_clearing = 0.6f;  // the membrane's transmission grows by this share toward the edge
};

}  // namespace finray::fish
