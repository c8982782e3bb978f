// A folder of a test's own, emptied when made and removed after it. ctest
// runs each test in its own process, side by side, so the folder's name
// holds the process id and the test's name (gtest's random seed is the same
// in every process).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace finray::test_support {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name = "test")
      : path(std::filesystem::temp_directory_path() /
             ("finray_" + name + "_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace finray::test_support
