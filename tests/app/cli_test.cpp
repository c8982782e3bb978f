// The finray command line as a user meets it: the real binary, real files.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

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

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("finray_cli_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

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

Process start(const std::vector<std::string>& args, const fs::path& err, const fs::path& out = "/dev/null") {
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
Result run(const std::vector<std::string>& args, const fs::path& dir) {
  Process p = start(args, dir / "stderr.txt", dir / "stdout.txt");
  const int status = p.wait();
  return {status, p.stderr_text(), slurp(dir / "stdout.txt")};
}

// A tiny shot that extends the default scene: 6 frames of 64x36.
fs::path tiny_scene(const fs::path& dir, int spp = 2) {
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

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

// What the folder holds, name -> content.
std::map<std::string, std::string> folder(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) m[e.path().filename().string()] = slurp(e.path());
  return m;
}

void expect_one_line_error(const Result& r, int status, const std::string& contains) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
}

// A refused option: "finray COMMAND: ..." and a line pointing at its --help, status 2.
void expect_option_refused(const Result& r, const std::string& command, const std::string& contains) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lines(r.err), 2u) << r.err;
  EXPECT_EQ(r.err.rfind("finray " + command + ": ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Run 'finray " + command + " --help' for the options."), std::string::npos) << r.err;
}

// The width and height in a PNG's header.
std::pair<int, int> png_size(const fs::path& p) {
  const std::string s = slurp(p);
  auto be32 = [&](std::size_t at) {
    return int((unsigned char)s.at(at)) << 24 | int((unsigned char)s[at + 1]) << 16 |
           int((unsigned char)s[at + 2]) << 8 | int((unsigned char)s[at + 3]);
  };
  return {be32(16), be32(20)};
}

