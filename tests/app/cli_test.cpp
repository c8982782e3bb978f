// The finray command line as a user meets it: the real binary, real files.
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

TEST(Cli, FishFromPhotoDrawsThePartsItFound) {
  TempDir dir("photo_parts");
  const fs::path parts = dir.path / "a folder" / "parts.png";
  const Result r = run({"fish-from-photo", (fs::path(FINRAY_SOURCE_DIR) / "scenes/photo/barramundi_side.jpg").string(),
                        "--length", "0.45", "--out", (dir.path / "fish.glb").string(), "--parts", parts.string()},
                       dir.path);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(parts));
  EXPECT_GT(finray::render::read_image_size(parts).first, 0);
  // Each fin found is listed with its colour in the picture.
  for (const char* shown : {"caudal_fin (", "cm2, red)", "cm2, green)", "cm2, blue)", "cm2, orange)", "parts.png"})
    EXPECT_NE(r.out.find(shown), std::string::npos) << shown << " is not in:\n" << r.out;
  // A picture to another format is refused before anything is built.
  const Result jpg =
      run({"fish-from-photo", "fish.jpg", "--length", "0.45", "--out", "fish.glb", "--parts", "parts.jpg"}, dir.path);
  EXPECT_EQ(jpg.status, 2);
  EXPECT_NE(jpg.err.find("--parts must name a .png file"), std::string::npos) << jpg.err;
}

TEST(Cli, InfoAndValidate) {
  TempDir dir("info");
  const std::string scene = tiny_scene(dir.path).string();
  const Result v = run({"validate", scene}, dir.path);
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(run({"info", scene, "--json"}, dir.path).status, 0);
}

}  // namespace
