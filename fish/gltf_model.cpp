#include "fish/gltf_model.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string_view>

#include "core/json_nesting.h"
#include "fish/fins.h"
#include "fish/gltf_materials.h"
#include "fish/levels_of_detail.h"

namespace finray::fish {
namespace {

using Mat4 = std::array<double, 16>;  // column-major, as glTF stores it

Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) m[std::size_t(c * 4 + r)] += a[std::size_t(k * 4 + r)] * b[std::size_t(c * 4 + k)];
  return m;
}

// The node's local transform: its matrix, or T * R * S.
Mat4 local_transform(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    Mat4 m;
    std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
    return m;
  }
  Mat4 t = identity(), r = identity(), s = identity();
  if (n.translation.size() == 3) t[12] = n.translation[0], t[13] = n.translation[1], t[14] = n.translation[2];
  if (n.rotation.size() == 4) {
    const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
    r = {1 - 2 * (y * y + z * z),
         2 * (x * y + z * w),
         2 * (x * z - y * w),
         0,
         2 * (x * y - z * w),
         1 - 2 * (x * x + z * z),
         2 * (y * z + x * w),
         0,
         2 * (x * z + y * w),
         2 * (y * z - x * w),
         1 - 2 * (x * x + y * y),
         0,
         0,
         0,
         0,
         1};
  }
  if (n.scale.size() == 3) s[0] = n.scale[0], s[5] = n.scale[1], s[10] = n.scale[2];
  return multiply(t, multiply(r, s));
}

Vec3d transform_point(const Mat4& m, Vec3d p) {
  return {m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12], m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13],
          m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14]};
}

// Normals transform by the inverse transpose of the upper 3x3: its cofactor matrix up to scale.
Vec3d transform_normal(const Mat4& m, Vec3d n) {
  const Vec3d c0{m[0], m[1], m[2]}, c1{m[4], m[5], m[6]}, c2{m[8], m[9], m[10]};
  const Vec3d r0 = cross(c1, c2), r1 = cross(c2, c0), r2 = cross(c0, c1);
  return normalize(r0 * n.x + r1 * n.y + r2 * n.z);
}

