#include "core/atomic_file.h"

#include <unistd.h>

#include <stdexcept>
#include <string>

namespace finray {

std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  // Built by appending: GCC 12 bug 105651 warns falsely on `"." + std::string`.
  std::string name = ".";
  name.append(target.stem().string()).append(".tmp").append(std::to_string(::getpid()));
  name.append(target.extension().string());
  return target.parent_path() / name;
}

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    discard_temporary(tmp);
    throw std::runtime_error("cannot write " + target.string() + ": " + ec.message());
  }
}

void create_parent_folder(const std::filesystem::path& target) {
  const std::filesystem::path folder = target.parent_path();
  if (folder.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create the folder " + folder.string() + " for " + target.filename().string() + ": " + ec.message());
}

void discard_temporary(const std::filesystem::path& tmp) noexcept {
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);
}

}  // namespace finray
