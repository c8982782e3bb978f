#include "fish/fins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "app/scene_fish.h"
#include "fish/gltf_model.h"
#include "fish/species.h"

namespace finray::fish {
namespace {

// Fraction of `part`'s vertices that `found` holds.
double overlap(const Mesh& mesh, const std::string& part, const std::vector<std::uint32_t>& found) {
  const std::vector<std::uint32_t> want = part_vertices(mesh, part);
  const std::set<std::uint32_t> got(found.begin(), found.end());
  std::size_t hit = 0;
  for (std::uint32_t i : want) hit += got.count(i);
  return want.empty() ? 0 : double(hit) / double(want.size());
}

const FoundFin* only(const std::vector<FoundFin>& fins, FinKind kind, float side) {
  const FoundFin* one = nullptr;
  for (const FoundFin& f : fins)
    if (f.fin.kind == kind && f.fin.side == side) {
      if (one) return nullptr;  // more than one
      one = &f;
    }
  return one;
}

// The thesis' open problem (docs/method.md §5): find the fins of a mesh that does
// not name them. On the procedural tuna the answer is known part by part.
TEST(Fins, FindsTheTunasFinsWhereItsPartsAre) {
  const FishModel tuna = make_tuna({1.0f, 64, 24});
  const std::vector<FoundFin> found = find_fins(tuna, app::mesh_ray_cast(tuna.mesh));
  const FoundFin* left = only(found, FinKind::pectoral, 1);
  const FoundFin* right = only(found, FinKind::pectoral, -1);
  ASSERT_TRUE(left && right) << found.size() << " sheets found";
  // Most of each fin is found; what is not is the root strip sunk into the
  // body (from inside it a ray finds the body's wall: not thin).
  EXPECT_GT(overlap(tuna.mesh, "pectoral_fin_left", left->fin.vertices), 0.5);
  EXPECT_GT(overlap(tuna.mesh, "pectoral_fin_right", right->fin.vertices), 0.5);
  // And what is found is the fin.
  for (const auto& [found_fin, part] : {std::pair{left, "pectoral_fin_left"}, {right, "pectoral_fin_right"}}) {
    const std::vector<std::uint32_t> want = part_vertices(tuna.mesh, part);
    std::size_t inside = 0;
    for (std::uint32_t i : found_fin->fin.vertices) inside += std::binary_search(want.begin(), want.end(), i);
    EXPECT_EQ(inside, found_fin->fin.vertices.size()) << part;
  }
  for (const char* median : {"dorsal_fin_1", "dorsal_fin_2", "anal_fin"}) {
    bool seen = false;
    for (const FoundFin& f : found) seen = seen || overlap(tuna.mesh, median, f.fin.vertices) > 0.9;
    EXPECT_TRUE(seen) << median;
  }
  // Nothing of the body proper is taken for a fin.
  for (const FoundFin& f : found) EXPECT_LT(overlap(tuna.mesh, "body", f.fin.vertices), 0.05) << f.fin.part;
  bool caudal = false;
  for (const FoundFin& f : found)
    caudal = caudal || (f.fin.kind == FinKind::caudal && overlap(tuna.mesh, "caudal_fin", f.fin.vertices) > 0.8);
  EXPECT_TRUE(caudal);
}

// BarramundiFish's fins are in the same primitive as its body.
TEST(Fins, FindsBothPectoralFinsOfBarramundiFish) {
  const auto file = std::filesystem::path(FINRAY_SOURCE_DIR) / "../shared/models/BarramundiFish/BarramundiFish.gltf";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent (../shared/models)";
  const FishModel fish = load_gltf_fish(file).model;
  const std::vector<FoundFin> found = find_fins(fish, app::mesh_ray_cast(fish.mesh));
  const FoundFin* left = only(found, FinKind::pectoral, 1);
  const FoundFin* right = only(found, FinKind::pectoral, -1);
  ASSERT_TRUE(left && right);
  for (const FoundFin* f : {left, right}) {
    EXPECT_GT(f->station, 0.15f);  // behind the gill cover...
    EXPECT_LT(f->station, 0.45f);  // ...in the front half
    EXPECT_GT(f->fin.vertices.size(), 30u);
    EXPECT_FALSE(f->fin.roots.empty());  // joined to the body by mesh edges
  }
  // Mirror images: the same size and place, either side of the midline.
  EXPECT_NEAR(left->fin.root.x, right->fin.root.x, 0.02f * fish.length);
  EXPECT_NEAR(left->fin.root.z, -right->fin.root.z, 0.02f * fish.length);
  EXPECT_GT(left->fin.root.z, 0);
  EXPECT_NE(only(found, FinKind::caudal, 0), nullptr);
  bool dorsal = false;
  for (const FoundFin& f : found) dorsal = dorsal || f.fin.kind == FinKind::dorsal;
  EXPECT_TRUE(dorsal);
}

TEST(Fins, FitsAxesByKind) {
  const FishModel tuna = make_tuna({1.0f, 64, 24});
  const FinAxis dorsal = fit_fin_axis(tuna, FinKind::dorsal, part_vertices(tuna.mesh, "dorsal_fin_2"), "d");
  EXPECT_GT(dorsal.tip.x - dorsal.root.x, 0.05f);  // along the body, front to back
  EXPECT_NEAR(dorsal.root.y, dorsal.tip.y, 1e-5f);
  EXPECT_GT(dorsal.reference.y, 0.9f);  // the fin stands up from its base
  const FinAxis caudal = fit_fin_axis(tuna, FinKind::caudal, part_vertices(tuna.mesh, "caudal_fin"), "c");
  EXPECT_GT(caudal.tip.y - caudal.root.y, 0.2f);  // across the body, bottom to top
  EXPECT_GT(caudal.reference.x, 0.9f);            // its chord runs back
  EXPECT_THROW(fit_fin_axis(tuna, FinKind::anal, {0, 1}, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace finray::fish