struct Reader {
  const tinygltf::Model& gltf;
  std::string file;

  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(file + ": " + what); }

  // Every element of an accessor as up to 4 floats (normalised integers mapped to [0, 1]).
  std::vector<std::array<float, 4>> read(int index, const std::string& what) const {
    const tinygltf::Accessor& a = accessor(index, what);
    const tinygltf::BufferView& view = view_of(a);
    const tinygltf::Buffer& buffer = buffer_of(a);
    const int components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    const int stride = a.ByteStride(view);
    if (components < 1 || components > 4 || size < 1 || stride < 1) fail(what + ": unsupported accessor layout");
    const std::size_t start = view.byteOffset + a.byteOffset;
    if (a.count > 0 &&
        start + std::size_t(stride) * (a.count - 1) + std::size_t(components * size) > buffer.data.size())
      fail(what + ": accessor " + std::to_string(index) + " runs past the end of its buffer");
    std::vector<std::array<float, 4>> out(a.count, std::array<float, 4>{0, 0, 0, 1});
    for (std::size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = buffer.data.data() + start + i * std::size_t(stride);
      for (int c = 0; c < components; ++c) {
        const unsigned char* q = p + c * size;
        float v = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT:
            std::memcpy(&v, q, 4);
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = float(*q) / (a.normalized ? 255.0f : 1.0f);
            break;
          case TINYGLTF_COMPONENT_TYPE_BYTE:
            v = std::max(-1.0f, float(std::int8_t(*q)) / (a.normalized ? 127.0f : 1.0f));
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t u;
            std::memcpy(&u, q, 2);
            v = float(u) / (a.normalized ? 65535.0f : 1.0f);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t u;
            std::memcpy(&u, q, 2);
            v = std::max(-1.0f, float(u) / (a.normalized ? 32767.0f : 1.0f));
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t u;
            std::memcpy(&u, q, 4);
            v = float(u);
            break;
          }
          default:
            fail(what + ": unsupported component type " + std::to_string(a.componentType));
        }
        out[i][std::size_t(c)] = v;
      }
    }
    return out;
  }

  // The accessor, its buffer view and its buffer, each checked to exist.
  const tinygltf::Accessor& accessor(int index, const std::string& what) const {
    if (index < 0 || std::size_t(index) >= gltf.accessors.size()) fail(what + ": no accessor " + std::to_string(index));
    const tinygltf::Accessor& a = gltf.accessors[std::size_t(index)];
    if (a.sparse.isSparse) fail(what + ": sparse accessors are not supported");
    if (a.bufferView < 0 || std::size_t(a.bufferView) >= gltf.bufferViews.size())
      fail(what + ": accessor " + std::to_string(index) + " has no buffer view");
    const tinygltf::BufferView& view = gltf.bufferViews[std::size_t(a.bufferView)];
    if (view.buffer < 0 || std::size_t(view.buffer) >= gltf.buffers.size())
      fail(what + ": buffer view " + std::to_string(a.bufferView) + " has no buffer");
    return a;
  }
  const tinygltf::BufferView& view_of(const tinygltf::Accessor& a) const {
    return gltf.bufferViews[std::size_t(a.bufferView)];
  }
  const tinygltf::Buffer& buffer_of(const tinygltf::Accessor& a) const {
    return gltf.buffers[std::size_t(view_of(a).buffer)];
  }

  std::vector<std::uint32_t> read_indices(int index, const std::string& what) const {
    const tinygltf::Accessor& a = accessor(index, what);
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(what + ": indices must be unsigned integers");
    std::vector<std::uint32_t> out;
    const tinygltf::BufferView& view = view_of(a);
    const tinygltf::Buffer& buffer = buffer_of(a);
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    const int stride = a.ByteStride(view);
    const std::size_t start = view.byteOffset + a.byteOffset;
    if (a.count > 0 && start + std::size_t(stride) * (a.count - 1) + std::size_t(size) > buffer.data.size())
      fail(what + ": indices run past the end of their buffer");
    for (std::size_t i = 0; i < a.count; ++i) {
      std::uint32_t v = 0;
      std::memcpy(&v, buffer.data.data() + start + i * std::size_t(stride), std::size_t(size));  // little-endian
      out.push_back(v);
    }
    return out;
  }
};

// Image decoding is left to the caller (OpenImageIO): keep the bytes as stored.
bool keep_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// Principal axes of the points (eigenvectors of the covariance, by Jacobi rotations), largest first.
std::array<Vec3d, 3> principal_axes(const std::vector<Vec3f>& pts, Vec3d centre) {
  double c[3][3] = {};
  for (const Vec3f& p : pts) {
    const Vec3d d = to_double(p) - centre;
    const double v[3] = {d.x, d.y, d.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c[i][j] += v[i] * v[j];
  }
  double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 50; ++sweep)
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(c[p][q]) < 1e-18) continue;
        const double theta = 0.5 * std::atan2(2 * c[p][q], c[q][q] - c[p][p]);
        const double cs = std::cos(theta), sn = std::sin(theta);
        for (int k = 0; k < 3; ++k) {  // C <- J^T C J
          const double a = c[k][p], b = c[k][q];
          c[k][p] = cs * a - sn * b, c[k][q] = sn * a + cs * b;
        }
        for (int k = 0; k < 3; ++k) {
          const double a = c[p][k], b = c[q][k];
          c[p][k] = cs * a - sn * b, c[q][k] = sn * a + cs * b;
        }
        for (int k = 0; k < 3; ++k) {
          const double a = e[k][p], b = e[k][q];
          e[k][p] = cs * a - sn * b, e[k][q] = sn * a + cs * b;
        }
      }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return c[a][a] > c[b][b]; });
  std::array<Vec3d, 3> axes;
  for (int i = 0; i < 3; ++i) axes[std::size_t(i)] = {e[0][order[i]], e[1][order[i]], e[2][order[i]]};
  return axes;
}

