// Fuzz target for the scene parser: any input must end in a scene or a
// SceneError, never a crash, a hang or another exception. Built as a libFuzzer
// target by tests/fuzz/run_libfuzzer (clang), and with replay_main.cpp as a
// plain program that replays a corpus and mutations of it (any compiler).
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/scene/json_reader.h"
#include "app/scene/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    finray::app::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz/scene.json");
  } catch (const finray::app::SceneError&) {
    // The expected outcome for most inputs: a message naming the place.
  }
  return 0;
}