TEST(Cli, FiguresRenderComposeAndMakeAContactSheet) {
  TempDir dir("figures");
  const std::string base = std::string(FINRAY_SOURCE_DIR) + "/scenes/figures/";
  write(dir.path / "fig_one.json", "{ \"extends\": \"" + base + "fig_3_1.json\" }");
  write(dir.path / "fig_strip.json", "{ \"extends\": \"" + base + "fig_3_5.json\" }");
  const fs::path out = dir.path / "out";
  const Result r =
      run({"figures", "--scenes", dir.path.string(), "--out", out.string(), "--size", "48x24", "--spp", "2", "--quiet"},
          dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(png_size(out / "fig_one.png"), std::make_pair(48 + 2 * 6, 24 + 2 * 6));
  EXPECT_EQ(png_size(out / "fig_strip.png"), std::make_pair(48 + 2 * 6, 5 * 24 + 6 * 6));  // 5 panels in a column
  EXPECT_TRUE(fs::exists(out / "contact_sheet.png"));
  // Only some, and names that are not there.
  fs::remove_all(out);
  ASSERT_EQ(run({"figures", "--scenes", dir.path.string(), "--out", out.string(), "--size", "48x24", "--spp", "1",
                 "--only", "fig_one", "--quiet"},
                dir.path)
                .status,
            0);
  EXPECT_FALSE(fs::exists(out / "fig_strip.png"));
  expect_one_line_error(run({"figures", "--scenes", dir.path.string(), "--only", "fig_nope"}, dir.path), 2,
                        "--only: not every figure named");
  // A figure scene without a figure.
  write(dir.path / "fig_plain.json", "{ \"extends\": \"" + base + "base.json\" }");
  expect_one_line_error(run({"figures", "--scenes", dir.path.string(), "--out", out.string()}, dir.path), 2,
                        "fig_plain.json: a figure scene needs a \"figure\" block");
}

TEST(Cli, ExportsTheSwimAsGltf) {
  TempDir dir("gltf");
  const fs::path scene = tiny_scene(dir.path);
  const fs::path glb = dir.path / "fish.glb";
  ASSERT_EQ(run({"export", scene.string(), "--gltf", glb.string()}, dir.path).status, 0);
  EXPECT_EQ(slurp(glb).substr(0, 4), "glTF");  // the binary container's magic
  const Result baked =
      run({"export", scene.string(), "--gltf", (dir.path / "shot.gltf").string(), "--frames", "0-5"}, dir.path);
  EXPECT_EQ(baked.status, 0) << baked.err;
  EXPECT_NE(baked.err.find("6 frames"), std::string::npos) << baked.err;
  expect_option_refused(run({"export", scene.string()}, dir.path), "export", "give one output");
  expect_one_line_error(run({"export", scene.string(), "--gltf", (dir.path / "fish.fbx").string()}, dir.path), 2,
                        "must end in .glb or .gltf");
  expect_one_line_error(
      run({"export", scene.string(), "--obj", (dir.path / "a.obj").string(), "--frames", "0-2"}, dir.path), 2,
      "--frames and --keys go with --gltf");
  expect_one_line_error(run({"export", scene.string(), "--gltf", glb.string(), "--frames", "0-99"}, dir.path), 2, "99");
}

TEST(Cli, BadScenesGiveOneLineErrorsAndStatus2) {
  TempDir dir("bad");
  const std::string out = (dir.path / "frames").string();
  const std::pair<std::string, std::string> cases[] = {
      {"{ \"image\": { \"width\": 8, } ", "bad.json:1:"},  // malformed JSON
      {"{ \"image\": { \"width\": \"8\" } }", "bad.json:1:14: error: \"width\" must be a whole number"},
      {"{ \"imag\": {} }", "bad.json:1:3: error: unknown key \"imag\" (did you mean \"image\"?)"},
      {"{ \"image\": { \"max_depth\": 99 } }", "bad.json:1:14: error: \"max_depth\" = 99 is out of range"},
      {"{ \"image\": { \"spp\": -3 } }", "bad.json:1:14: error: \"spp\" = -3 is out of range"},
      {"{ \"extends\": \"missing.json\" }", "bad.json:1:3: error: cannot open"},
      {"{ \"fish\": { \"model\": \"nowhere.gltf\" } }", "bad.json:1:13: error: model file"},  // missing mesh
      {"{ \"fish\": { \"model\": \"junk.gltf\" } }", "junk.gltf: not a readable glTF 2.0 file"},
  };
  write(dir.path / "junk.gltf", "{ \"asset\": 7 ]");
  for (const auto& [text, message] : cases) {
    write(dir.path / "bad.json", text);
    expect_one_line_error(run({"render", (dir.path / "bad.json").string(), "--out", out}, dir.path), 2, message);
    EXPECT_EQ(run({"validate", (dir.path / "bad.json").string()}, dir.path).status, 2);
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a bad scene";
  }
}

// --preview without --frames renders the shot's first, middle and last
// frames, at half size.
TEST(Cli, PreviewLooksAtTheFirstMiddleAndLastFrames) {
  TempDir dir("preview");
  const fs::path scene = dir.path / "shot.json";
  write(scene, R"({"frames": {"count": 9}, "image": {"width": 32, "height": 18, "spp": 2},
                   "fish": {"rings": 16, "ring_vertices": 8}})");
  const fs::path out = dir.path / "frames";
  const Result r = run({"render", scene.string(), "--preview", "--out", out.string()}, dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("3 frame(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at 16x9"), std::string::npos) << r.err;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".png") files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frame_0000.png", "frame_0004.png", "frame_0008.png"}));
}

