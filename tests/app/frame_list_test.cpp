#include <gtest/gtest.h>

#include "app/json_reader.h"
#include "app/render_job.h"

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

TEST(FramePath, IsZeroPadded) {
  EXPECT_EQ(frame_path("out/x", 7, "png"), std::filesystem::path("out/x/frame_0007.png"));
}

}  // namespace
}  // namespace finray::app
