#include "renderer/lights.h"

#include <cmath>

namespace finray::render {

PreparedLights prepare_lights(const Lights& lights, const std::optional<Medium>& water) {
  // Below a water surface the sky is seen through it.
  const bool under_water = water && std::isfinite(water->region.hi.y);
  PreparedLights out{{}, EnvironmentLight(lights.sky, lights.environment, under_water)};
  for (const Sun& sun : lights.suns) {
    const float cos_max = std::cos(0.5f * radians(sun.angular_diameter_deg));
    SunCone cone{normalize(sun.direction), {}, {}, cos_max, 2 * kPi * (1 - cos_max), sun.irradiance, std::nullopt};
    make_basis(cone.axis, cone.tangent, cone.bitangent);
    if (sun.caustics) cone.caustics.emplace(*sun.caustics, cone.axis, lights.time);
    out.suns.push_back(std::move(cone));
  }
  return out;
}

}  // namespace finray::render