// The denoiser estimates each pixel's noise from its samples: --denoise
// with one sample a pixel is refused, and a preview takes two at least.
TEST(Cli, DenoisingNeedsTwoSamplesAPixel) {
  TempDir dir("denoise-spp");
  const fs::path scene = dir.path / "shot.json";
  write(scene, R"({"frames": {"count": 1}, "image": {"width": 32, "height": 18, "spp": 1},
                   "fish": {"rings": 16, "ring_vertices": 8}})");
  const std::string out = (dir.path / "frames").string();
  expect_option_refused(run({"render", scene.string(), "--denoise", "--out", out}, dir.path), "render",
                        finray::app::kDenoiseNeedsSamples);
  EXPECT_FALSE(fs::exists(out));
  const Result preview = run({"render", scene.string(), "--preview", "--out", out}, dir.path);
  ASSERT_EQ(preview.status, 0) << preview.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "frame_0000.png"));
}

// What --video needs is checked before the first sample: EXR frames alone,
// or frames with gaps, are refused with nothing written.
TEST(Cli, VideoWithoutPngFramesIsRefusedBeforeRendering) {
  TempDir dir("video-exr");
  const fs::path scene = tiny_scene(dir.path);
  const std::string out = (dir.path / "frames").string(), video = (dir.path / "shot.mp4").string();
  expect_option_refused(run({"render", scene.string(), "--format", "exr", "--video", video, "--out", out}, dir.path),
                        "render", finray::app::kVideoNeedsPng);
  expect_option_refused(run({"render", scene.string(), "--frames", "0,2", "--video", video, "--out", out}, dir.path),
                        "render", "--frames 0,2 is not one");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(video));
}

// A camera that does not see the fish is found before rendering: validate
// warns (status 0), saying where the fish is; a camera that sees it does not.
TEST(Cli, ValidateWarnsWhenTheCameraDoesNotSeeTheFish) {
  TempDir dir("framing");
  auto validate = [&](const std::string& camera) {
    write(dir.path / "shot.json", R"({"camera": )" + camera + R"(, "fish": {"rings": 16, "ring_vertices": 8}})");
    return run({"validate", (dir.path / "shot.json").string()}, dir.path);
  };
  const Result away = validate(R"({"position": [0, 0, 3], "look_at": [0, 0, 6]})");
  EXPECT_EQ(away.status, 0);
  EXPECT_NE(away.err.find("behind the camera"), std::string::npos) << away.err;
  EXPECT_NE(away.err.find("aim camera.look_at at it"), std::string::npos) << away.err;
  const Result far = validate(R"({"position": [0, 0, 300]})");
  EXPECT_NE(far.err.find("of the image's height"), std::string::npos) << far.err;
  const Result seen = validate(R"({"position": [0, 0, 3]})");
  EXPECT_EQ(seen.status, 0);
  EXPECT_EQ(seen.err.find("warning"), std::string::npos) << seen.err;
}

// A broken model file of any format Assimp reads is one line naming the
// file and status 2, never a crash: random bytes, an index past the
// vertices, a file cut short.
TEST(Cli, BrokenModelFilesAreOneLineErrors) {
  TempDir dir("models");
  std::string noise(3000, '\0');
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = char((i * 2654435761u) >> 13);
  const std::pair<const char*, std::string> files[] = {
      {"noise.obj", noise},
      {"noise.stl", noise},
      {"noise.ply", noise},
      {"noise.fbx", noise},
      {"noise.dae", noise},
      {"bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n"},
      {"cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"},
  };
  for (const auto& [name, bytes] : files) {
    write(dir.path / name, bytes);
    write(dir.path / "shot.json", std::string(R"({"fish": {"model": ")") + name + "\"}}");
    expect_one_line_error(run({"validate", (dir.path / "shot.json").string()}, dir.path), 2, name);
  }
}

