#include "app/scene/track_layouts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <numbers>
#include <regex>
#include <sstream>

namespace finray::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string seconds(double t) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g s", t);
  return s;
}

// What a file finray wrote says of itself on its "# finray" line: key=value words.
std::map<std::string, std::string> finray_header(const std::vector<std::string>& comments) {
  std::map<std::string, std::string> meta;
  for (const std::string& c : comments) {
    if (c.rfind("finray", 0) != 0) continue;
    std::istringstream words(c);
    for (std::string w; words >> w;)
      if (const std::size_t eq = w.find('='); eq != std::string::npos) meta[w.substr(0, eq)] = w.substr(eq + 1);
  }
  return meta;
}

// The header's columns by role: the scene's mapping first, else the usual names.
class Columns {
 public:
  Columns(const std::vector<CsvCell>& header, const TrackDesc& desc, const CsvReader& csv)
      : header_(header), desc_(&desc) {
    for (const auto& [role, name] : desc.columns)
      if (find_named(name) < 0)
        csv.fail(header.front(),
                 "no column \"" + name + "\" (given for \"" + role + "\") in the header" + suggestion(name));
  }
  // The column of `role`, by the mapping or by any of `names` (case-insensitive); -1: none.
  int find(const std::string& role, std::initializer_list<std::string> names) const {
    if (const auto it = desc_->columns.find(role); it != desc_->columns.end()) return find_named(it->second);
    for (const std::string& n : names)
      for (std::size_t i = 0; i < header_.size(); ++i)
        if (lower(header_[i].text) == n) return int(i);
    return -1;
  }
  int find_named(const std::string& name) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i].text == name) return int(i);
    return -1;
  }
  std::string suggestion(const std::string& name) const {
    std::vector<std::string> names;
    for (const CsvCell& c : header_) names.push_back(c.text);
    const std::string near = nearest(name, names);
    return near.empty() ? "" : " (did you mean \"" + near + "\"?)";
  }

 private:
  const std::vector<CsvCell>& header_;
  const TrackDesc* desc_;
};

// Turns a row's time cell (seconds) or frame cell (frames at `fps`), or the row's count, into seconds.
struct Clock {
  int time = -1, frame = -1;
  double fps = 0;
  double at(const CsvReader& csv, const std::vector<CsvCell>& row, std::size_t count) const {
    if (time >= 0) return csv.number(row[std::size_t(time)], "time");
    if (frame >= 0) return csv.number(row[std::size_t(frame)], "frame") / fps;
    return double(count) / fps;
  }
};

// The frame at `t` appended to `fish` (its time must come after the last).
RawFish& append_frame(RawFish& fish, double t, const CsvReader& csv, const CsvCell& where) {
  if (!std::isfinite(t)) csv.fail(where, "the time is missing");
  if (!fish.times.empty() && !(t > fish.times.back()))
    csv.fail(where, "time runs backwards" + std::string(fish.id.empty() ? "" : " for fish \"" + fish.id + "\"") + ": " +
                        seconds(t) + " after " + seconds(fish.times.back()));
  fish.times.push_back(t);
  fish.headings.push_back(kNaN);
  return fish;
}

// The individual `id` of the track (added when new), and the frame at `t` appended to it.
RawFish& frame_of(RawTrack& track, const std::string& id, double t, const CsvReader& csv, const CsvCell& where) {
  auto it = std::find_if(track.fish.begin(), track.fish.end(), [&](const RawFish& f) { return f.id == id; });
  if (it == track.fish.end()) {
    track.fish.push_back({id, {}, {}, {}, {}});
    it = track.fish.end() - 1;
  }
  return append_frame(*it, t, csv, where);
}

void check_row(const CsvReader& csv, const std::vector<CsvCell>& row, std::size_t need) {
  if (row.size() < need)
    csv.fail(row.back(),
             "the row has " + std::to_string(row.size()) + " cells where the header has " + std::to_string(need));
}

