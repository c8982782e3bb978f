// What the command-line tests share: a temporary folder, the real binary
// started and waited for, a tiny shot, and the checks of its refusals.
#pragma once

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "temp_dir.h"

extern char** environ;

namespace finray::cli_testing {

namespace fs = std::filesystem;

using test_support::TempDir;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A running finray; stderr goes to a file.
struct Process {
  pid_t pid = -1;
  fs::path err;
  int wait() {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string stderr_text() const { return slurp(err); }
};

inline Process start(const std::vector<std::string>& args, const fs::path& err, const fs::path& out = "/dev/null") {
  std::vector<std::string> all = {FINRAY_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  Process p;
  p.err = err;
  EXPECT_EQ(posix_spawn(&p.pid, FINRAY_EXE, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return p;
}

struct Result {
  int status;
  std::string err, out;
};
inline Result run(const std::vector<std::string>& args, const fs::path& dir) {
  Process p = start(args, dir / "stderr.txt", dir / "stdout.txt");
  const int status = p.wait();
  return {status, p.stderr_text(), slurp(dir / "stdout.txt")};
}

// A tiny shot that extends the default scene: 6 frames of 64x36.
inline fs::path tiny_scene(const fs::path& dir, int spp = 2) {
  const fs::path scene = dir / "tiny.json";
  write(scene, "{ \"extends\": \"" + std::string(FINRAY_SOURCE_DIR) +
                   "/scenes/tuna_swim.json\",\n"
                   "  \"frames\": { \"count\": 6 },\n"
                   "  \"image\": { \"width\": 64, \"height\": 36, \"spp\": " +
                   std::to_string(spp) +
                   " },\n"
                   "  \"fish\": { \"rings\": 32, \"ring_vertices\": 16 } }\n");
  return scene;
}

inline std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

// What the folder holds, name -> content.
inline std::map<std::string, std::string> folder(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) m[e.path().filename().string()] = slurp(e.path());
  return m;
}

inline void expect_one_line_error(const Result& r, int status, const std::string& contains) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
}

// A refused option: "finray COMMAND: ..." and a line pointing at its --help, status 2.
inline void expect_option_refused(const Result& r, const std::string& command, const std::string& contains) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 2u) << r.err;
  EXPECT_EQ(r.err.rfind("finray " + command + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Run 'finray " + command + " --help' for the options."), std::string::npos) << r.err;
}

// The width and height in a PNG's header.
inline std::pair<int, int> png_size(const fs::path& p) {
  const std::string s = slurp(p);
  auto be32 = [&](std::size_t at) {
    return int((unsigned char)s.at(at)) << 24 | int((unsigned char)s[at + 1]) << 16 |
           int((unsigned char)s[at + 2]) << 8 | int((unsigned char)s[at + 3]);
  };
  return {be32(16), be32(20)};
}

}  // namespace finray::cli_testing