TEST(Cli, BadArgumentsGiveStatus2) {
  TempDir dir("args");
  const std::string scene = tiny_scene(dir.path).string(), out = (dir.path / "frames").string();
  expect_option_refused(run({"render", scene, "--out", out, "--frames", "5-3"}, dir.path), "render", "runs backwards");
  expect_option_refused(run({"render", scene, "--out", out, "--frames", "9"}, dir.path), "render",
                        "past the shot's last");
  expect_option_refused(run({"render", scene, "--out", out, "--size", "64by36"}, dir.path), "render", "WIDTHxHEIGHT");
  // A size that is well formed but too large names the limit, not the form.
  expect_option_refused(run({"render", scene, "--out", out, "--size", "100000x100000"}, dir.path), "render",
                        "--size 100000x100000: each side is 1 to 16384 pixels");
  expect_option_refused(run({"render", scene, "--out", out, "--shard", "3/3"}, dir.path), "render", "--shard");
  expect_option_refused(run({"render", scene, "--out", out, "--skip-existing", "--overwrite"}, dir.path), "render",
                        "exclude each other");
  EXPECT_EQ(run({"render", scene, "--out", out, "--spp", "-3"}, dir.path).status, 2);
  EXPECT_EQ(run({"render"}, dir.path).status, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run({"--version"}, dir.path).status, 0);
}

// Every bad value, command and option gets finray's own line (and a second
// pointing at --help), status 2, and a "did you mean" where a name is near.
TEST(Cli, UsageErrorsSpeakPlainlyAndSuggest) {
  TempDir dir("usage");
  const std::string scene = tiny_scene(dir.path).string(), out = (dir.path / "frames").string();
  auto expect = [&](std::vector<std::string> args, const std::string& first_line) {
    const Result r = run(args, dir.path);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')), first_line);
    EXPECT_EQ(lines(r.err), 2u) << r.err;
  };
  expect({"render", scene, "--out", out, "--spp", "2.5"},
         "finray render: --spp must be a whole number of at least 1, not 2.5");
  expect({"render", scene, "--out", out, "--spp", "-3"},
         "finray render: --spp must be a whole number of at least 1, not -3");
  expect({"render", scene, "--out", out, "--spp", "0"},
         "finray render: --spp must be a whole number of at least 1, not 0");
  expect({"render", scene, "--threads", "two"},
         "finray render: --threads must be a whole number of at least 0, not two");
  expect({"render", scene, "--noise-threshold", "2"},
         "finray render: --noise-threshold must be a number from 0 to 1, not 2");
  expect({"render", scene, "--format", "exrr"},
         "finray render: --format must be one of png, exr, both, not exrr (did you mean exr?)");
  expect({"rendr", scene}, "finray: no command \"rendr\" (did you mean render?)");
  expect({"bench", "rendr"}, "finray bench: no command \"rendr\" (did you mean render?)");
  expect({"render", scene, "--fames", "0"}, "finray render: no option --fames (did you mean --frames?)");
  // Other renderers' words for an option.
  expect({"render", scene, "--sample", "4"}, "finray render: no option --sample (did you mean --spp?)");
  expect({"render", scene, "--resolution", "64x36"}, "finray render: no option --resolution (did you mean --size?)");
  expect({"render", scene, "-o", out}, "finray render: no option -o (did you mean --out?)");
  expect({"render"}, "finray render: no scene file given: finray render SCENE.json");
  expect({},
         "finray: no command given: finray "
         "render|dataset|validate|info|stats|report|bench|figures|export|fish-from-photo");
  EXPECT_FALSE(fs::exists(out));
  const Result help = run({"--help"}, dir.path);
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Exit status: 0 done; 1 a runtime error"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("130 stopped by Ctrl-C"), std::string::npos) << help.out;
  for (const char* command :
       {"render", "dataset", "validate", "info", "stats", "report", "bench", "figures", "export", "fish-from-photo"})
    EXPECT_NE(help.out.find(std::string("  ") + command + " "), std::string::npos) << command << " is not in --help";
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  EXPECT_NE(run({"render", "--help"}, dir.path).out.find("0, the default: every core"), std::string::npos);
}

