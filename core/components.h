// Union-find over the integers 0..n-1, with path halving: connected
// components of a mesh's vertices, or of any other relation.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace finray {

struct Components {
  std::vector<std::uint32_t> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace finray
