// A labelled dataset as a user makes one: the real binary on a small shot,
// and the run-length encoding its masks are written in.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/jobs/labels.h"

namespace finray::app {
namespace {

namespace fs = std::filesystem;

// COCO's order: down the columns, the first run of zeros (empty when the first pixel is in).
TEST(Labels, CocoRunLengthsRunDownTheColumnsFromAZeroRun) {
  // 3 wide, 2 high:  1 0 1
  //                  1 1 0
  const std::vector<std::uint32_t> ids = {1, 0, 1, 1, 1, 0};
  EXPECT_EQ(coco_rle(ids, 3, 2, 1), (std::vector<std::uint32_t>{0, 2, 1, 2, 1}));
  EXPECT_EQ(coco_rle(ids, 3, 2, 0), (std::vector<std::uint32_t>{2, 1, 2, 1}));
  EXPECT_EQ(coco_rle(ids, 3, 2, 7), (std::vector<std::uint32_t>{6}));
}

// The one-pass encoding of every fish against the definition, fish by fish,
// on random images: the runs alternate from zeros, sum to the image, and
// decode to exactly that fish's pixels.
TEST(Labels, EveryFishsRunLengthsInOnePassAreEachFishsOwn) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int w = 1 + int(rng() % 40), h = 1 + int(rng() % 30);
    std::vector<std::uint32_t> ids(std::size_t(w * h));
    for (auto& id : ids) id = rng() % 3 ? 0 : 1 + rng() % 5;
    const auto all = coco_rles(ids, w, h);
    for (std::uint32_t id = 1; id <= 5; ++id) {
      std::vector<std::uint8_t> decoded;
      bool in = false;
      const auto found = all.find(id);
      if (found == all.end()) {
        EXPECT_EQ(std::count(ids.begin(), ids.end(), id), 0);
        continue;
      }
      for (std::uint32_t run : found->second) decoded.insert(decoded.end(), run, in), in = !in;
      ASSERT_EQ(decoded.size(), ids.size());
      for (int x = 0; x < w; ++x)
        for (int y = 0; y < h; ++y) EXPECT_EQ(decoded[std::size_t(x * h + y)], ids[std::size_t(y * w + x)] == id);
    }
  }
}

struct Dir {
  fs::path path = fs::temp_directory_path() / ("finray_labels_" + std::to_string(::getpid()));
  Dir() { fs::remove_all(path), fs::create_directories(path); }
  ~Dir() { fs::remove_all(path); }
};

int finray(const std::string& args, const fs::path& err) {
  const int status = std::system((std::string(FINRAY_EXE) + " " + args + " 2> " + err.string()).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ostringstream s;
  s << std::ifstream(p, std::ios::binary).rdbuf();
  return s.str();
}

fs::path tiny_shot(const fs::path& dir) {
  const fs::path scene = dir / "shot.json";
  std::ofstream(scene) << "{ \"extends\": \"" FINRAY_SOURCE_DIR
                          "/scenes/tuna_swim.json\",\n"
                          "  \"frames\": { \"count\": 4 },\n"
                          "  \"image\": { \"width\": 96, \"height\": 54, \"spp\": 2 },\n"
                          "  \"fish\": { \"rings\": 32, \"ring_vertices\": 16 } }\n";
  return scene;
}

// Each image listed is written, with its fish's annotation; a dataset resumed
// after a frame was lost is the same dataset.
TEST(Labels, ADatasetListsWhatIsWrittenAndResumesToTheSameFiles) {
  Dir dir;
  const fs::path out = dir.path / "set", err = dir.path / "err.txt";
  const std::string scene = tiny_shot(dir.path).string();
  ASSERT_EQ(finray("dataset " + scene + " --out " + out.string() + " --quiet", err), 0) << slurp(err);
  const std::string first = slurp(out / "annotations.json");
  const nlohmann::json coco = nlohmann::json::parse(first);
  ASSERT_EQ(coco["images"].size(), 4u);
  ASSERT_EQ(coco["annotations"].size(), 4u);  // the one fish, seen in each
  EXPECT_EQ(coco["categories"][0]["name"], "tuna");
  EXPECT_EQ(coco["categories"][0]["keypoints"].size(), kLabelKeypoints.size());
  for (const nlohmann::json& a : coco["annotations"]) {
    EXPECT_EQ(a["keypoints"].size(), 3 * kLabelKeypoints.size());
    EXPECT_GT(a["area"].get<int>(), 100);
    EXPECT_GE(a["num_keypoints"].get<int>(), 7);  // a tuna has all but, seen from the side, its far parts hidden
  }
  EXPECT_FALSE(fs::exists(out / "mot.txt"));  // one fish: nothing to track apart
  const nlohmann::json labels = nlohmann::json::parse(slurp(labels_path(out, 2)));
  EXPECT_EQ(labels["fish"][0]["midline"].size(), 16u);
  // A frame lost, and the shard that would render it again not run yet:
  // the gathered files list only what is there.
  fs::remove(out / "frame_0002.png");
  ASSERT_EQ(finray("dataset " + scene + " --out " + out.string() + " --shard 1/2 --skip-existing --quiet", err), 0)
      << slurp(err);
  EXPECT_FALSE(fs::exists(out / "frame_0002.png"));
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "annotations.json"))["images"].size(), 3u);
  // Resumed: the same dataset, byte for byte.
  ASSERT_EQ(finray("dataset " + scene + " --out " + out.string() + " --skip-existing --quiet", err), 0) << slurp(err);
  EXPECT_EQ(slurp(out / "annotations.json"), first);
}