// Every scene the README, docs/usage.md and --help name is in the repository
// and validates on its own (no ../shared, no model that only this machine has).
TEST(Cli, EveryScenePeopleAreShownIsHereAndValidates) {
  TempDir dir("shown");
  const fs::path source = FINRAY_SOURCE_DIR;
  std::set<std::string> scenes;
  // (Not a quoted error's "scenes/shot.json:12:7": an example of a message.)
  const std::regex named(R"((scenes/[A-Za-z0-9_/.-]+\.json)(?!:\d))");
  for (const std::string& text :
       {run({"--help"}, dir.path).out, slurp(source / "README.md"), slurp(source / "docs/usage.md")})
    for (auto m = std::sregex_iterator(text.begin(), text.end(), named); m != std::sregex_iterator(); ++m)
      scenes.insert((*m)[1].str());
  EXPECT_GE(scenes.size(), 5u);
  for (const std::string& scene : scenes) {
    ASSERT_TRUE(fs::exists(source / scene)) << scene << " is named but not here";
    const Result v = run({"validate", (source / scene).string()}, dir.path);
    EXPECT_EQ(v.status, 0) << scene << ": " << v.err;
  }
}

// Every command line the README and --help show runs as shown, from the
// repository alone. Each runs small and writes into a temporary folder: a
// render's frames, size and samples are cut down and every output redirected;
// the user's own files (my_shot.json, my_fish.jpg) are stood in for by ours.
std::vector<std::vector<std::string>> commands_shown(const std::string& help, const std::string& readme) {
  std::vector<std::string> lines_shown;
  std::istringstream h(help.substr(help.find("Examples:")));
  for (std::string line; std::getline(h, line);)
    if (line.rfind("  finray ", 0) == 0) lines_shown.push_back(line.substr(9, line.find("   ") - 9));
  std::istringstream r(readme);
  for (std::string line; std::getline(r, line);)
    for (std::size_t at = line.find("$F "); at != std::string::npos; at = line.find("$F ", at + 3)) {
      std::string command = line.substr(at + 3, line.find_first_of(";#", at) - at - 3);
      lines_shown.push_back(command);
    }
  std::vector<std::vector<std::string>> commands;
  for (const std::string& line : lines_shown) {
    std::istringstream words(line);
    std::vector<std::string> args{std::istream_iterator<std::string>(words), {}};
    if (!args.empty()) commands.push_back(args);
  }
  return commands;
}

TEST(Cli, EveryCommandPeopleAreShownRuns) {
  TempDir dir("commands");
  const fs::path source = FINRAY_SOURCE_DIR;
  const auto commands = commands_shown(run({"--help"}, dir.path).out, slurp(source / "README.md"));
  EXPECT_GE(commands.size(), 9u);
  const std::string scene = tiny_scene(dir.path).string();
  std::set<std::string> verbs;
  int n = 0;
  for (std::vector<std::string> args : commands) {
    const fs::path out = dir.path / ("run" + std::to_string(n++));
    auto set = [&](const std::string& option, const std::string& value) {
      const auto at = std::find(args.begin(), args.end(), option);
      if (at == args.end()) args.insert(args.end(), {option, value});
      else *std::next(at) = value;
    };
    for (std::string& a : args)
      if (a == "my_shot.json") a = scene;
      else if (a.starts_with("scenes/")) a = (source / a).string();
      else if (a.ends_with(".jpg") && !fs::exists(source / a))
        a = (source / "scenes/photo/barramundi_side.jpg").string();
    const std::string verb = args[0];
    verbs.insert(verb);
    const bool help = std::find(args.begin(), args.end(), "--help") != args.end();
    const bool renders = verb == "render" || verb == "dataset";
    if (renders && !help) {
      set("--frames", "0-1"), set("--size", "32x18"), set("--spp", "2"), set("--out", out.string());
      if (std::find(args.begin(), args.end(), "--video") != args.end()) set("--video", (out.string() + ".mp4"));
    } else if (verb == "report" || verb == "fish-from-photo") {
      set("--out", verb == "report" ? out.string() : (out / "new folder" / "fish.glb").string());
    }
    std::string shown;
    for (const std::string& a : args) shown += " " + a;
    const Result r = run(args, dir.path);
    EXPECT_EQ(r.status, 0) << "finray" << shown << ": " << r.err;
    if (renders && !help) {
      EXPECT_TRUE(fs::exists(out / "frame_0001.png")) << shown;
    }
  }
  for (const char* verb : {"render", "dataset", "validate", "info", "report", "fish-from-photo", "--help"})
    EXPECT_TRUE(verbs.count(verb)) << verb << " is not shown";
}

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