// Primitive `pi` of mesh `gm`, its vertices placed by `world`, appended to
// out.model.mesh as a part of its own. Primitives that share their vertex
// accessors (one vertex array drawn with several materials) share their
// vertices here too: the first range of vertices made from those accessors,
// by their ids (`shared`).
void read_primitive(const tinygltf::Mesh& gm, std::size_t pi, const Mat4& world, const Reader& reader,
                    MaterialTable& materials,
                    std::map<std::array<int, 4>, std::pair<std::uint32_t, std::uint32_t>>& shared, GltfFish& out) {
  const tinygltf::Primitive& prim = gm.primitives[pi];
  Mesh& mesh = out.model.mesh;
  const std::string what = "mesh \"" + gm.name + "\" primitive " + std::to_string(pi);
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
    out.warnings.push_back(what + ": not triangles (mode " + std::to_string(prim.mode) + "), skipped");
    return;
  }
  const auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) reader.fail(what + " has no POSITION");
  auto attribute = [&](const char* name) {
    const auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const std::array<int, 4> vertex_key = {pos_it->second, attribute("NORMAL"), attribute("COLOR_0"),
                                         attribute("TEXCOORD_0")};
  const auto part = std::uint32_t(mesh.parts.size());
  const std::string name = gm.name.empty() ? "mesh " + std::to_string(&gm - reader.gltf.meshes.data()) : gm.name;
  const std::string part_name = gm.primitives.size() == 1 ? name : name + "/" + std::to_string(pi);
  if (const auto it = shared.find(vertex_key); it != shared.end() && prim.indices >= 0) {
    const auto [first, count] = it->second;
    std::vector<std::uint32_t> indices = reader.read_indices(prim.indices, what + " indices");
    indices.resize(indices.size() / 3 * 3);
    for (std::uint32_t& i : indices) {
      if (i >= count) reader.fail(what + ": index " + std::to_string(i) + " out of range");
      i += first;
    }
    mesh.parts.push_back({part_name, materials.index(prim.material)});
    mesh.indices.insert(mesh.indices.end(), indices.begin(), indices.end());
    mesh.triangle_part.resize(mesh.indices.size() / 3, part);
    return;
  }
  Mesh piece;
  for (const auto& p : reader.read(pos_it->second, what + " POSITION"))
    piece.positions.push_back(to_float(transform_point(world, {p[0], p[1], p[2]})));
  if (const auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end())
    for (const auto& n : reader.read(it->second, what + " NORMAL"))
      piece.normals.push_back(to_float(transform_normal(world, {n[0], n[1], n[2]})));
  if (const auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end())
    for (const auto& c : reader.read(it->second, what + " COLOR_0")) piece.colors.push_back({c[0], c[1], c[2]});
  if (const auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end())
    for (const auto& t : reader.read(it->second, what + " TEXCOORD_0")) piece.uvs.push_back({t[0], t[1]});
  if (const auto it = prim.attributes.find("TEXCOORD_1"); it != prim.attributes.end())
    for (const auto& t : reader.read(it->second, what + " TEXCOORD_1")) piece.uvs2.push_back({t[0], t[1]});
  if (prim.indices >= 0) {
    piece.indices = reader.read_indices(prim.indices, what + " indices");
  } else {
    for (std::uint32_t i = 0; i < piece.positions.size(); ++i) piece.indices.push_back(i);
  }
  piece.indices.resize(piece.indices.size() / 3 * 3);
  for (std::uint32_t i : piece.indices)
    if (i >= piece.positions.size()) reader.fail(what + ": index " + std::to_string(i) + " out of range");
  // Normals that older exporters left unnormalised are normalised; missing or broken ones computed.
  bool usable = piece.normals.size() == piece.positions.size();
  for (Vec3f& n : piece.normals) {
    const float len = length(n);
    if (!(len > 1e-12f) || !std::isfinite(len)) usable = false;
    else n = n / len;
  }
  if (!usable) piece.normals = compute_normals(piece.positions, piece.indices);
  if (!piece.colors.empty() && piece.colors.size() != piece.positions.size()) piece.colors.clear();
  if (!piece.uvs.empty() && piece.uvs.size() != piece.positions.size()) piece.uvs.clear();
  if (!piece.uvs2.empty() && piece.uvs2.size() != piece.positions.size()) piece.uvs2.clear();
  mesh.parts.push_back({part_name, materials.index(prim.material)});
  piece.triangle_part.assign(piece.indices.size() / 3, part);
  shared[vertex_key] = {std::uint32_t(mesh.positions.size()), std::uint32_t(piece.positions.size())};
  append_geometry(mesh, piece);
}

