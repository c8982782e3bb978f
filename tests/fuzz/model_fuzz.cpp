// Fuzz target for the model loaders (fish::load_model_fish): any bytes must
// end in a fish or a std::runtime_error / std::invalid_argument naming the
// file, never a crash, a hang or another exception. The bytes are written to
// a file named as a user's file of that content would be: "glTF" a .glb and
// '{' a .gltf (read by tinygltf); "solid" an .stl, "ply" a .ply, "Kaydara"
// or "; FBX" an .fbx, '<' a .dae, anything else an .obj (read by Assimp).
// Built like scene_fuzz.cpp; with FINRAY_FUZZ_GLTF_ONLY defined (run_libfuzzer's
// target "gltf") every input goes to tinygltf.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "fish/gltf_model.h"
#include "tests/fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  const std::string start = first == std::string::npos ? "" : bytes.substr(first, 8);
  auto starts = [&](const char* s) { return start.rfind(s, 0) == 0; };
#ifdef FINRAY_FUZZ_GLTF_ONLY
  // The glTF reader alone (in this process, so thousands of inputs a second).
  const char* ext = bytes.rfind("glTF", 0) == 0 ? ".glb" : ".gltf";
#else
  const char* ext = bytes.rfind("glTF", 0) == 0            ? ".glb"
                    : starts("{")                          ? ".gltf"
                    : starts("solid")                      ? ".stl"
                    : starts("ply")                        ? ".ply"
                    : starts("Kaydara") || starts("; FBX") ? ".fbx"
                    : starts("<")                          ? ".dae"
                                                           : ".obj";
#endif
  const finray::fuzz::InputFile input("model", std::string("input") + ext, bytes);
  try {
    finray::fish::load_model_fish(input.path, {.read_time_limit = 0.1});
  } catch (const std::runtime_error&) {
    // The expected outcome for most inputs: a message naming the file.
  } catch (const std::invalid_argument&) {
    // A mesh that read but is not one (validate_mesh).
  }
  return 0;
}