// Shots varied and shared between two processes give the dataset one
// process gives; one process alone lists only the shots it wrote.
TEST(Labels, ShotsSharedBetweenProcessesMakeTheSameDataset) {
  Dir dir;
  const fs::path err = dir.path / "err.txt", varied = dir.path / "varied.json";
  tiny_shot(dir.path);
  std::ofstream(varied)
      << "{ \"extends\": \"shot.json\", \"frames\": { \"count\": 2 },\n"
         "  \"variations\": { \"count\": 3, \"fish\": [\"tuna\", \"horse_mackerel\"],\n"
         "    \"length\": [0.5, 1.0], \"camera_azimuth\": [-20, 20], \"sun_elevation\": [30, 80] } }\n";
  const std::string scene = varied.string(), one = (dir.path / "one").string(), two = (dir.path / "two").string();
  ASSERT_EQ(finray("dataset " + scene + " --out " + one + " --quiet", err), 0) << slurp(err);
  const nlohmann::json coco = nlohmann::json::parse(slurp(fs::path(one) / "annotations.json"));
  EXPECT_EQ(coco["images"].size(), 6u);
  EXPECT_EQ(coco["images"][2]["file_name"], "shot_0001/frame_0000.png");
  EXPECT_EQ(coco["images"][2]["id"], 3);
  ASSERT_EQ(finray("dataset " + scene + " --out " + two + " --shard 0/2 --quiet", err), 0) << slurp(err);
  const nlohmann::json half = nlohmann::json::parse(slurp(fs::path(two) / "annotations.json"));
  ASSERT_EQ(half["images"].size(), 4u);  // shots 0 and 2
  EXPECT_EQ(half["images"][2]["file_name"], "shot_0002/frame_0000.png");
  EXPECT_FALSE(fs::exists(fs::path(two) / "shot_0001"));
  ASSERT_EQ(finray("dataset " + scene + " --out " + two + " --shard 1/2 --quiet", err), 0) << slurp(err);
  EXPECT_EQ(slurp(fs::path(two) / "annotations.json"), slurp(fs::path(one) / "annotations.json"));
  for (const char* shot : {"shot_0000", "shot_0001", "shot_0002"}) {
    EXPECT_EQ(slurp(fs::path(two) / shot / "shot.json"), slurp(fs::path(one) / shot / "shot.json"));
    EXPECT_EQ(slurp(fs::path(two) / shot / "frame_0001.png"), slurp(fs::path(one) / shot / "frame_0001.png"));
  }
}

TEST(Labels, WhatCannotWorkIsRefusedBeforeRendering) {
  Dir dir;
  const fs::path err = dir.path / "err.txt", out = dir.path / "frames";
  const std::string scene = tiny_shot(dir.path).string();
  EXPECT_EQ(finray("dataset " + scene + " --out " + out.string() + " --video " + out.string() + ".mp4", err), 2);
  EXPECT_NE(slurp(err).find("finray dataset: --video: a dataset's shots make no video"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(finray("dataset " + scene + " --out " + out.string() + " --count 2 --frames 3-1", err), 2);
  EXPECT_NE(slurp(err).find("finray dataset: "), std::string::npos) << slurp(err);
  EXPECT_EQ(finray("dataset " + scene + " --count 2", err), 2);  // --out is the dataset's folder: always given
  EXPECT_NE(slurp(err).find("--out is required"), std::string::npos) << slurp(err);
  EXPECT_EQ(finray("render " + scene + " --labels --format png --out " + out.string(), err), 2);
  EXPECT_NE(slurp(err).find("finray render: the labels are layers of the EXR frames: give --format exr or both"),
            std::string::npos)
      << slurp(err);
  EXPECT_FALSE(fs::exists(out));
  const fs::path png = dir.path / "png.json";
  std::ofstream(png) << "{ \"extends\": \"shot.json\",\n  \"output\": { \"labels\": true } }\n";
  EXPECT_EQ(finray("validate " + png.string(), err), 2);
  EXPECT_NE(slurp(err).find("png.json:2:"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("give \"format\": \"exr\" or \"both\""), std::string::npos) << slurp(err);
}

}  // namespace
}  // namespace finray::app