// A keypoint file's header: which fish, body part and coordinate each column holds.
struct KeypointHeader {
  std::vector<CsvCell> coords;  // the "coords" row
  std::vector<std::string> ids, parts;
  struct Slot {
    int fish = -1, part = -1;
    char coord = 0;  // 'x', 'y', 'z' or 'l' (likelihood)
  };
  std::vector<Slot> slots;  // per column
  bool three_d = false;
  bool frames = false;  // a frame's row follows the header
};

// The rows after "scorer" up to "coords"; `row` is left holding the first frame's.
KeypointHeader read_keypoint_header(CsvReader& csv, std::vector<CsvCell>& row) {
  std::vector<std::string> individuals, parts;
  KeypointHeader h;
  while (csv.next(row)) {
    const std::string what = lower(row.front().text);
    std::vector<std::string>* into = what == "individuals" ? &individuals : what == "bodyparts" ? &parts : nullptr;
    if (into)
      for (const CsvCell& c : row) into->push_back(c.text);
    else if (what == "coords") h.coords = row;
    else {
      h.frames = true;
      break;
    }
  }
  if (h.coords.empty()) csv.fail_at(csv.line(), 1, "a keypoint file needs a \"bodyparts\" and a \"coords\" row");
  if (parts.empty()) csv.fail_at(h.coords.front().line, 1, "a keypoint file needs a \"bodyparts\" row");
  auto index = [](std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return int(it - names.begin());
    names.push_back(name);
    return int(names.size() - 1);
  };
  h.slots.resize(h.coords.size());
  for (std::size_t c = 1; c < h.coords.size(); ++c) {
    const std::string coord = lower(h.coords[c].text);
    if (coord != "x" && coord != "y" && coord != "z" && coord != "likelihood")
      csv.fail(h.coords[c], "coordinate \"" + h.coords[c].text + "\": a keypoint's are x, y, z and likelihood");
    h.slots[c] = {index(h.ids, c < individuals.size() ? individuals[c] : ""),
                  index(h.parts, c < parts.size() ? parts[c] : ""), coord == "likelihood" ? 'l' : coord[0]};
    h.three_d |= coord == "z";
  }
  return h;
}

// DeepLabCut's keypoints: rows "scorer", "individuals" (multi-animal),
// "bodyparts", "coords", then one row a frame; the midline's parts those the
// scene names, else all, in order.
RawTrack read_keypoints(CsvReader& csv, std::vector<CsvCell>& row, const TrackDesc& desc, const Clock& clock) {
  const KeypointHeader h = read_keypoint_header(csv, row);
  RawTrack track;
  track.point_names = h.parts, track.three_d = h.three_d;
  std::vector<int> place(h.parts.size(), -1);  // each part's place on the midline (-1: not on it)
  const std::vector<std::string>& wanted = desc.points.empty() ? h.parts : desc.points;
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const auto it = std::find(h.parts.begin(), h.parts.end(), wanted[k]);
    if (it == h.parts.end()) csv.fail_at(h.coords.front().line, 1, "no body part \"" + wanted[k] + "\" in the file");
    place[std::size_t(it - h.parts.begin())] = int(k);
  }
  const std::size_t k_count = wanted.size();
  track.points = int(k_count);
  if (k_count == 0) csv.fail(h.coords.front(), "a keypoint file needs at least one body part");
  if (!h.frames) csv.fail_at(csv.line(), 1, "the file has a header but no frames");
  const std::size_t rows = csv.lines_left() + 1;  // every fish's storage made at once
  for (const std::string& id : h.ids) {
    RawFish& f = track.fish.emplace_back();
    f.id = id;
    f.times.reserve(rows), f.headings.reserve(rows), f.points.reserve(rows * k_count);
  }
  std::vector<Vec3d> frame(h.ids.size() * k_count);
  std::vector<double> likely(h.ids.size() * k_count);
  std::size_t count = 0;
  do {
    check_row(csv, row, h.coords.size());
    const double t = clock.at(csv, row, count++);
    std::fill(frame.begin(), frame.end(), Vec3d{kNaN, kNaN, 0});
    std::fill(likely.begin(), likely.end(), 1.0);
    for (std::size_t c = 1; c < h.coords.size(); ++c) {
      const KeypointHeader::Slot s = h.slots[c];
      const int k = place[std::size_t(s.part)];
      if (k < 0) continue;
      const std::size_t at = std::size_t(s.fish) * k_count + std::size_t(k);
      const double v = csv.number(row[c], h.coords[c].text);
      if (s.coord == 'x') frame[at].x = v;
      else if (s.coord == 'y') frame[at].y = v;
      else if (s.coord == 'z') frame[at].z = v;
      else likely[at] = std::isfinite(v) ? v : 0;
    }
    for (std::size_t f = 0; f < h.ids.size(); ++f) {
      RawFish& fish = append_frame(track.fish[f], t, csv, row.front());
      for (std::size_t k = 0; k < k_count; ++k) {
        const std::size_t at = f * k_count + k;
        fish.points.push_back(likely[at] < desc.likelihood ? Vec3d{kNaN, kNaN, kNaN} : frame[at]);
      }
    }
  } while (csv.next(row));
  return track;
}

