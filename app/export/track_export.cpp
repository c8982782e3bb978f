// The posed swim written in the trackers' layouts (app/export/track_export.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "app/export/track_export.h"

namespace finray::app {
namespace {

// The rest vertex nearest `p` among `vertices` (all, when empty).
std::uint32_t nearest_vertex(const Mesh& mesh, Vec3f p, std::span<const std::uint32_t> vertices) {
  std::uint32_t best = 0;
  float best_d = std::numeric_limits<float>::max();
  auto look = [&](std::uint32_t i) {
    const Vec3f e = mesh.positions[i] - p;
    const float d = dot(e, e);
    if (d < best_d) best_d = d, best = i;
  };
  if (vertices.empty())
    for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) look(i);
  for (std::uint32_t i : vertices) look(i);
  return best;
}

std::string number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6f", x);
  return s;
}

std::string header_line(const char* layout, double frame_rate, const std::string& more) {
  std::ostringstream out;
  out << "# finray " << layout << ": fps=" << frame_rate << " units=m plane=world" << more << '\n';
  return out.str();
}

// A "key=a,b,c" word of the "# finray" line (a stream: GCC 12 bug 105651 warns falsely on concatenation).
std::string word(const char* key, std::span<const std::string> values) {
  std::ostringstream out;
  out << ' ' << key << '=';
  for (std::size_t k = 0; k < values.size(); ++k) out << (k ? "," : "") << values[k];
  return out.str();
}

// The midline's points' stations, evenly along the body.
std::string stations_word(std::size_t count) {
  std::vector<std::string> s;
  for (std::size_t k = 0; k < count; ++k) s.push_back(number(double(k) / double(count - 1)));
  return word("stations", s);
}

std::string point_name(std::size_t k, std::size_t count) {
  return k == 0 ? "snout" : k + 1 == count ? "tail_tip" : "spine" + std::to_string(k);
}

}  // namespace

std::vector<MeshKeypoint> mesh_keypoints(const swim::Rig& rig) {
  const Mesh& mesh = rig.model.mesh;
  std::vector<MeshKeypoint> out;
  for (const char* eye : {"eye_left", "eye_right"}) {  // each triangle corner of the part's, as its centre weighs them
    MeshKeypoint k{eye, {}};
    for (std::size_t t = 0; t < triangle_count(mesh); ++t)
      if (mesh.parts[mesh.triangle_part[t]].name == eye)
        for (int c = 0; c < 3; ++c) k.vertices.push_back(mesh.indices[3 * t + std::size_t(c)]);
    if (!k.vertices.empty()) out.push_back(std::move(k));
  }
  for (const fish::FinAxis& fin : rig.fin_axes) {
    if (fin.kind == fish::FinKind::caudal) {
      const Vec3f mid = (fin.root + fin.tip) * 0.5f;  // the caudal's axis runs across the span, through its root
      out.push_back({"caudal_peduncle", {nearest_vertex(mesh, mid, fin.vertices)}});
      continue;
    }
    if (fin.kind != fish::FinKind::pectoral && fin.kind != fish::FinKind::dorsal) continue;
    const std::string name = fin.kind == fish::FinKind::dorsal ? "dorsal_origin"
                                                                : std::string("pectoral_") + (fin.side > 0 ? "left" : "right");
    if (std::any_of(out.begin(), out.end(), [&](const MeshKeypoint& k) { return k.name == name; })) continue;
    out.push_back({name, {nearest_vertex(mesh, fin.root, fin.vertices)}});
  }
  return out;
}

PosedFrame posed_frame(const swim::Rig& rig, std::span<const MeshKeypoint> keypoints, const swim::FishPose& pose,
                       int count, double time, double scale) {
  PosedFrame f;
  f.time = time;
  const double last = rig.rest_samples.last_station(), snout = last - rig.model.length;
  for (int k = 0; k < count; ++k)
    f.midline.push_back(swim::spine_at(rig, pose, snout + rig.model.length * k / (count - 1)) * scale);
  f.middle = swim::spine_at(rig, pose, 0.5 * last) * scale;
  f.keypoints.push_back({"snout", f.midline.front()});
  for (const MeshKeypoint& k : keypoints) {
    Vec3d sum{};
    for (std::uint32_t v : k.vertices) sum += to_double(pose.positions[v]);
    f.keypoints.push_back({k.name, sum / double(k.vertices.size())});
  }
  f.keypoints.push_back({"tail_tip", f.midline.back()});
  return f;
}

std::string write_track(std::span<const PosedFish> fish, TrackFormat format, double frame_rate) {
  std::ostringstream out;
  if (fish.empty() || fish.front().frames.empty()) return out.str();
  const PosedFrame& first = fish.front().frames.front();
  const std::size_t points = first.midline.size();
  if (format == TrackFormat::keypoints) {  // DeepLabCut's layout, x, y, z per part (as its 3D projects write)
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < points; ++k) parts.push_back(point_name(k, points));
    const std::string midline = word("midline", parts);
    for (const auto& [name, p] : first.keypoints)
      if (name != "snout" && name != "tail_tip") parts.push_back(name);
    out << header_line("keypoints", frame_rate, midline + stations_word(points));
    const bool several = fish.size() > 1;
    out << "scorer";
    for (std::size_t i = 0; i < fish.size() * parts.size() * 3; ++i) out << ",finray";
    if (several) {
      out << "\nindividuals";
      for (const PosedFish& f : fish)
        for (std::size_t i = 0; i < parts.size() * 3; ++i) out << ',' << f.id;
    }
    out << "\nbodyparts";
    for (std::size_t f = 0; f < fish.size(); ++f)
      for (const std::string& p : parts) out << ',' << p << ',' << p << ',' << p;
    out << "\ncoords";
    for (std::size_t i = 0; i < fish.size() * parts.size(); ++i) out << ",x,y,z";
    out << '\n';
    for (std::size_t t = 0; t < fish.front().frames.size(); ++t) {
      out << std::lround(fish.front().frames[t].time * frame_rate);  // the shot's frame
      for (const PosedFish& f : fish) {
        const PosedFrame& fr = f.frames[t];
        auto put = [&](Vec3d p) { out << ',' << number(p.x) << ',' << number(p.y) << ',' << number(p.z); };
        for (const Vec3d& p : fr.midline) put(p);
        for (const auto& [name, p] : fr.keypoints)
          if (name != "snout" && name != "tail_tip") put(p);
      }
      out << '\n';
    }
    return out.str();
  }
  const bool midline = format == TrackFormat::midline;
  out << header_line(midline ? "midline" : "trajectory", frame_rate, midline ? stations_word(points) : "");
  out << "time,id";
  if (midline)
    for (std::size_t k = 0; k < points; ++k) out << ",x" << k << ",y" << k << ",z" << k;
  else
    out << ",x,y,z";
  out << '\n';
  for (std::size_t t = 0; t < fish.front().frames.size(); ++t)
    for (const PosedFish& f : fish) {
      const PosedFrame& fr = f.frames[t];
      out << number(fr.time) << ',' << f.id;
      if (midline)
        for (const Vec3d& p : fr.midline) out << ',' << number(p.x) << ',' << number(p.y) << ',' << number(p.z);
      else
        out << ',' << number(fr.middle.x) << ',' << number(fr.middle.y) << ',' << number(fr.middle.z);
      out << '\n';
    }
  return out.str();
}

}  // namespace finray::app
