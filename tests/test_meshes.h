// Small real meshes and point sets shared by the property tests.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "fish/species.h"

namespace finray::testing {

struct NamedPoints {
  std::string name;
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;
};

// A unit-length tuna (coarse), a box around the x axis, and a random cloud
// of points in a tube around the x axis: the shapes the deform tests bind.
inline std::vector<NamedPoints> test_point_sets() {
  std::vector<NamedPoints> sets;
  const fish::FishModel tuna = fish::make_tuna({1.0f, 40, 16});
  sets.push_back({"tuna", tuna.mesh.positions, tuna.mesh.normals});

  NamedPoints box{"box", {}, {}};
  for (int i = 0; i <= 10; ++i)
    for (int c = 0; c < 4; ++c) {
      const float y = (c & 1) ? 0.1f : -0.1f, z = (c & 2) ? 0.05f : -0.05f;
      box.positions.push_back({-0.5f + 0.1f * float(i), y, z});
      box.normals.push_back(normalize(Vec3f{0, y, z}));
    }
  sets.push_back(box);

  NamedPoints cloud{"cloud", {}, {}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    cloud.positions.push_back({0.48f * u(rng), 0.15f * u(rng), 0.15f * u(rng)});
    cloud.normals.push_back(normalize(Vec3f{u(rng), u(rng), u(rng)} + Vec3f{0, 0, 2}));
  }
  sets.push_back(cloud);
  return sets;
}

}  // namespace finray::testing
