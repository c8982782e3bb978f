#include "app/jobs/frame_list.h"

#include <algorithm>
#include <cstdio>

#include "app/scene/json_reader.h"

namespace finray::app {

std::vector<int> parse_frame_list(const std::string& spec, int frame_count) {
  auto fail = [&](const std::string& why) -> void { throw SceneError("--frames \"" + spec + "\": " + why); };
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      fail("\"" + s + "\" is not a frame number");
    if (s.size() > 9) fail("\"" + s + "\" is too large");
    return std::stoi(s);
  };
  std::vector<int> frames;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    std::string item = spec.substr(start, comma - start);
    start = comma + 1;
    int step = 1;
    if (const auto colon = item.find(':'); colon != std::string::npos) {
      step = number(item.substr(colon + 1));
      if (step < 1) fail("the step must be at least 1");
      item = item.substr(0, colon);
    }
    int a, b;
    if (const auto dash = item.find('-'); dash != std::string::npos) {
      a = number(item.substr(0, dash));
      b = number(item.substr(dash + 1));
      if (b < a) fail("range " + item + " runs backwards");
    } else {
      a = b = number(item);
    }
    if (b >= frame_count)
      fail("frame " + std::to_string(b) + " is past the shot's last frame " + std::to_string(frame_count - 1));
    for (int f = a; f <= b; f += step) frames.push_back(f);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

std::vector<int> frames_to_render(const std::string& spec, int frame_count) {
  if (!spec.empty()) return parse_frame_list(spec, frame_count);
  std::vector<int> all(std::size_t(std::max(0, frame_count)));
  for (int f = 0; f < frame_count; ++f) all[std::size_t(f)] = f;
  return all;
}

void override_size(Scene& scene, const std::string& size) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x')
    throw SceneError("--size \"" + size + "\": expected WIDTHxHEIGHT, e.g. 640x360");
  constexpr int kLargest = 16384;  // as image.width and image.height in a scene file
  if (w < 1 || h < 1 || w > kLargest || h > kLargest)
    throw SceneError("--size " + size + ": each side is 1 to " + std::to_string(kLargest) + " pixels");
  scene.settings.width = w;
  scene.settings.height = h;
}

}  // namespace finray::app
