// Writing a file so that a reader never sees it half-written: write to a
// hidden temporary beside the target, then rename it over the target (rename
// is atomic within one filesystem).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace finray {

// ".NAME.tmpPID.EXT" in the target's folder: unique per process, and keeping
// the extension so that writers that choose a format by it still do.
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

// Renames `tmp` over `target`; on failure removes `tmp` and throws
// std::runtime_error naming the target.
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target);

// Creates the folders above `target` that do not exist yet (an output path
// named on the command line, "out/new/fish.glb"); throws std::runtime_error
// naming the folder and why it cannot be made.
void create_parent_folder(const std::filesystem::path& target);

// Removes `tmp` if it exists, never throwing (for error paths).
void discard_temporary(const std::filesystem::path& tmp) noexcept;

// Writes `path` through `fill(std::ofstream&)` into a temporary beside it,
// then renames it over `path`; throws std::runtime_error when it cannot.
template <class Fill>
void write_text_atomically(const std::filesystem::path& path, Fill&& fill) {
  const std::filesystem::path tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + path.string());
    fill(out);
    if (!out.flush()) {
      discard_temporary(tmp);
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  commit_temporary(tmp, path);
}

}  // namespace finray
