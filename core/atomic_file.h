// Writing a file so that a reader never sees it half-written: write to a
// hidden temporary beside the target, then rename it over the target (rename
// is atomic within one filesystem).
#pragma once

#include <filesystem>

namespace finray {

// ".NAME.tmpPID.EXT" in the target's folder: unique per process, and keeping
// the extension so that writers that choose a format by it still do.
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

// Renames `tmp` over `target`; on failure removes `tmp` and throws
// std::runtime_error naming the target.
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target);

// Removes `tmp` if it exists, never throwing (for error paths).
void discard_temporary(const std::filesystem::path& tmp) noexcept;

}  // namespace finray
