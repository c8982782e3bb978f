#include "app/ply.h"

#include <bit>
#include <cstdint>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.h"

namespace finray::app {

void write_ply(const std::filesystem::path& path, const Mesh& mesh) {
  static_assert(std::endian::native == std::endian::little, "PLY output assumes a little-endian machine");
  const std::filesystem::path tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + path.string());
    out << "ply\nformat binary_little_endian 1.0\ncomment finray\n"
        << "element vertex " << mesh.positions.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << triangle_count(mesh) << "\nproperty list uchar uint vertex_indices\nend_header\n";
    out.write(reinterpret_cast<const char*>(mesh.positions.data()),
              std::streamsize(mesh.positions.size() * sizeof(Vec3f)));
    for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
      const std::uint8_t three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(&mesh.indices[3 * t]), 3 * sizeof(std::uint32_t));
    }
    if (!out.flush()) {
      discard_temporary(tmp);
      throw std::runtime_error("cannot write " + path.string());
    }
  }
  commit_temporary(tmp, path);
}

}  // namespace finray::app
