// The worker threads a command may use: oneTBB's parallelism limited to
// `threads` while a ThreadLimit lives (0: every core). The renderer gives
// Embree's BVH builder the same count (render::Renderer's constructor).
#pragma once

#include <tbb/global_control.h>

#include <cstddef>
#include <optional>

namespace finray::app {

class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
    if (threads > 0) limit_.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  }

 private:
  std::optional<tbb::global_control> limit_;
};

}  // namespace finray::app
