// What the finray command line writes for people to look at and replay: the
// report page, a swim exported as midlines, what adaptive sampling took.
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

using namespace finray::cli_testing;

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
