#include <gtest/gtest.h>

#include <map>

#include "app/jobs/frame_list.h"
#include "app/scene/json_reader.h"
#include "app/jobs/render_job.h"
#include "app/jobs/shard.h"

namespace finray::app {
namespace {

TEST(FrameList, Forms) {
  EXPECT_EQ(parse_frame_list("3", 48), (std::vector<int>{3}));
  EXPECT_EQ(parse_frame_list("0-3", 48), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(parse_frame_list("0-8:4", 48), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(parse_frame_list("8,0,4,4", 48), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(parse_frame_list("0-47", 48).size(), 48u);
}

TEST(FrameList, Errors) {
  for (const char* bad : {"", "a", "3-1", "0-48", "1:0", "-2", "1,,2", "99999999999"})
    EXPECT_THROW(parse_frame_list(bad, 48), SceneError) << bad;
}

TEST(Shard, FromFlagOrArrayJobEnvironment) {
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  const Shard flag = resolve_shard("1/3", env({{"SLURM_ARRAY_TASK_ID", "2"}}));
  EXPECT_EQ(flag.index, 1);  // the flag wins
  EXPECT_EQ(flag.count, 3);
  const Shard slurm = resolve_shard(
      "", env({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(slurm.index, 1);
  EXPECT_EQ(slurm.count, 4);
  const Shard k8s = resolve_shard("", env({{"JOB_COMPLETION_INDEX", "2"}, {"FINRAY_SHARD_COUNT", "8"}}));
  EXPECT_EQ(k8s.index, 2);
  EXPECT_EQ(k8s.count, 8);
  EXPECT_EQ(resolve_shard("", env({})).count, 1);
  EXPECT_THROW(resolve_shard("", env({{"JOB_COMPLETION_INDEX", "2"}})), SceneError);
  EXPECT_THROW(resolve_shard("", env({{"JOB_COMPLETION_INDEX", "9"}, {"FINRAY_SHARD_COUNT", "8"}})), SceneError);
  for (const char* bad : {"3", "3/3", "a/2", "1/0", "-1/2"})
    EXPECT_THROW(resolve_shard(bad, env({})), SceneError) << bad;
  EXPECT_EQ(shard_frames({0, 1, 2, 3, 4, 5, 6}, {1, 3}), (std::vector<int>{1, 4}));
}

TEST(FramePath, IsZeroPadded) {
  EXPECT_EQ(frame_path("out/x", 7, "png"), std::filesystem::path("out/x/frame_0007.png"));
}

}  // namespace
}  // namespace finray::app