// SLEAP's analysis CSV: "track", "frame_idx", "instance.score", then NODE.x, NODE.y, NODE.score; a row an instance.
RawTrack read_sleap(CsvReader& csv, std::vector<CsvCell>& row, const TrackDesc& desc, const Clock& clock,
                    const Columns& columns) {
  const std::vector<CsvCell> header = row;
  RawTrack track;
  std::vector<int> x_of;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& h = header[c].text;
    if (h.size() > 2 && h.ends_with(".x")) {
      if (c + 1 >= header.size() || !header[c + 1].text.ends_with(".y"))
        csv.fail(header[c], "column " + h + " is not followed by its node's .y");
      track.point_names.push_back(h.substr(0, h.size() - 2));
      x_of.push_back(int(c));
    }
  }
  std::vector<int> order;
  for (const std::string& name : desc.points.empty() ? track.point_names : desc.points) {
    const auto it = std::find(track.point_names.begin(), track.point_names.end(), name);
    if (it == track.point_names.end()) csv.fail(header.front(), "no node \"" + name + "\" in the header");
    order.push_back(x_of[std::size_t(it - track.point_names.begin())]);
  }
  track.points = int(order.size());
  if (order.empty()) csv.fail(header.front(), "a SLEAP file needs its nodes' NODE.x and NODE.y columns");
  const int id = columns.find("id", {"track"});
  std::size_t count = 0;
  while (csv.next(row)) {
    check_row(csv, row, header.size());
    const double t = clock.at(csv, row, count++);
    RawFish& fish = frame_of(track, id >= 0 ? row[std::size_t(id)].text : "", t, csv, row.front());
    for (int c : order) {
      const std::size_t x = std::size_t(c);
      const bool score = x + 2 < header.size() && header[x + 2].text.ends_with(".score");
      const double likely = score ? csv.number(row[x + 2], header[x + 2].text) : 1;
      const Vec3d p{csv.number(row[x], header[x].text), csv.number(row[x + 1], header[x + 1].text), 0};
      fish.points.push_back(std::isfinite(likely) && likely < desc.likelihood ? Vec3d{kNaN, kNaN, kNaN} : p);
    }
  }
  return track;
}

