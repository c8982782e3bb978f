#include "fish/fins.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "app/shot/scene_fish.h"
#include "fish/gltf_model.h"
#include "fish/species.h"
#include "core/texture.h"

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
  const auto file = std::filesystem::path(FINRAY_SOURCE_DIR) / "scenes/models/BarramundiFish/BarramundiFish.gltf";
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

// The tuna's body alone, with its fins as cards: single quads (two
// triangles, four vertices), sunk into the body at their base, of a
// material cut out by its texture's alpha. The alpha is opaque over the
// first kOpaque of each card's u (the fin's length), so the fin's outline
// is shorter than its card.
constexpr float kOpaque = 0.6f;
struct Card {
  Vec3f corner, along, across;  // the card: corner + u along + v across, u and v in [0, 1]
};
const Card kDorsalCard{{-0.15f, 0.08f, 0}, {0.2f, 0, 0}, {0, 0.14f, 0}};
const Card kPectoralCard{{-0.26f, -0.01f, 0.06f}, {0, 0, 0.16f}, {0.08f, 0, 0}};  // left; the right is mirrored
const Card kCaudalCard{{0.43f, -0.18f, 0}, {0, 0.36f, 0}, {0.08f, 0, 0}};

FishModel card_fin_tuna() {
  FishModel tuna = make_tuna({1.0f, 64, 24});
  std::vector<bool> keep(triangle_count(tuna.mesh));
  for (std::size_t t = 0; t < keep.size(); ++t) {
    const std::string& part = tuna.mesh.parts[tuna.mesh.triangle_part[t]].name;
    keep[t] = part == "body" || part.rfind("eye", 0) == 0;
  }
  tuna.mesh = keep_triangles(tuna.mesh, keep);
  tuna.fins.clear();
  Mesh& mesh = tuna.mesh;
  mesh.uvs.resize(mesh.positions.size());
  mesh.uvs2.clear();  // the cards added below have one uv set
  Material card;
  card.alpha_mode = AlphaMode::mask;
  std::vector<Vec3f> alpha(32 * 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      alpha[std::size_t(y * 32 + x)] = Vec3f{1, 1, 1} * ((x + 0.5f) / 32 < kOpaque ? 1.0f : 0.0f);
  card.alpha_texture = std::make_shared<Texture>(32, 32, alpha);
  const auto part = std::uint32_t(mesh.parts.size());
  mesh.parts.push_back({"cards", std::uint32_t(tuna.materials.size())});
  tuna.materials.push_back(card);
  auto add = [&](const Card& c) {
    const auto first = std::uint32_t(mesh.positions.size());
    const Vec3f n = normalize(cross(c.along, c.across));
    // u runs a little short of 1: the texture wraps, and texel 0 is opaque.
    for (const Vec2f uv : {Vec2f{0.01f, 0}, Vec2f{0.99f, 0}, Vec2f{0.99f, 1}, Vec2f{0.01f, 1}}) {
      mesh.positions.push_back(c.corner + c.along * uv.x + c.across * uv.y);
      mesh.normals.push_back(n);
      mesh.uvs.push_back(uv);
      if (!mesh.colors.empty()) mesh.colors.push_back({1, 1, 1});
    }
    mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
    mesh.triangle_part.insert(mesh.triangle_part.end(), {part, part});
  };
  add(kDorsalCard);
  add(kPectoralCard);
  add({{kPectoralCard.corner.x, kPectoralCard.corner.y, -kPectoralCard.corner.z},
       kPectoralCard.along * -1.0f,
       kPectoralCard.across});
  add(kCaudalCard);
  validate_mesh(mesh);
  return tuna;
}

// Cards are fins too: each found by its area though it has four vertices,
// refined so that it bends, and its axis fitted to its opaque outline, not
// to its card.
TEST(FinsOnCards, AlphaMaskedCardsAreFoundRefinedAndFittedToTheirOutline) {
  FishModel tuna = card_fin_tuna();
  std::vector<FoundFin> found = find_fins(tuna, app::mesh_ray_cast(tuna.mesh));
  ASSERT_EQ(found.size(), 4u);
  for (const FoundFin& f : found) EXPECT_TRUE(f.coarse) << f.fin.part;
  ASSERT_TRUE(refine_coarse_fins(tuna, found));
  found = find_fins(tuna, app::mesh_ray_cast(tuna.mesh));
  ASSERT_EQ(found.size(), 4u);
  const FoundFin* dorsal = only(found, FinKind::dorsal, 0);
  const FoundFin* left = only(found, FinKind::pectoral, 1);
  const FoundFin* right = only(found, FinKind::pectoral, -1);
  const FoundFin* caudal = only(found, FinKind::caudal, 0);
  ASSERT_TRUE(dorsal && left && right && caudal);
  for (const FoundFin* f : {dorsal, left, right, caudal}) {
    EXPECT_FALSE(f->coarse);
    EXPECT_GT(f->fin.vertices.size(), 30u) << f->fin.part;
  }
  // The dorsal fin's axis runs along the body over the opaque part of its card.
  const float dorsal_end = kDorsalCard.corner.x + kOpaque * kDorsalCard.along.x;
  EXPECT_NEAR(dorsal->fin.root.x, kDorsalCard.corner.x, 0.02f);
  EXPECT_NEAR(dorsal->fin.tip.x, dorsal_end, 0.03f);
  EXPECT_LT(dorsal->fin.tip.x, kDorsalCard.corner.x + 0.8f * kDorsalCard.along.x);
  // A pectoral fin reaches out to where its alpha ends, not to the card's edge.
  const float reach = kPectoralCard.corner.z + kOpaque * kPectoralCard.along.z;
  EXPECT_NEAR(left->fin.tip.z, reach, 0.03f);
  EXPECT_NEAR(right->fin.tip.z, -reach, 0.03f);
  // The whole card moves with its fin, the transparent part too.
  const Vec3f card_end = kDorsalCard.corner + kDorsalCard.along * 0.99f;
  EXPECT_TRUE(std::any_of(dorsal->fin.vertices.begin(), dorsal->fin.vertices.end(),
                          [&](std::uint32_t i) { return distance(tuna.mesh.positions[i], card_end) < 1e-5f; }));
}

// The body alone, closed and finless, still has no fins: neither count
// nor area invents one.
TEST(FinsOnCards, AClosedBodyWithoutSheetsHasNoFins) {
  FishModel tuna = card_fin_tuna();
  std::vector<bool> keep(triangle_count(tuna.mesh));
  for (std::size_t t = 0; t < keep.size(); ++t) keep[t] = tuna.mesh.parts[tuna.mesh.triangle_part[t]].name != "cards";
  tuna.mesh = keep_triangles(tuna.mesh, keep);
  EXPECT_TRUE(find_fins(tuna, app::mesh_ray_cast(tuna.mesh)).empty());
}

// Refinement's properties: every old vertex stays where it was, the area
// is the same, the refined fins have no edge over the limit, and no crack
// opens (the total length of boundary edges is unchanged, for the body has
// none and each card keeps its outline).
TEST(FinsOnCards, RefiningKeepsTheSurfaceAndLeavesNoLongEdgeAndNoCrack) {
  FishModel tuna = card_fin_tuna();
  const std::vector<FoundFin> found = find_fins(tuna, app::mesh_ray_cast(tuna.mesh));
  const Mesh before = tuna.mesh;
  auto area = [](const Mesh& m) {
    double a = 0;
    for (std::size_t t = 0; t < triangle_count(m); ++t) {
      const Vec3f p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]],
                  p2 = m.positions[m.indices[3 * t + 2]];
      a += 0.5 * double(length(cross(p1 - p0, p2 - p0)));
    }
    return a;
  };
  auto boundary = [](const Mesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (std::size_t t = 0; t < triangle_count(m); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = m.indices[3 * t + std::size_t(k)], b = m.indices[3 * t + std::size_t((k + 1) % 3)];
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    double length_sum = 0;
    for (const auto& [e, count] : edges)
      if (count == 1) length_sum += double(distance(m.positions[e.first], m.positions[e.second]));
    return length_sum;
  };
  ASSERT_TRUE(refine_coarse_fins(tuna, found, 0.02f));
  const Mesh& after = tuna.mesh;
  validate_mesh(after);
  for (std::size_t i = 0; i < before.positions.size(); ++i) ASSERT_EQ(after.positions[i], before.positions[i]);
  EXPECT_NEAR(area(after), area(before), 1e-4 * area(before));
  EXPECT_NEAR(boundary(after), boundary(before), 1e-4 * boundary(before));
  EXPECT_GT(triangle_count(after), triangle_count(before) + 100);
  for (std::size_t t = 0; t < triangle_count(after); ++t) {
    if (after.triangle_part[t] != after.parts.size() - 1) continue;  // a card's only
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(distance(after.positions[after.indices[3 * t + std::size_t(k)]],
                         after.positions[after.indices[3 * t + std::size_t((k + 1) % 3)]]),
                0.02f * tuna.length + 1e-6f);
    }
  }
  // Nothing to refine a second time.
  EXPECT_FALSE(refine_coarse_fins(tuna, found, 0.02f));
}

}  // namespace
}  // namespace finray::fish
