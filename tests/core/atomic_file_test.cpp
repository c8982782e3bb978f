#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>

namespace finray {
namespace {

TEST(AtomicFile, TemporaryIsHiddenSiblingWithSameExtension) {
  const auto tmp = temporary_path_for("/x/y/frame_0001.png");
  EXPECT_EQ(tmp.parent_path(), std::filesystem::path("/x/y"));
  EXPECT_EQ(tmp.extension(), ".png");
  EXPECT_EQ(tmp.filename().string().front(), '.');
}

TEST(AtomicFile, CommitReplacesTargetAndRemovesTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "finray_atomic_test";
  std::filesystem::create_directories(dir);
  const auto target = dir / "a.txt";
  std::ofstream(target) << "old";
  const auto tmp = temporary_path_for(target);
  std::ofstream(tmp) << "new";
  commit_temporary(tmp, target);
  EXPECT_FALSE(std::filesystem::exists(tmp));
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "new");
  EXPECT_THROW(commit_temporary(dir / "missing", dir / "nowhere" / "b.txt"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace finray