// A glTF's JSON (a .gltf's text, a .glb's first chunk) nested deeper than
// this is an error before the JSON parser sees it: the parser recurses, and
// 100,000 levels overflow the stack. Real files nest a dozen levels.
constexpr int kMaxJsonNesting = 256;

void check_json_nesting(const std::filesystem::path& path, const std::string& bytes, bool binary) {
  std::string_view json = bytes;
  if (binary) {  // 12-byte header, then the JSON chunk: its length, its type "JSON", its bytes
    std::uint32_t length = 0;
    if (bytes.size() < 20 || bytes.compare(16, 4, "JSON") != 0) return;  // tinygltf says what is wrong
    std::memcpy(&length, bytes.data() + 12, 4);
    json = json.substr(20, length);
  }
  if (const std::size_t at = json_nesting_exceeded_at(json, kMaxJsonNesting); at != std::string_view::npos)
    throw std::runtime_error(path.string() + ": its JSON nests arrays and objects more than " +
                             std::to_string(kMaxJsonNesting) + " levels deep (at byte " +
                             std::to_string(at + (binary ? 20 : 0)) + "): not a glTF file finray can read");
}

// The file parsed, its required extensions checked (errors name the file).
tinygltf::Model read_gltf_file(const std::filesystem::path& path, std::string& warn) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_bytes, nullptr);
  tinygltf::Model gltf;
  std::string err;
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(file + ": cannot open the file");
  const bool binary = path.extension() == ".glb";
  // Read once: checked here, then parsed from memory (as tinygltf's own
  // *FromFile do, with the file's folder for the relative URIs).
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw std::runtime_error(file + ": cannot read the file");
  if (bytes.empty()) throw std::runtime_error(file + ": not a readable glTF 2.0 file: the file is empty");
  check_json_nesting(path, bytes, binary);
  const std::string base_dir = path.parent_path().string();
  const auto size = static_cast<unsigned int>(bytes.size());
  const bool ok = binary ? loader.LoadBinaryFromMemory(
                               &gltf, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()), size, base_dir)
                         : loader.LoadASCIIFromString(&gltf, &err, &warn, bytes.data(), size, base_dir);
  if (!ok) throw std::runtime_error(file + ": not a readable glTF 2.0 file: " + (err.empty() ? warn : err));
  for (const std::string& ext : gltf.extensionsRequired)
    if (std::find(std::begin(kReadExtensions), std::end(kReadExtensions), ext) == std::end(kReadExtensions))
      throw std::runtime_error(file + ": requires the extension " + ext +
                               (ext == "KHR_draco_mesh_compression" ? " (Draco compression), which finray cannot decode"
                                                                    : ", which finray does not support"));
  return gltf;
}

