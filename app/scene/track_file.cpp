#include "app/scene/track_file.h"

#include <algorithm>
#include <cmath>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "app/scene/csv_table.h"
#include "app/scene/track_layouts.h"

namespace finray::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A tracked image's (x, y, z) in the world's axes, by the plane it lies in.
Vec3d in_world(Vec3d p, TrackPlane plane) {
  if (plane == TrackPlane::top) return {p.x, 0, p.y};
  if (plane == TrackPlane::side) return {p.x, -p.y, 0};
  return p;
}

// A tail-angle frame's midline: from the head's point along its heading, the
// head held straight, then each segment at its angle (toward the fish's left
// seen from above, toward its back seen from the side).
std::vector<Vec3d> tail_midline(Vec3d snout, Vec3d forward, TrackPlane plane, std::vector<double> angles,
                                const TrackDesc& desc, double length) {
  if (desc.relative_angles) std::partial_sum(angles.begin(), angles.end(), angles.begin());
  const Vec3d up = plane == TrackPlane::side ? Vec3d{0, 0, -1} : Vec3d{0, 1, 0};
  const Vec3d left = normalize(cross(up, forward));
  std::vector<Vec3d> p = {snout, snout - forward * (desc.head * length)};
  const double segment = (1 - desc.head) * length / double(angles.size());
  for (double a : angles) p.push_back(p.back() + (-forward * std::cos(a) + left * std::sin(a)) * segment);
  return p;
}

double median_midline_length(const RawTrack& track) {
  std::vector<double> lengths;
  const std::size_t k = std::size_t(track.points);
  for (const RawFish& f : track.fish)
    for (std::size_t i = 0; i + 1 <= f.points.size() / k; ++i) {
      double l = 0;
      for (std::size_t j = 0; j + 1 < k; ++j) l += distance(f.points[i * k + j], f.points[i * k + j + 1]);
      if (std::isfinite(l)) lengths.push_back(l);
    }
  if (lengths.empty()) return 0;
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
  return lengths[lengths.size() / 2];
}

// Metres per file unit: the units named, else the midline made the fish's length, else metres; each assumption a warning.
double metres_per_unit(const TrackDesc& desc, const std::map<std::string, std::string>& meta, const RawTrack& raw,
                       bool angles, double fish_length, std::vector<std::string>& warnings) {
  const std::string units = !desc.units.empty() ? desc.units : meta.count("units") ? meta.at("units") : "";
  if (units == "m") return 1;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  if (units == "px") return desc.metres_per_pixel;
  const double tracked = raw.points > 1 && !angles ? median_midline_length(raw) : 0;
  if (tracked > 0) {
    std::ostringstream w;
    w << "its units are not given: scaled so that its fish is " << fish_length << " m long (its midline is " << tracked
      << " units; give \"units\" to keep the track's own size)";
    warnings.push_back(w.str());
    return fish_length / tracked;
  }
  if (!angles) warnings.push_back("its units are not given: taken as metres (give \"units\")");
  return 1;
}

// Each raw fish in the world: scaled, in its plane, placed; its time from the shot's first frame.
// The plane the tracked image lies in: the scene's, the file's own, else the data's (3D: the world; 2D: from above).
TrackPlane plane_of(const TrackDesc& desc, const std::map<std::string, std::string>& meta, const RawTrack& raw,
                    std::vector<std::string>& warnings) {
  if (desc.plane) return *desc.plane;
  if (const auto it = meta.find("plane"); it != meta.end())
    return it->second == "side" ? TrackPlane::side : it->second == "world" ? TrackPlane::world : TrackPlane::top;
  if (raw.three_d) return TrackPlane::world;
  warnings.push_back("the plane of its image is not given: a tank seen from above (\"plane\": \"top\")");
  return TrackPlane::top;
}

// What moves the scaled track into place: its (0, 0) to "origin", else its
// mean point to the fish's place (a track in the world stays where it is).
Vec3d placement(const RawTrack& raw, const TrackDesc& desc, TrackPlane plane, double scale, Vec3d centre) {
  if (desc.origin || plane == TrackPlane::world) return desc.origin.value_or(Vec3d{0, 0, 0});
  Vec3d sum{};
  double n = 0;
  for (const RawFish& f : raw.fish)
    for (const Vec3d& p : f.points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) sum += in_world(p, plane) * scale, n += 1;
  return n > 0 ? centre - sum / n : centre;
}