// Columns named LETTER + number ("x0", "x_1", "angle3"), by their numbers in order.
std::vector<std::pair<int, int>> numbered(const std::vector<CsvCell>& header, const std::regex& pattern) {
  std::vector<std::pair<int, int>> out;  // (number, column)
  std::smatch m;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string h = lower(header[c].text);
    if (std::regex_match(h, m, pattern)) out.push_back({std::stoi(m[m.size() - 1].str()), int(c)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

const std::regex kNumberedX("x_?([0-9]{1,6})");
const std::regex kAngle("(tail_)?(angle|segment|theta)_?([0-9]{1,6})");

// Each numbered x column with the y (required) and z (optional) of its
// number: a midline's points or a wide trajectory's fish (`what` names them).
struct NumberedColumns {
  int number, x, y, z;
};
std::vector<NumberedColumns> numbered_xyz(const std::vector<CsvCell>& header, const Columns& columns,
                                          const CsvReader& csv, const char* what) {
  std::vector<NumberedColumns> out;
  for (auto [n, c] : numbered(header, kNumberedX)) {
    const std::string k = std::to_string(n);
    const int y = columns.find("", {"y" + k, "y_" + k}), z = columns.find("", {"z" + k, "z_" + k});
    if (y < 0) csv.fail(header[std::size_t(c)], std::string(what) + " " + k + " has an x column but no y" + k);
    out.push_back({n, c, y, z});
  }
  return out;
}

// A trajectory of several fish a row: x1, y1 [, z1], x2, y2, ... (idtracker.ai's layout), each fish its number.
RawTrack read_wide(CsvReader& csv, std::vector<CsvCell>& row, const Clock& clock, const Columns& columns) {
  const std::vector<CsvCell> header = row;
  const std::vector<NumberedColumns> fish = numbered_xyz(header, columns, csv, "fish");
  RawTrack track;
  std::vector<std::string> ids;
  for (const NumberedColumns& f : fish) track.three_d |= f.z >= 0, ids.push_back(std::to_string(f.number));
  const auto at = [&](int c) { return c >= 0 ? csv.number(row[std::size_t(c)], header[std::size_t(c)].text) : 0; };
  std::size_t count = 0;
  while (csv.next(row)) {
    check_row(csv, row, header.size());
    const double t = clock.at(csv, row, count++);
    for (std::size_t i = 0; i < fish.size(); ++i)
      frame_of(track, ids[i], t, csv, row.front()).points.push_back({at(fish[i].x), at(fish[i].y), at(fish[i].z)});
  }
  return track;
}

// One row a fish and a frame: a midline's points x0, y0 [, z0], x1, ... (each
// point's columns numbered from 0), a trajectory's x, y [, z] [, heading], or
// a tail's angles angle0, angle1, ... with the head's x, y and heading where given.
RawTrack read_rows(CsvReader& csv, std::vector<CsvCell>& row, const TrackDesc& desc, const Clock& clock,
                   const Columns& columns, TrackFormat format) {
  const std::vector<CsvCell> header = row;
  RawTrack track;
  std::vector<std::array<int, 3>> xyz;  // per point: its x, y, z columns (-1: none)
  std::vector<int> angles;
  if (format == TrackFormat::midline) {
    for (const NumberedColumns& p : numbered_xyz(header, columns, csv, "point")) {
      xyz.push_back({p.x, p.y, p.z});
      track.three_d |= p.z >= 0;
    }
    if (xyz.empty()) csv.fail(header.front(), "a midline file needs columns x0, y0, x1, y1, ... (snout first)");
  } else {
    const int x = columns.find(
        "x", {"x", "pos_x", "x_pos", "position_x", "centroid_x", "x#wcentroid", "pos. x", "x (px)", "x (mm)", "x (m)"});
    const int y = columns.find(
        "y", {"y", "pos_y", "y_pos", "position_y", "centroid_y", "y#wcentroid", "pos. y", "y (px)", "y (mm)", "y (m)"});
    const int z = columns.find("z", {"z", "pos_z", "z_pos", "position_z", "centroid_z", "z (mm)", "z (m)"});
    if (format == TrackFormat::tail_angles) {
      for (auto [n, c] : numbered(header, kAngle)) angles.push_back(c);
      if (angles.empty()) csv.fail(header.front(), "a tail-angle file needs columns angle0, angle1, ...");
    } else if (x < 0 && !numbered(header, kNumberedX).empty()) {  // wide: x1, y1, x2, y2, ... one fish each
      return read_wide(csv, row, clock, columns);
    } else if (x < 0 || y < 0) {
      csv.fail(header.front(), std::string("no ") + (x < 0 ? "x" : "y") +
                                   " column in the header: name it with \"columns\": {\"" + (x < 0 ? "x" : "y") +
                                   "\": ...}" + columns.suggestion(x < 0 ? "x" : "y"));
    }
    if (x >= 0 && y >= 0) xyz.push_back({x, y, z});
    track.three_d = z >= 0;
  }
  const int id = columns.find("id", {"id", "track", "track_id", "individual", "identity", "fish", "animal"});
  const int heading = columns.find("heading", {"heading", "angle", "orientation", "theta", "yaw"});
  track.headings = heading >= 0;
  track.points =
      format == TrackFormat::tail_angles ? int(angles.size()) + 2 : int(std::max<std::size_t>(xyz.size(), 1));
  const double to_radians = desc.heading_degrees ? std::numbers::pi / 180 : 1;
  const double angle_unit = desc.angle_degrees ? std::numbers::pi / 180 : 1;
  std::size_t count = 0;
  while (csv.next(row)) {
    check_row(csv, row, header.size());
    const double t = clock.at(csv, row, count++);
    RawFish& fish = frame_of(track, id >= 0 ? row[std::size_t(id)].text : "", t, csv, row.front());
    for (const auto& c : xyz)
      fish.points.push_back({csv.number(row[std::size_t(c[0])], header[std::size_t(c[0])].text),
                             csv.number(row[std::size_t(c[1])], header[std::size_t(c[1])].text),
                             c[2] >= 0 ? csv.number(row[std::size_t(c[2])], header[std::size_t(c[2])].text) : 0});
    if (heading >= 0) fish.headings.back() = csv.number(row[std::size_t(heading)], "heading") * to_radians;
    if (format == TrackFormat::tail_angles) {
      if (xyz.empty()) fish.points.push_back({0, 0, 0});
      fish.angles.emplace_back();
      for (int c : angles)
        fish.angles.back().push_back(csv.number(row[std::size_t(c)], header[std::size_t(c)].text) * angle_unit);
    }
  }
  return track;
}

// The layout of a header row, when the scene does not name it.
TrackFormat layout_of(const std::vector<CsvCell>& header) {
  const std::string first = lower(header.front().text);
  if (first == "scorer") return TrackFormat::keypoints;
  bool frame_idx = false, dot_x = false;
  for (const CsvCell& c : header) frame_idx |= lower(c.text) == "frame_idx", dot_x |= c.text.ends_with(".x");
  if (frame_idx && dot_x) return TrackFormat::sleap;
  if (!numbered(header, kAngle).empty()) return TrackFormat::tail_angles;
  const auto xs = numbered(header, kNumberedX);
  if (!xs.empty() && xs.front().first == 0) return TrackFormat::midline;
  return TrackFormat::trajectory;
}

}  // namespace

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; std::getline(in, w, by);) out.push_back(w);
  return out;
}