TEST(Cli, InfoAndValidate) {
  TempDir dir("info");
  const std::string scene = tiny_scene(dir.path).string();
  const Result v = run({"validate", scene}, dir.path);
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(run({"info", scene, "--json"}, dir.path).status, 0);
}

// finray report's page in headless Chromium (software WebGL): it loads with
// no error, its 3D view draws the fish (the view's pixels, taken from the
// page, compared with a reference within a threshold), and its plots carry
// the numbers `finray stats --json` prints.
std::vector<unsigned char> from_base64(const std::string& s) {
  std::vector<unsigned char> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : s) {
    const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(t, c);
    if (!at || c == 0) continue;
    bits = bits << 6 | std::uint32_t(at - t), count += 6;
    if (count >= 8) out.push_back((unsigned char)(bits >> (count - 8) & 0xff)), count -= 8;
  }
  return out;
}
// The value of the first `key="value"` in the page (found by hand: std::regex
// recurses per character and overflows the stack on a long value).
std::string attribute(const std::string& dom, const std::string& key) {
  const std::size_t at = dom.find(key + "=\"");
  if (at == std::string::npos) return "";
  const std::size_t from = at + key.size() + 2;
  return dom.substr(from, dom.find('"', from) - from);
}

TEST(Cli, ReportPageLoadsDrawsTheFishAndCarriesTheStats) {
  const fs::path three = fs::path(FINRAY_SOURCE_DIR) / "tools/node_modules/three/build/three.min.js";
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium)";
  if (!fs::exists(three)) GTEST_SKIP() << three << " is absent: scripts/install-deps fetches three.js";
  TempDir dir("report");
  tiny_scene(dir.path);
  const fs::path scene = dir.path / "shot.json";
  write(scene, "{ \"extends\": \"tiny.json\", \"output\": { \"dir\": \"frames\", \"format\": \"both\" } }\n");
  ASSERT_EQ(run({"render", scene.string(), "--quiet"}, dir.path).status, 0);
  const Result report = run({"report", scene.string()}, dir.path);
  ASSERT_EQ(report.status, 0) << report.err;
  const fs::path page = dir.path / "frames/report.html";
  ASSERT_TRUE(fs::exists(page));

  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --use-gl=swiftshader "
      "--enable-unsafe-swiftshader --window-size=1500,1700 --virtual-time-budget=10000 "
      "--enable-logging=stderr --v=0 --dump-dom 'file://" +
      page.string() + "#still' >" + (dir.path / "dom.html").string() + " 2>" + (dir.path / "console.txt").string();
  ASSERT_EQ(std::system(chromium.c_str()), 0) << slurp(dir.path / "console.txt");
  const std::string dom = slurp(dir.path / "dom.html"), console = slurp(dir.path / "console.txt");
  EXPECT_EQ(attribute(dom, "data-errors"), "0") << console;
  for (const std::regex& bad : {std::regex("CONSOLE.*Uncaught"), std::regex("ERROR:CONSOLE")})
    EXPECT_FALSE(std::regex_search(console, bad)) << console;

  // The 3D view: the fish covers part of it, as in the reference.
  const double covered = std::atof(attribute(dom, "data-view3d").c_str());
  EXPECT_GT(covered, 0.02) << attribute(dom, "data-view3d");
  EXPECT_LT(covered, 0.5);
  const std::string png = attribute(dom, "data-view3d-png");
  ASSERT_EQ(png.rfind("data:image/png;base64,", 0), 0u);
  const std::vector<unsigned char> bytes = from_base64(png.substr(png.find(',') + 1));
  const finray::render::Image view = finray::render::read_image(bytes, "image/png", "the 3D view");
  const fs::path reference = fs::path(FINRAY_SOURCE_DIR) / "tests/golden/report_view3d.png";
  if (std::getenv("FINRAY_WRITE_REPORT_REFERENCE"))
    std::ofstream(reference, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const finray::render::Image want = finray::render::read_image(reference);
  ASSERT_EQ(view.width, want.width);
  ASSERT_EQ(view.height, want.height);
  double diff = 0;
  for (std::size_t i = 0; i < view.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) diff += std::abs(double(view.pixels[i][c]) - double(want.pixels[i][c]));
  EXPECT_LT(diff / double(3 * view.pixels.size()), 0.01) << "mean absolute difference from " << reference;

  // The plots carry the stats' numbers, exactly.
  const Result stats = run({"stats", scene.string(), "--json"}, dir.path);
  ASSERT_EQ(stats.status, 0);
  const nlohmann::json j = nlohmann::json::parse(stats.out);
  for (const char* series : {"tail_amplitude", "head_amplitude"}) {
    const std::size_t at = dom.find(std::string("data-series=\"") + series + "\"");
    ASSERT_NE(at, std::string::npos) << series;
    std::vector<double> values;
    std::stringstream list(attribute(dom.substr(at), "data-values"));
    for (std::string v; std::getline(list, v, ',');) values.push_back(std::stod(v));
    ASSERT_EQ(values.size(), j["frames"].size()) << series;
    for (std::size_t k = 0; k < values.size(); ++k)
      EXPECT_EQ(values[k], j["frames"][k][series].get<double>()) << series;
  }
  EXPECT_NE(dom.find("data-series=\"amplitude_profile\""), std::string::npos);
  // The legend names each series beside its swatch.
  EXPECT_TRUE(std::regex_search(
      dom, std::regex(
               R"(<line [^>]*stroke="#c0392b"[^>]*stroke-width="3"[^>]*>(</line>)?\s*<text [^>]*data-legend="tail")")))
      << "no swatch before the legend \"tail\"";
  // What is kept by construction is said in a line, not plotted as rounding noise.
  for (const char* kept : {"body_length_change", "fin_root_max_displacement"}) {
    EXPECT_EQ(dom.find(std::string("data-series=\"") + kept + "\""), std::string::npos) << kept;
    const std::size_t at = dom.find(std::string("data-floor=\"") + kept + "\"");
    ASSERT_NE(at, std::string::npos) << kept;
    EXPECT_NE(dom.find("kept within", at), std::string::npos) << kept;
  }
  EXPECT_NE(dom.find("Frame times (ms, from the EXR frames)"), std::string::npos);
  EXPECT_NE(dom.find("frame_0005.png"), std::string::npos);  // the flipbook's last frame
}

// A shared scene file chooses its output folder's name, and the page names
// it (the video beside it): as text, never as markup that would run.
TEST(Cli, ReportPageTakesTheFolderItNamesAsTextNeverMarkup) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium)";
  TempDir dir("report_markup");
  tiny_scene(dir.path);
  const std::string folder = R"(x"><img src=y onerror="document.title=111">)";
  const fs::path scene = dir.path / "shot.json";
  write(scene, "{ \"extends\": \"tiny.json\", \"output\": { \"dir\": " + nlohmann::json(folder).dump() + " } }\n");
  ASSERT_EQ(run({"render", scene.string(), "--quiet"}, dir.path).status, 0);
  write(dir.path / (folder + ".mp4"), "not a video: the page only names it");
  const Result report = run({"report", scene.string()}, dir.path);
  ASSERT_EQ(report.status, 0) << report.err;
  const fs::path page = dir.path / folder / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string chromium =
      "chromium --headless --no-sandbox --disable-gpu --virtual-time-budget=3000 --dump-dom 'file://" + page.string() +
      "#still' >" + (dir.path / "dom.html").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(chromium.c_str()), 0);
  const std::string dom = slurp(dir.path / "dom.html");
  ASSERT_NE(dom.find("<video"), std::string::npos) << "no video element: the page did not run";
  EXPECT_EQ(dom.find("<img src=\"y\""), std::string::npos) << "the folder's name made an element";
  EXPECT_EQ(dom.find("<title>111</title>"), std::string::npos) << "the folder's name ran a script";
}

}  // namespace