// What the file has that finray does not honour, said once each.
void note_ignored(const tinygltf::Model& gltf, GltfFish& out) {
  for (const std::string& ext : gltf.extensionsUsed)
    if (std::find(std::begin(kReadExtensions), std::end(kReadExtensions), ext) == std::end(kReadExtensions))
      out.warnings.push_back("the extension " + ext + " is not used");
  if (!gltf.skins.empty())
    out.warnings.push_back(std::to_string(gltf.skins.size()) +
                           " skin(s) ignored: finray moves the mesh with its own control axis, from the rest pose");
  if (!gltf.animations.empty())
    out.warnings.push_back(std::to_string(gltf.animations.size()) +
                           " animation(s) ignored: finray animates the fish itself");
  for (const tinygltf::Mesh& m : gltf.meshes)
    for (const tinygltf::Primitive& p : m.primitives)
      if (!p.targets.empty()) {
        out.warnings.push_back("mesh \"" + m.name + "\": morph targets ignored (the mesh is read without them)");
        break;
      }
}

// A glTF file's +Y counts as the fish's up unless it is within this of the
// body axis (|cos| above it: 26 degrees), where the second principal axis is taken.
constexpr double kUpAlongBody = 0.9;
// The head end is the wider: the body's width is compared over this band of
// stations in from each end (fractions of the length), behind the snout and
// ahead of the peduncle, where median fins add nothing across the body.
constexpr double kWidthBandFrom = 0.15, kWidthBandTo = 0.3;
// The rig a file finray wrote carries in its node's extras (fish/gltf_writer.h):
// where its vertices start in the mesh read, and the node's transform.
struct RigExtras {
  const tinygltf::Value* value = nullptr;
  std::uint32_t first_vertex = 0;
  Mat4 world;
};

// The extras' direction `key` in file coordinates, if it has one.
std::optional<Vec3f> rig_direction(const RigExtras& rig, const char* key) {
  const tinygltf::Value& v = rig.value->Get(key);
  if (!v.IsArray() || v.ArrayLen() != 3) return std::nullopt;
  Vec3d d;
  for (int k = 0; k < 3; ++k) d[k] = v.Get(k).IsNumber() ? v.Get(k).GetNumberAsDouble() : 0.0;
  if (!(length(d) > 0)) return std::nullopt;
  return to_float(transform_normal(rig.world, d));
}

// The fins the extras name, fitted to the model in fish space; a fin that
// does not fit the mesh is a warning and left out.
void read_rig_fins(const RigExtras& rig, GltfFish& out, const std::string& file) {
  const tinygltf::Value& fins = rig.value->Get("fins");
  const auto n = std::uint32_t(out.model.mesh.positions.size());
  for (std::size_t i = 0; fins.IsArray() && i < fins.ArrayLen(); ++i) {
    const tinygltf::Value& f = fins.Get(int(i));
    const std::string part = f.Get("part").IsString() ? f.Get("part").Get<std::string>() : "fin " + std::to_string(i);
    const std::string kind = f.Get("kind").IsString() ? f.Get("kind").Get<std::string>() : "";
    int k = 0;
    while (k < 5 && kind != name_of(FinKind(k))) ++k;
    std::vector<std::uint32_t> vertices;
    bool fits = k < 5;
    const tinygltf::Value& ranges = f.Get("vertices");
    for (std::size_t r = 0; fits && ranges.IsArray() && r < ranges.ArrayLen(); ++r) {
      const tinygltf::Value& range = ranges.Get(int(r));
      const double first = range.Get(0).IsNumber() ? range.Get(0).GetNumberAsDouble() : -1;
      const double count = range.Get(1).IsNumber() ? range.Get(1).GetNumberAsDouble() : -1;
      fits = first >= 0 && count >= 0 && double(rig.first_vertex) + first + count <= double(n);
      for (std::uint32_t v = 0; fits && v < std::uint32_t(count); ++v)
        vertices.push_back(rig.first_vertex + std::uint32_t(first) + v);
    }
    const float side = f.Get("side").IsNumber() ? float(f.Get("side").GetNumberAsDouble()) : 0.0f;
    try {
      if (!fits) throw std::invalid_argument("its kind or vertices do not fit the mesh");
      out.model.fins.push_back(fit_fin_axis(out.model, FinKind(k), std::move(vertices), part, side));
    } catch (const std::invalid_argument& e) {
      out.warnings.push_back(file + ": fin \"" + part + "\" of the file's rig is left out: " + e.what());
    }
  }
}

}  // namespace

