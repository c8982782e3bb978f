// Regenerates the golden references (`make goldens`): after a deliberate
// change to what finray renders, run it, then review the new references as an
// image diff (e.g. `idiff tests/golden/NAME.exr out/test-failures/NAME_render.exr`)
// before committing them. `golden_tool NAME...` regenerates only those.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "golden.h"

int main(int argc, char** argv) {
  using namespace finray::golden;
  const std::vector<std::string> only(argv + 1, argv + argc);
  for (const Case& c : cases()) {
    if (!only.empty() && std::find(only.begin(), only.end(), c.name) == only.end()) continue;
    write_reference(c, render_case(c, kReferenceSpp, 0));
    std::printf("regenerated %s and %s (%d spp)\n", reference_path(c, false).c_str(), reference_path(c, true).c_str(),
                kReferenceSpp);
  }
  if (only.empty() || std::find(only.begin(), only.end(), "denoise") != only.end()) {
    write_denoise_golden();
    std::printf("regenerated %s and %s\n", denoise_path(false).c_str(), denoise_path(true).c_str());
  }
  return 0;
}
