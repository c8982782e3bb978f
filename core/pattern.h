// A surface pattern worked out where a ray hits, from the point's texture
// coordinates: what a procedural species paints on its skin and fins
// (fish/skin.h), resolution-independent and without a texture's memory.
#pragma once

#include "core/vecmath.h"

namespace finray {

// What a pattern does at a point: multipliers of the material's own values,
// and a tilt of the shading normal.
struct PatternSample {
  Vec3f color = {1, 1, 1};  // multiplies the base colour
  float roughness = 1;      // multiplies the roughness
  // The gradient of a height field over the surface, metres per metre along
  // increasing u and increasing v: the normal tilts against it.
  Vec2f slope = {};
  Vec2f slope2 = {};       // the same along the second uv set
  float metallic = 1;      // multiplies the metallic
  float film = 1;          // the iridescent film's thickness, 0 at its minimum to 1 at its maximum
  float iridescence = 1;   // multiplies the film's weight
  float transmission = 1;  // multiplies the diffuse transmission
};

class SurfacePattern {
 public:
  virtual ~SurfacePattern() = default;
  // At texture coordinates uv and the second set uv2 (glTF's TEXCOORD_1;
  // (0, 0) where a mesh has none), each with the width of the ray's
  // footprint there in its own units: detail finer than the footprint is
  // averaged away, so that a pattern seen from afar does not alias.
  virtual PatternSample at(Vec2f uv, float footprint, Vec2f uv2, float footprint2) const = 0;
  // Whether it reads uv2 and footprint2 (the renderer works them out only then).
  virtual bool reads_uv2() const { return true; }
};

}  // namespace finray