namespace finray::app {
namespace {

// Issue 34 from the command line: a swim exported as midlines replays from a
// scene that names the file and nothing else of it, and stats says how far
// the replayed body is from the track; a bad track file is refused where it goes wrong.
TEST(Cli, ASwimExportedAsMidlinesReplaysAndStatsMeasuresIt) {
  TempDir dir("midlines");
  const fs::path csv = dir.path / "swim.csv";
  const Result exported = run({"export", std::string(FINRAY_SOURCE_DIR) + "/scenes/speed_change.json", "--midlines",
                               csv.string(), "--track-format", "keypoints"},
                              dir.path);
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_EQ(slurp(csv).rfind("# finray keypoints: fps=24 units=m plane=world", 0), 0u);
  const fs::path replay = dir.path / "replay.json";
  write(replay, "{\"extends\": \"" + std::string(FINRAY_SOURCE_DIR) +
                    "/scenes/speed_change.json\", \"fish\": {\"track\": {\"file\": \"swim.csv\"}}}");
  const Result stats = run({"stats", replay.string(), "--json"}, dir.path);
  ASSERT_EQ(stats.status, 0) << stats.err;
  EXPECT_EQ(stats.err, "");  // a file finray wrote says all a replay needs: no assumption to warn of
  const nlohmann::json j = nlohmann::json::parse(stats.out);
  EXPECT_LT(j["summary"]["track_error_rms"].get<double>(), 0.01);
  EXPECT_EQ(j["frames"].size(), 72u);

  write(dir.path / "bad.csv", "time,x,y\n0,1,2\n0.1,1,two\n");
  write(replay, "{\"extends\": \"" + std::string(FINRAY_SOURCE_DIR) +
                    "/scenes/tuna_swim.json\", \"fish\": {\"track\": {\"file\": \"bad.csv\"}}}");
  expect_one_line_error(run({"validate", replay.string()}, dir.path), 2,
                        "bad.csv:3:7: error: \"two\" in column \"y\" is not a number");
  expect_option_refused(run({"export", replay.string(), "--midlines", "a.csv", "--gltf", "a.glb"}, dir.path), "export",
                        "give one output");
}

// Under adaptive sampling the render says how many samples it took, and why
// a threshold saved nothing when it did not.
TEST(Cli, AdaptiveSamplingSaysWhatItTook) {
  TempDir dir("adaptive");
  const fs::path scene = tiny_scene(dir.path, 64);
  const Result r =
      run({"render", scene.string(), "--frames", "0", "--noise-threshold", "0.05", "--out", (dir.path / "a").string()},
          dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("spp "), std::string::npos) << r.err;
  const std::size_t at = r.err.find("finray: adaptive sampling took ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const double mean = std::stod(r.err.substr(at + 31));
  EXPECT_GE(mean, 32);  // every pixel takes the first 32
  EXPECT_LE(mean, 64);
  // A threshold no pixel meets saves nothing, and the render says why.
  const Result none = run(
      {"render", scene.string(), "--frames", "0", "--noise-threshold", "0.000001", "--out", (dir.path / "b").string()},
      dir.path);
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_NE(none.err.find("(64 to 64) of 64: 0% saved"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("stayed above the threshold"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace finray::app
