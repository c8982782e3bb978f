// Properties every procedural species must have: a valid mesh whose body is
// closed, no degenerate triangles, every fin present and named and joined to
// the body, normals pointing out, the same mesh every time, at any
// resolution from about a thousand vertices up.
#include <gtest/gtest.h>

#include <functional>
#include <tuple>
#include <map>
#include <set>

#include "fish/fins.h"
#include "fish/species.h"

namespace finray::fish {
namespace {

// The species and the named fins the rig can move on each.
struct Case {
  const Species* species;
  std::vector<std::string> fins;
};
std::vector<Case> cases() {
  const std::map<std::string, std::vector<std::string>> fins = {
      {"tuna", {"pectoral_fin_left", "pectoral_fin_right", "dorsal_fin_1", "dorsal_fin_2", "anal_fin", "caudal_fin"}},
      {"squirrelfish",
       {"pectoral_fin_left", "pectoral_fin_right", "dorsal_fin_spiny", "dorsal_fin_soft", "anal_fin", "caudal_fin"}},
      {"eel", {"pectoral_fin_left", "pectoral_fin_right"}},
      {"horse_mackerel",
       {"pectoral_fin_left", "pectoral_fin_right", "dorsal_fin_1", "dorsal_fin_2", "anal_fin", "caudal_fin"}},
      {"boxfish", {"pectoral_fin_left", "pectoral_fin_right", "caudal_fin"}},
      {"filefish", {"pectoral_fin_left", "pectoral_fin_right", "dorsal_fin", "anal_fin", "caudal_fin"}},
      {"porcupinefish", {"pectoral_fin_left", "pectoral_fin_right", "caudal_fin"}},
      {"flounder", {}},
      {"dolphin", {"flipper_left", "flipper_right"}},
  };
  std::vector<Case> out;
  for (const Species& s : species()) out.push_back({&s, fins.at(s.name())});
  return out;
}

class Procedural : public ::testing::TestWithParam<Case> {};

std::uint32_t part_index(const Mesh& m, const std::string& name) {
  for (std::uint32_t p = 0; p < m.parts.size(); ++p)
    if (m.parts[p].name == name) return p;
  return ~0u;
}

TEST_P(Procedural, ValidNonDegenerateAndDeterministic) {
  const Species& s = *GetParam().species;
  for (const SpeciesParams params : {SpeciesParams{1.0f, 24, 16}, SpeciesParams{0.4f, 160, 64}}) {
    const FishModel f = s.make(params);
    EXPECT_NO_THROW(validate_mesh(f.mesh));
    if (params.rings == 24) {
      EXPECT_LT(f.mesh.positions.size(), 2500u) << "the coarsest is about a thousand vertices";
    }
    for (std::size_t t = 0; t < triangle_count(f.mesh); ++t) {
      const Vec3f a = f.mesh.positions[f.mesh.indices[3 * t]], b = f.mesh.positions[f.mesh.indices[3 * t + 1]],
                  c = f.mesh.positions[f.mesh.indices[3 * t + 2]];
      ASSERT_GT(length(cross(b - a, c - a)), 1e-12f * params.length * params.length)
          << s.name() << ": triangle " << t << " of part " << f.mesh.parts[f.mesh.triangle_part[t]].name
          << " is degenerate";
    }
    // Side-view uvs on every vertex, inside [0, 1].
    ASSERT_EQ(f.mesh.uvs.size(), f.mesh.positions.size());
    for (const Vec2f& uv : f.mesh.uvs) {
      EXPECT_GE(std::min(uv.x, uv.y), -0.01f);
      EXPECT_LE(std::max(uv.x, uv.y), 1.01f);
    }
    const FishModel again = s.make(params);
    EXPECT_EQ(f.mesh.positions, again.mesh.positions);
    EXPECT_EQ(f.mesh.indices, again.mesh.indices);
    // Its length is what was asked, snout to caudal tip.
    const Bounds3f box = compute_bounds(f.mesh.positions);
    EXPECT_NEAR(box.hi.x - box.lo.x, params.length, 0.02 * params.length) << s.name();
  }
}

// The body is a closed surface: every edge of its triangles is shared by exactly two of them.
TEST_P(Procedural, BodyIsClosed) {
  const FishModel f = GetParam().species->make({1.0f, 48, 24});
  const std::uint32_t body = part_index(f.mesh, "body");
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t t = 0; t < triangle_count(f.mesh); ++t) {
    if (f.mesh.triangle_part[t] != body) continue;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = f.mesh.indices[3 * t + e], b = f.mesh.indices[3 * t + (e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  ASSERT_FALSE(uses.empty());
  for (const auto& [edge, n] : uses) ASSERT_EQ(n, 2) << "edge " << edge.first << "-" << edge.second;
}

TEST_P(Procedural, FinsAreNamedPresentAndJoinedToTheBody) {
  const Species& s = *GetParam().species;
  const FishModel f = s.make({1.0f, 80, 32});
  const std::vector<std::uint32_t> body = part_vertices(f.mesh, "body");
  std::set<std::string> named;
  for (const FinAxis& fin : f.fins) named.insert(fin.part);
  for (const std::string& name : GetParam().fins)
    EXPECT_TRUE(named.count(name)) << s.name() << " has no fin axis for " << name;
  // Every fin, moving or not, is joined to the body.
  for (const MeshPart& part : f.mesh.parts) {
    const std::string& name = part.name;
    if (name == "body" || name.rfind("eye_", 0) == 0) continue;
    const std::vector<std::uint32_t> v = part_vertices(f.mesh, name);
    ASSERT_GE(v.size(), 10u) << name;
    // The fin's root lies on the body surface: its nearest vertex to the body within 1 % of the length.
    float nearest = 1e9f;
    for (std::uint32_t i : v)
      for (std::uint32_t j : body) nearest = std::min(nearest, distance(f.mesh.positions[i], f.mesh.positions[j]));
    EXPECT_LT(nearest, 0.01f) << s.name() << " " << name;
  }
  for (const MeshPart& p : f.mesh.parts) EXPECT_LT(p.material, f.materials.size()) << p.name;
}

TEST_P(Procedural, BodyNormalsPointOutward) {
  const FishModel f = GetParam().species->make({1.0f, 48, 16});
  for (std::uint32_t i : part_vertices(f.mesh, "body")) {
    const Vec3f p = f.mesh.positions[i];
    if (p.x < -0.45f || p.x > 0.25f) continue;  // the pointed snout and the peduncle
    const Vec3f out = {0, p.y, p.z};
    if (length(out) < 1e-4f) continue;
    EXPECT_GT(dot(f.mesh.normals[i], out), 0) << GetParam().species->name() << " vertex " << i;
  }
}

TEST_P(Procedural, RejectsBadParameters) {
  EXPECT_THROW(GetParam().species->make({0.0f, 48, 16}), std::invalid_argument);
  EXPECT_THROW(GetParam().species->make({1.0f, 4, 16}), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Species, Procedural, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return std::string(info.param.species->name()); });

TEST(Species, EveryOneIsFoundByName) {
  for (const Species& s : species()) {
    EXPECT_EQ(find_species(s.name()), &s);
    EXPECT_TRUE(is_species(s.name()));
  }
  EXPECT_FALSE(is_species("kraken"));
  EXPECT_EQ(find_species("kraken"), nullptr);
  EXPECT_GE(species().size(), 9u);
}

// The squirrelfish is the thesis' Fig. 5.2 subject: deep and laterally
// compressed, with very large eyes and large pectoral fins.
TEST(Squirrelfish, ProportionsOfASquirrelfish) {
  const FishModel f = make_squirrelfish();
  const Bounds3f body = compute_bounds([&] {
    std::vector<Vec3f> p;
    for (std::uint32_t i : part_vertices(f.mesh, "body")) p.push_back(f.mesh.positions[i]);
    return p;
  }());
  const float depth = body.hi.y - body.lo.y, width = body.hi.z - body.lo.z;
  EXPECT_NEAR(depth, 0.36f, 0.03f);
  EXPECT_LT(width, 0.45f * depth);  // compressed
  const Bounds3f eye = compute_bounds([&] {
    std::vector<Vec3f> p;
    for (std::uint32_t i : part_vertices(f.mesh, "eye_left")) p.push_back(f.mesh.positions[i]);
    return p;
  }());
  EXPECT_GT(eye.hi.y - eye.lo.y, 0.2f * depth);  // the eye is more than a fifth of the body's depth
  // Red: the flank's vertex colours are far redder than green or blue.
  Vec3d sum = {};
  for (std::uint32_t i : part_vertices(f.mesh, "body")) sum += to_double(f.mesh.colors[i]);
  EXPECT_GT(sum.x, 2 * sum.y);
  EXPECT_GT(sum.x, 2 * sum.z);
}

}  // namespace
}  // namespace finray::fish
