// A fuzz input as the file a user would give: written under `name` (its
// extension chosen by the caller from the content) in a folder of this
// process's own, and removed when done.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace finray::fuzz {

struct InputFile {
  std::filesystem::path path;
  InputFile(const std::string& target, const std::string& name, const std::string& bytes) {
    static const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("finray_" + target + "_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    path = dir / name;
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
};

}  // namespace finray::fuzz