// Each raw fish brought into the world, in place: scaled, in its plane,
// placed; its time from the shot's first frame.
std::vector<swim::TrackedFish> to_world(RawTrack&& raw, const TrackDesc& desc,
                                        const std::map<std::string, std::string>& meta, bool angles, double fish_length,
                                        Vec3d centre, std::vector<std::string>& warnings) {
  const double scale = metres_per_unit(desc, meta, raw, angles, fish_length, warnings);
  const TrackPlane plane = plane_of(desc, meta, raw, warnings);
  const Vec3d shift = placement(raw, desc, plane, scale, centre);
  double t0 = meta.empty() ? 1e300 : 0;  // a file finray wrote keeps its shot's clock
  for (const RawFish& f : raw.fish) t0 = std::min(t0, f.times.front());
  std::vector<swim::TrackedFish> out;
  for (RawFish& f : raw.fish) {
    swim::TrackedFish& t = out.emplace_back();
    t.id = std::move(f.id);
    t.points = raw.points;
    t.times = std::move(f.times);
    for (double& x : t.times) x -= t0 + desc.start;
    for (std::size_t i = 0; raw.headings && i < t.times.size(); ++i) {
      const double h = f.headings[i];
      t.headings.push_back(std::isfinite(h) ? normalize(in_world({std::cos(h), std::sin(h), 0}, plane))
                                            : Vec3d{kNaN, kNaN, kNaN});
    }
    if (!angles) {
      t.positions = std::move(f.points);
      for (Vec3d& p : t.positions) p = in_world(p, plane) * scale + shift;
    }
    for (std::size_t i = 0; angles && i < t.times.size(); ++i) {
      const Vec3d forward = raw.headings && std::isfinite(t.headings[i].x) ? t.headings[i] : Vec3d{-1, 0, 0};
      const std::vector<Vec3d> m =
          tail_midline(in_world(f.points[i], plane) * scale + shift, forward, plane, f.angles[i], desc, fish_length);
      t.positions.insert(t.positions.end(), m.begin(), m.end());
    }
    if (angles) {
      t.stations = {0};
      for (int j = 0; j <= raw.points - 2; ++j)
        t.stations.push_back(desc.head + (1 - desc.head) * j / (raw.points - 2.0));
    } else if (meta.count("stations")) {
      for (const std::string& x : split(meta.at("stations"), ',')) t.stations.push_back(std::atof(x.c_str()));
      if (t.stations.size() != std::size_t(raw.points)) t.stations.clear();
    }
  }
  return out;
}

}  // namespace

TrackFile parse_track(std::string_view text, const std::string& name, const TrackDesc& desc, double fish_length,
                      Vec3d centre, double frame_rate) {
  CsvReader csv(text, name);
  TrackFile file;
  std::map<std::string, std::string> meta;
  TrackDesc d = desc;
  RawTrack raw = read_raw(csv, d, frame_rate, file.format, meta, file.warnings);
  if (raw.fish.empty()) csv.fail_at(csv.line(), 1, "the file has a header but no frames");
  file.fish =
      to_world(std::move(raw), d, meta, file.format == TrackFormat::tail_angles, fish_length, centre, file.warnings);
  file.finray = !meta.empty();
  return file;
}

namespace {

// A file's bytes mapped into memory, read-only (a track of millions of rows
// is parsed where the page cache holds it, not copied first).
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    struct stat st {};
    if (fd < 0 || ::fstat(fd, &st) != 0) {
      if (fd >= 0) ::close(fd);
      throw SceneError(path.string() + ": error: cannot read the track file");
    }
    size_ = std::size_t(st.st_size);
    if (size_ > 0) data_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (data_ == MAP_FAILED) throw SceneError(path.string() + ": error: cannot read the track file");
  }
  ~MappedFile() {
    if (data_ && data_ != MAP_FAILED) ::munmap(data_, size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view text() const { return data_ ? std::string_view(static_cast<const char*>(data_), size_) : ""; }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

TrackFile read_track(const TrackDesc& desc, double fish_length, Vec3d centre, double frame_rate) {
  const MappedFile file(desc.file);
  return parse_track(file.text(), desc.file.string(), desc, fish_length, centre, frame_rate);
}

TrackDesc read_track_desc(JsonReader track) {
  TrackDesc d;
  if (!track.has("file")) track.fail("", "a track needs its \"file\"");
  d.file = track.path("file", "");
  if (!std::filesystem::is_regular_file(d.file))
    track.fail("file", "track file " + d.file.string() + " does not exist");
  d.format = track.choice("format", d.format, kTrackFormats);
  JsonReader columns = track.object("columns");
  for (const char* role : {"time", "frame", "id", "x", "y", "z", "heading"})
    if (columns.has(role)) d.columns[role] = columns.string(role, "");
  columns.finish();
  d.points = track.strings("points");
  d.individual = track.string("individual", d.individual);
  d.units = track.choice("units", "", {"", "m", "cm", "mm", "px"});
  d.metres_per_pixel = track.number("metres_per_pixel", d.metres_per_pixel, 1e-9, 1e3);
  if (d.units == "px" && !(d.metres_per_pixel > 0)) track.fail("units", "a track in pixels needs \"metres_per_pixel\"");
  if (d.metres_per_pixel > 0 && d.units.empty()) d.units = "px";
  d.fps = track.number("fps", d.fps, 1e-3, 1e6);
  if (track.has("plane")) d.plane = track.choice("plane", TrackPlane::top, kTrackPlanes);
  if (track.has("origin")) {
    const std::array<double, 3> o = track.array3("origin", {0, 0, 0});
    d.origin = Vec3d{o[0], o[1], o[2]};
  }
  d.start = track.number("start", d.start, -1e9, 1e9);
  d.likelihood = track.number("likelihood", d.likelihood, 0, 1);
  d.heading_degrees = track.boolean("heading_degrees", d.heading_degrees);
  d.head = track.number("head", d.head, 0, 0.9);
  d.relative_angles = track.choice("angles", "cumulative", {"cumulative", "relative"}) == "relative";
  d.angle_degrees = track.boolean("angle_degrees", d.angle_degrees);
  if (track.has("smooth")) d.options.smooth = track.number("smooth", d.options.smooth, 0, 10);
  d.options.long_gap = track.number("long_gap", d.options.long_gap, 0, 1e9);
  track.finish();
  return d;
}

}  // namespace finray::app
