#include "app/export/mesh_export.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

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

void write_obj(const std::filesystem::path& path, const std::vector<Mesh>& meshes,
               const std::vector<Material>& materials) {
  std::filesystem::path mtl = path;
  mtl.replace_extension(".mtl");
  // A material per (mesh, part): the part's mean vertex colour is folded into Kd.
  std::vector<std::pair<std::string, Vec3f>> kd;
  std::vector<const Material*> used;
  write_text_atomically(path, [&](std::ofstream& out) {
    out << "# finray\nmtllib " << mtl.filename().string() << "\n";
    std::size_t base = 1;
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const Mesh& mesh = meshes[m];
      for (const Vec3f& p : mesh.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
      for (const Vec3f& n : mesh.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
      for (std::size_t part = 0; part < mesh.parts.size(); ++part) {
        Vec3f colour;
        std::size_t count = 0;
        for (std::size_t t = 0; t < triangle_count(mesh); ++t)
          if (mesh.triangle_part[t] == part)
            for (int k = 0; k < 3; ++k, ++count)
              colour += mesh.colors.empty() ? Vec3f{1, 1, 1} : mesh.colors[mesh.indices[3 * t + std::size_t(k)]];
        if (count == 0) continue;
        const Material& material = materials.at(mesh.parts[part].material);
        std::string name = "m";  // (appended piece by piece: GCC 12 warns falsely on a + chain here)
        name += std::to_string(m);
        name += '_';
        name += mesh.parts[part].name;
        kd.emplace_back(name, material.base_color * colour / float(count));
        used.push_back(&material);
        out << "g " << name << "\nusemtl " << name << '\n';
        for (std::size_t t = 0; t < triangle_count(mesh); ++t) {
          if (mesh.triangle_part[t] != part) continue;
          out << 'f';
          for (int k = 0; k < 3; ++k) {
            const std::size_t i = base + mesh.indices[3 * t + std::size_t(k)];
            out << ' ' << i << "//" << i;
          }
          out << '\n';
        }
      }
      base += mesh.positions.size();
    }
  });
  write_text_atomically(mtl, [&](std::ofstream& out) {
    for (std::size_t i = 0; i < kd.size(); ++i) {
      // Ns for Phong readers; the PBR extension (Pr, Pm, Pc, Pcr, Ke) for
      // those that take it, such as Blender's importer. Ks carries the
      // specular scale, which Blender's Principled BSDF reads as finray does
      // (F0 = 0.08 x specular).
      const Material& m = *used[i];
      const float ks = m.specular * (1 - m.metallic);
      out << "newmtl " << kd[i].first << "\nKd " << kd[i].second.x << ' ' << kd[i].second.y << ' ' << kd[i].second.z
          << "\nKs " << ks << ' ' << ks << ' ' << ks << "\nNs " << 2 / std::max(1e-3f, m.roughness * m.roughness) - 2
          << "\nPr " << m.roughness << "\nPm " << m.metallic << "\nPc " << m.coat << "\nPcr " << m.coat_roughness
          << "\nKe " << m.emission.x << ' ' << m.emission.y << ' ' << m.emission.z << "\n\n";
    }
  });
}

}  // namespace finray::app
