// The finray command line as a render farm meets it: frames never
// overwritten unasked, interrupts heard, kills resumed, folders shared.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <map>
#include <set>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/scene/scene_file.h"
#include "renderer/image_io.h"
#include "app/cli_fixtures.h"

namespace {

using namespace finray::cli_testing;

TEST(Cli, UnwritableOutputFolderIsARuntimeError) {
  TempDir dir("unwritable");
  write(dir.path / "file", "not a folder");
  // Root may write anywhere, so make the folder impossible instead: below a plain file.
  expect_one_line_error(
      run({"render", tiny_scene(dir.path).string(), "--out", (dir.path / "file" / "frames").string()}, dir.path), 1,
      "cannot create the output folder");
  EXPECT_EQ(slurp(dir.path / "file"), "not a folder");
}

TEST(Cli, ExistingFrameIsNeverOverwrittenWithoutBeingAsked) {
  TempDir dir("exists");
  const fs::path out = dir.path / "frames";
  fs::create_directories(out);
  write(out / "frame_0002.png", "precious");
  const std::string scene = tiny_scene(dir.path).string();
  expect_one_line_error(run({"render", scene, "--out", out.string()}, dir.path), 2,
                        "frame_0002.png already exists: pass --overwrite");
  EXPECT_EQ(folder(out).size(), 1u);  // nothing rendered
  EXPECT_EQ(slurp(out / "frame_0002.png"), "precious");
  // --skip-existing keeps it and renders the rest.
  EXPECT_EQ(run({"render", scene, "--out", out.string(), "--skip-existing", "--quiet"}, dir.path).status, 0);
  EXPECT_EQ(slurp(out / "frame_0002.png"), "precious");
  EXPECT_EQ(folder(out).size(), 6u);
  // --overwrite replaces it.
  EXPECT_EQ(run({"render", scene, "--out", out.string(), "--overwrite", "--quiet", "--frames", "2"}, dir.path).status,
            0);
  EXPECT_NE(slurp(out / "frame_0002.png"), "precious");
}

TEST(Cli, KilledRenderLeavesOnlyCompleteFramesAndResumesIdentically) {
  TempDir dir("kill");
  const std::string scene = tiny_scene(dir.path, 256).string();  // slow enough to be killed mid-frame
  const fs::path ref = dir.path / "ref", out = dir.path / "out";
  ASSERT_EQ(run({"render", scene, "--out", ref.string(), "--quiet"}, dir.path).status, 0);
  const auto expected = folder(ref);
  ASSERT_EQ(expected.size(), 6u);

  Process p = start({"render", scene, "--out", out.string()}, dir.path / "kill.txt");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out / "frame_0001.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(p.pid, SIGKILL);
  p.wait();
  // Only complete frames carry a frame's name, and each equals the uninterrupted render.
  std::size_t frames = 0;
  for (const auto& [name, content] : folder(out))
    if (name.rfind("frame_", 0) == 0) {
      ++frames;
      EXPECT_EQ(content, expected.at(name)) << name;
    }
  EXPECT_GE(frames, 2u);
  EXPECT_LT(frames, 6u) << "the kill came too late to test anything";

  ASSERT_EQ(run({"render", scene, "--out", out.string(), "--skip-existing", "--quiet"}, dir.path).status, 0);
  EXPECT_EQ(folder(out), expected);  // complete, identical, and no claim or temporary left behind
}

TEST(Cli, CtrlCStopsAfterTheFrameInFlight) {
  TempDir dir("sigint");
  const fs::path out = dir.path / "out";
  Process p = start({"render", tiny_scene(dir.path, 256).string(), "--out", out.string()}, dir.path / "int.txt");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out / "frame_0000.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(p.pid, SIGINT);
  EXPECT_EQ(p.wait(), 130);
  const auto left = folder(out);
  for (const auto& [name, content] : left) EXPECT_EQ(name.rfind("frame_", 0), 0u) << name << " left behind";
  EXPECT_LT(left.size(), 6u);
  EXPECT_NE(p.stderr_text().find("finray: stopped"), std::string::npos) << p.stderr_text();
  // Said at once, and how to go on.
  EXPECT_NE(p.stderr_text().find("stopping after the frame in flight"), std::string::npos) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("run the same command with --skip-existing"), std::string::npos) << p.stderr_text();
}

// A farm's scheduler sends SIGTERM, then SIGKILL: a render is stopped at
// once, even in a frame that would take hours (4 x 4 pixels at a billion
// samples, which it says before it starts), and writes nothing half-done.
TEST(Cli, SigtermStopsEvenAHugeFrameWithinASecond) {
  TempDir dir("sigterm");
  const fs::path out = dir.path / "out";
  Process p = start({"render", tiny_scene(dir.path).string(), "--out", out.string(), "--size", "4x4", "--spp",
                     "1000000000", "--frames", "0"},
                    dir.path / "term.txt");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (p.stderr_text().find("rendering 1 frame") == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // well into the frame
  const auto sent = std::chrono::steady_clock::now();
  ::kill(p.pid, SIGTERM);
  EXPECT_EQ(p.wait(), 130);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(), 1.0);
  for (const auto& [name, content] : folder(out)) ADD_FAILURE() << name << " left behind";
  EXPECT_NE(p.stderr_text().find("1.6e+10 camera paths a frame: 13 minutes or more"), std::string::npos)
      << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("stopping now"), std::string::npos) << p.stderr_text();
}

// How many times each frame was rendered, from the processes' logs.
std::map<int, int> rendered_counts(const std::vector<std::string>& logs) {
  std::map<int, int> count;
  const std::regex line(R"(frame +(\d+) +\d+/\d+ +[0-9.]+ s)");
  for (const std::string& log : logs)
    for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) ++count[std::stoi((*it)[1])];
  return count;
}

TEST(Cli, ThreeProcessesShareOneFolderAndRenderEveryFrameOnce) {
  TempDir dir("share");
  const std::string scene = tiny_scene(dir.path, 16).string();
  const fs::path ref = dir.path / "ref";
  ASSERT_EQ(run({"render", scene, "--out", ref.string(), "--quiet"}, dir.path).status, 0);
  const auto expected = folder(ref);
  for (const bool sharded : {true, false}) {
    const fs::path out = dir.path / (sharded ? "sharded" : "claimed");
    std::vector<Process> procs;
    for (int i = 0; i < 3; ++i) {
      std::vector<std::string> args = {"render", scene, "--out", out.string(), "--threads", "1"};
      if (sharded) args.insert(args.end(), {"--shard", std::to_string(i) + "/3"});
      else args.push_back("--skip-existing");  // unsharded: the claims alone share the work
      procs.push_back(start(args, dir.path / ("log" + std::to_string(i) + ".txt")));
    }
    std::vector<std::string> logs;
    for (Process& p : procs) {
      EXPECT_EQ(p.wait(), 0);
      logs.push_back(p.stderr_text());
    }
    const auto counts = rendered_counts(logs);
    EXPECT_EQ(counts.size(), 6u) << (sharded ? "sharded" : "claimed");
    for (const auto& [frame, n] : counts) EXPECT_EQ(n, 1) << "frame " << frame << " rendered " << n << " times";
    EXPECT_EQ(folder(out), expected);
  }
}

}  // namespace