// The body axis starts this far (of the length) in front of the snout, as the procedural tuna's does.
constexpr float kAxisLead = 0.02f;

// The mesh turned and moved into fish space (head toward -x, up +y, the axis'
// midpoint at the origin), its axis found: the principal axis (or
// options.head), the head at the wider end, up from options.up or +Y.
void place_in_fish_space(GltfFish& out, const GltfOptions& options, const std::string& file) {
  Mesh& mesh = out.model.mesh;
  if (options.mesh.empty())
    for (std::string& w : keep_finest_level_of_detail(mesh, std::filesystem::path(file).filename().string()))
      out.warnings.push_back(std::move(w));
  Vec3d centre;
  for (const Vec3f& p : mesh.positions) centre += to_double(p);
  centre = centre / double(mesh.positions.size());
  const auto axes = principal_axes(mesh.positions, centre);
  Vec3d along = axes[0];
  if (options.head) along = normalize(to_double(*options.head));
  double lo = 1e300, hi = -1e300;
  for (const Vec3f& p : mesh.positions) {
    const double s = dot(to_double(p) - centre, along);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  const double extent = hi - lo;
  if (!(extent > 0)) throw std::runtime_error(file + ": the mesh has no extent");
  Vec3d up = options.up ? to_double(*options.up) : Vec3d{0, 1, 0};
  if (!options.up && std::abs(dot(up, along)) > kUpAlongBody) up = axes[1];
  up = normalize(up - along * dot(up, along));
  if (!(length(up) > 0.5)) throw std::runtime_error(file + ": the up direction is along the body axis");
  if (!options.head) {
    // Width across the body near each end: the head's is the larger, the tail
    // narrows to its peduncle.
    const Vec3d lateral = cross(along, up);
    double wide[2] = {0, 0};
    int count[2] = {0, 0};
    for (const Vec3f& p : mesh.positions) {
      const Vec3d d = to_double(p) - centre;
      const double s = dot(d, along), w = dot(d, lateral);
      const double from_hi = (hi - s) / extent, from_lo = (s - lo) / extent;
      if (from_hi > kWidthBandFrom && from_hi < kWidthBandTo) wide[0] += w * w, ++count[0];
      if (from_lo > kWidthBandFrom && from_lo < kWidthBandTo) wide[1] += w * w, ++count[1];
    }
    if ((count[1] ? wide[1] / count[1] : 0) > (count[0] ? wide[0] / count[0] : 0)) {
      along = -along;
      std::swap(lo, hi);
      lo = -lo, hi = -hi;
    }
  }
  // `along` now points to the head; the head end is at s = hi.
  // Fish space: e_x = -along (head toward -x), e_y = up, origin at the axis midpoint.
  const Vec3d ex = -along, ey = up, ez = cross(ex, ey);
  {
    double ylo = 1e300, yhi = -1e300, zlo = 1e300, zhi = -1e300;
    for (const Vec3f& p : mesh.positions) {
      const Vec3d d = to_double(p) - centre;
      ylo = std::min(ylo, dot(d, ey)), yhi = std::max(yhi, dot(d, ey));
      zlo = std::min(zlo, dot(d, ez)), zhi = std::max(zhi, dot(d, ez));
    }
    out.auto_rig = {.head = to_float(along),
                    .up = to_float(up),
                    .head_found = !options.head,
                    .up_found = !options.up,
                    .extent = to_float(Vec3d{extent, yhi - ylo, zhi - zlo})};
  }
  const Vec3d origin = centre + along * (0.5 * (lo + hi));
  auto to_fish = [&](Vec3d p) {
    const Vec3d d = p - origin;
    return to_float(Vec3d{dot(d, ex), dot(d, ey), dot(d, ez)});
  };
  for (Vec3f& p : mesh.positions) p = to_fish(to_double(p));
  for (Vec3f& n : mesh.normals) {
    const Vec3d d = to_double(n);
    n = to_float(normalize(Vec3d{dot(d, ex), dot(d, ey), dot(d, ez)}));
  }
  const float half = float(0.5 * extent);
  out.model.length = float(extent);
  out.model.axis_start = {-half - kAxisLead * float(extent), 0, 0};
  out.model.axis_end = {half, 0, 0};
  out.model.up = {0, 1, 0};
}

GltfFish load_gltf_fish(const std::filesystem::path& path, const GltfOptions& options) {
  const std::string file = path.string();
  std::string warn;
  const tinygltf::Model gltf = read_gltf_file(path, warn);
  GltfFish out;
  if (!warn.empty()) out.warnings.push_back(warn);
  note_ignored(gltf, out);
  const Reader reader{gltf, file};
  Mesh& mesh = out.model.mesh;
  MaterialTable materials{gltf, path, file, out};
  bool matched = options.mesh.empty();
  std::optional<RigExtras> rig;
  int depth_guard = 0;  // nodes visited: more than a tree can have means a cycle
  std::function<void(int, const Mat4&, bool)> visit = [&](int node_index, const Mat4& parent, bool selected) {
    if (node_index < 0 || std::size_t(node_index) >= gltf.nodes.size())
      reader.fail("no node " + std::to_string(node_index));
    if (++depth_guard > int(gltf.nodes.size()) * 4 + 64) reader.fail("the node hierarchy has a cycle");
    const tinygltf::Node& node = gltf.nodes[std::size_t(node_index)];
    const Mat4 world = multiply(parent, local_transform(node));
    selected = selected || node.name == options.mesh;
    if (node.mesh >= std::int64_t(gltf.meshes.size()))
      reader.fail("node \"" + node.name + "\" has no mesh " + std::to_string(node.mesh));
    if (node.mesh >= 0) {
      const tinygltf::Mesh& gm = gltf.meshes[std::size_t(node.mesh)];
      if (options.mesh.empty() || selected || gm.name == options.mesh) {
        matched = true;
        if (!rig && node.extras.IsObject() && node.extras.Has("finray") && node.extras.Get("finray").IsObject())
          rig = RigExtras{&node.extras.Get("finray"), std::uint32_t(mesh.positions.size()), world};
        std::map<std::array<int, 4>, std::pair<std::uint32_t, std::uint32_t>> shared;  // -> first vertex, count
        for (std::size_t pi = 0; pi < gm.primitives.size(); ++pi) {
          read_primitive(gm, pi, world, reader, materials, shared, out);
        }
      }
    }
    for (int child : node.children) visit(child, world, selected);
  };
  const int scene = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
  if (gltf.scenes.empty()) {
    for (std::size_t n = 0; n < gltf.nodes.size(); ++n) visit(int(n), identity(), false);
  } else {
    if (std::size_t(scene) >= gltf.scenes.size()) reader.fail("no scene " + std::to_string(scene));
    for (int n : gltf.scenes[std::size_t(scene)].nodes) visit(n, identity(), false);
  }
  if (!matched) throw std::runtime_error(file + ": no mesh or node named \"" + options.mesh + "\"");
  if (mesh.indices.empty()) throw std::runtime_error(file + ": no triangles to swim with");
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) mesh.colors.clear();
  validate_mesh(mesh);

  GltfOptions placed = options;
  if (rig && !placed.head) placed.head = rig_direction(*rig, "head");
  if (rig && !placed.up) placed.up = rig_direction(*rig, "up");
  place_in_fish_space(out, placed, file);
  if (rig) read_rig_fins(*rig, out, file);
  return out;
}

GltfFish load_model_fish(const std::filesystem::path& path, const GltfOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb" ? load_gltf_fish(path, options) : load_assimp_fish(path, options);
}

}  // namespace finray::fish