// The raw track by the layout the scene names or the header shows; `format` and `meta` filled.
// A file finray wrote names its midline's keypoints, which `desc` takes when it names none.
RawTrack read_raw(CsvReader& csv, TrackDesc& desc, double frame_rate, TrackFormat& format,
                  std::map<std::string, std::string>& meta, std::vector<std::string>& warnings) {
  std::vector<CsvCell> row;
  if (!csv.next(row)) csv.fail_at(0, 0, "the file has no header row");
  meta = finray_header(csv.comments());
  if (desc.points.empty() && meta.count("midline")) desc.points = split(meta["midline"], ',');
  format = desc.format != TrackFormat::automatic ? desc.format : layout_of(row);
  const Columns columns(row, desc, csv);
  Clock clock;
  if (format != TrackFormat::keypoints) {
    clock.time = columns.find("time", {"time", "t", "seconds", "time (s)", "timestamp", "time_s"});
    clock.frame = columns.find("frame", {"frame", "frame_idx", "frames", "frame_number", "index"});
  }
  clock.fps = desc.fps > 0 ? desc.fps : meta.count("fps") ? std::atof(meta["fps"].c_str()) : 0;
  if (clock.time < 0 && !(clock.fps > 0)) {
    clock.fps = frame_rate;
    warnings.push_back("its frame rate is not given: taken as the shot's, " + std::to_string(int(frame_rate)) +
                       " fps (give the track an \"fps\")");
  }
  if (format == TrackFormat::keypoints) {
    if (lower(row.front().text) != "scorer") csv.fail(row.front(), "a keypoint file starts with a \"scorer\" row");
    return read_keypoints(csv, row, desc, clock);
  }
  if (format == TrackFormat::sleap) return read_sleap(csv, row, desc, clock, columns);
  return read_rows(csv, row, desc, clock, columns, format);
}

}  // namespace finray::app
