#include "app/scene/fish_section.h"

#include <algorithm>
#include <filesystem>

#include "fish/species_list.h"
#include "swim/path.h"

namespace finray::app {
namespace {

constexpr Named<deform::WavePlane> kWavePlanes[] = {{"lateral", deform::WavePlane::lateral},
                                                    {"dorsoventral", deform::WavePlane::dorsoventral}};
constexpr Named<FinSource> kFinSources[] = {{"model", FinSource::model},
                                            {"auto", FinSource::automatic},
                                            {"regions", FinSource::regions},
                                            {"none", FinSource::none}};
constexpr Named<fish::FinKind> kFinKinds[] = {{"pectoral", fish::FinKind::pectoral},
                                              {"pelvic", fish::FinKind::pelvic},
                                              {"dorsal", fish::FinKind::dorsal},
                                              {"anal", fish::FinKind::anal},
                                              {"caudal", fish::FinKind::caudal}};
constexpr Named<swim::FinSpacing> kFinSpacings[] = {{"clustered", swim::FinSpacing::clustered},
                                                    {"even", swim::FinSpacing::even}};

std::string format_seconds(double t) {
  char s[32];
  std::snprintf(s, sizeof s, "%g s", t);
  return s;
}

constexpr Named<fish::HeadSide> kHeadSides[] = {
    {"found", fish::HeadSide::found}, {"left", fish::HeadSide::left}, {"right", fish::HeadSide::right}};
constexpr Named<fish::BodyShape> kBodyShapes[] = {{"found", fish::BodyShape::found},
                                                  {"compressed", fish::BodyShape::compressed},
                                                  {"fusiform", fish::BodyShape::fusiform},
                                                  {"elongate", fish::BodyShape::elongate},
                                                  {"globular", fish::BodyShape::globular}};

// fish.photo: the side photograph and what the builder is told of it.
PhotoDesc read_photo_desc(JsonReader photo) {
  PhotoDesc d;
  auto file = [&](const char* key) -> std::filesystem::path {
    if (!photo.has(key)) return {};
    const std::filesystem::path p = photo.path(key, "");
    if (!std::filesystem::is_regular_file(p)) photo.fail(key, "image file " + p.string() + " does not exist");
    return p;
  };
  if (!photo.has("image")) photo.fail("", "fish.photo needs \"image\": the side photograph");
  if (!photo.has("length"))
    photo.fail("", "fish.photo needs \"length\": the fish's length in metres, snout to tail fork");
  d.image = file("image");
  d.mask = file("mask");
  d.top = file("top");
  fish::PhotoOptions& o = d.options;
  o.length = float(photo.number("length", o.length, 1e-4, 100));
  o.head = photo.choice("head", o.head, kHeadSides);
  o.shape = photo.choice("body_shape", o.shape, kBodyShapes);
  if (photo.has("width")) o.width = float(photo.number("width", 0.65, 0.05, 3));
  if (photo.has("eye")) {
    const std::array<double, 3> e = photo.array3("eye", {0, 0, 0});
    o.eye = Vec2f{float(e[0]), float(e[1])};
    if (e[2] > 0) o.eye_radius = float(e[2]);
  }
  o.add_pectorals = photo.boolean("pectorals", o.add_pectorals);
  o.drop_shadow = photo.boolean("drop_shadow", o.drop_shadow);
  o.flukes = photo.boolean("flukes", o.flukes);
  o.flatfish = photo.boolean("flatfish", o.flatfish);
  o.max_texture = photo.integer("max_texture", o.max_texture, 64, 16384);
  photo.finish();
  return d;
}

// Where the mesh comes from: a photograph, a model file or a procedural species (its size and resolution read by read_fish).
void read_source(JsonReader& fish, FishDesc& f) {
  if (fish.has("photo")) {
    if (fish.has("species") || fish.has("model"))
      fish.fail("photo", "give one of \"species\", \"model\" and \"photo\"");
    f.photo = read_photo_desc(fish.object("photo"));
  } else if (fish.has("model")) {
    if (fish.has("species")) fish.fail("species", "give either \"species\" or \"model\", not both");
    f.model = fish.path("model", "");
    if (!std::filesystem::is_regular_file(f.model))
      fish.fail("model", "model file " + f.model.string() + " does not exist");
    f.mesh = fish.string("mesh", f.mesh);
    if (fish.has("head")) f.head = fish.vec3("head", {});
    if (fish.has("up")) f.up = fish.vec3("up", {});
    if ((f.head && length(*f.head) == 0) || (f.up && length(*f.up) == 0))
      fish.fail(f.head && length(*f.head) == 0 ? "head" : "up", "a direction must not be zero");
  } else {
    f.species = fish.string("species", f.species);
    if (f.species != fish::kFinBox && !fish::is_species(f.species)) {
      std::string names;
      std::vector<std::string> all = {fish::kFinBox};
      for (const fish::SpeciesName& s : fish::kSpeciesNames) {
        names += std::string(names.empty() ? "" : ", ") + s.name;
        all.emplace_back(s.name);
      }
      const std::string best = nearest(f.species, all);
      fish.fail("species", "no procedural species \"" + f.species + "\" (there are " + names + ", and " +
                               fish::kFinBox + ")" + (best.empty() ? "" : "; did you mean \"" + best + "\"?"));
    }
  }
}

// The body axis: fish.axis.
void read_axis(JsonReader axis, FishDesc& f) {
  swim::RigSpec& rig = f.rig;
  rig.degree = axis.integer("degree", rig.degree, 1, 5);
  f.choose_control_points = !axis.has("control_points");
  rig.control_points = axis.integer("control_points", std::max(rig.control_points, rig.degree + 1), 2, 64);
  if (rig.control_points < rig.degree + 1)
    axis.fail("control_points", "a degree-" + std::to_string(rig.degree) + " axis needs at least " +
                                    std::to_string(rig.degree + 1) + " control points");
  rig.preserve_length = axis.choice("preserve_length", swim::LengthPreservation::arc_length, kLengthPreservations);
  axis.finish();
}

// The gait's body wave, fins, recruitment and speed: fish.gait without its changes.
void read_gait(JsonReader& gait, swim::RigSpec& rig) {
  swim::Swim& swim = rig.swim;
  swim::GaitPreset& g = swim.gait;
  deform::BodyWave& w = g.wave;
  // A mode sets every default; keys given beside it, or in files that extend
  // the one that names it, change them one by one. Keys from a base that the
  // mode's file extends are superseded by the mode (they are still checked).
  const int mode_file = gait.file_of("mode");
  if (mode_file >= 0) g = swim::gait_preset(gait.choice("mode", swim::SwimMode::carangiform, kSwimModes));
  auto applies = [&](const char* key) { return gait.has(key) && (mode_file < 0 || gait.file_of(key) <= mode_file); };
  auto number = [&](const char* key, double& value, double lo, double hi) {
    const double v = gait.number(key, value, lo, hi);
    if (applies(key)) value = v;
  };
  number("tail_amplitude", w.tail_amplitude, 0, 1);
  number("wavelength", w.wavelength, 0.05, 100);
  if (applies("envelope") && applies("envelope_rate") && gait.file_of("envelope") == gait.file_of("envelope_rate"))
    gait.fail("envelope_rate", "give either \"envelope\" (quadratic) or \"envelope_rate\" (exponential), not both");
  const auto envelope = gait.array3("envelope", w.envelope);
  const double rate = gait.number("envelope_rate", w.rate, 0, 100);
  const bool quadratic =
      applies("envelope") && (!applies("envelope_rate") || gait.file_of("envelope") < gait.file_of("envelope_rate"));
  if (quadratic) {
    w.shape = deform::EnvelopeShape::quadratic;
    w.envelope = envelope;
  } else if (applies("envelope_rate")) {
    w.shape = deform::EnvelopeShape::exponential;
    w.rate = rate;
  }
  const deform::WavePlane plane = gait.choice("plane", deform::WavePlane::lateral, kWavePlanes);
  if (applies("plane")) w.plane = plane;
  if (w.shape == deform::EnvelopeShape::quadratic && w.envelope[0] + w.envelope[1] + w.envelope[2] == 0)
    gait.fail("envelope", "the envelope is zero at the tail, so it cannot be scaled to \"tail_amplitude\"");
  swim::FinGait& fins = g.fins;
  number("pectoral_amplitude", fins.row_deg, 0, 80);
  number("pectoral_flap", fins.flap_deg, 0, 80);
  number("pectoral_feather", fins.feather_deg, -90, 90);
  number("pectoral_phase", fins.phase_deg, -360, 360);
  number("fin_ratio", fins.ratio, 0.05, 20);
  number("median_wave", fins.median_wave_deg, 0, 80);
  number("median_wavelength", fins.median_wavelength, 0.1, 10);
  number("caudal_flex", fins.caudal_flex_deg, 0, 60);
  number("fin_spread", fins.spread, 0.05, 1);
  number("recruit_from", g.recruit_from, 0, 100);
  number("recruit_to", g.recruit_to, 0, 100);
  if (g.recruit_to > 0 && g.recruit_to <= g.recruit_from)
    gait.fail("recruit_to", "\"recruit_to\" must be above \"recruit_from\" (the speeds over which the body joins in)");
  // Speed or frequency: the one given nearest the scene file wins; both in one file is an error.
  const int speed_file = applies("speed") ? gait.file_of("speed") : -1;
  const int frequency_file = applies("frequency") ? gait.file_of("frequency") : -1;
  if (speed_file >= 0 && speed_file == frequency_file)
    gait.fail("frequency", "give either \"speed\" (the frequency follows from it) or \"frequency\", not both");
  const double speed = gait.number("speed", 1, 0, 100), frequency = gait.number("frequency", w.frequency, 0, 100);
  if (speed_file >= 0 && (frequency_file < 0 || speed_file < frequency_file)) {
    w.frequency = swim::frequency_for_speed(g, speed);
    swim.speed = speed;
  } else if (frequency_file >= 0) w.frequency = frequency;
  else if (mode_file >= 0)
    w.frequency = swim::frequency_for_speed(g, swim.speed = 1.0);  // a mode alone cruises at 1 body length/s
  rig.recoil = gait.boolean("recoil", rig.recoil);
  swim.travel = gait.boolean("travel", swim.travel);
}

// fish.gait.changes: changes of speed or mode during the shot, each from the gait before it.
void read_changes(JsonReader& gait, swim::Swim& swim) {
  double free_from = 0;  // when the previous change's blend is over
  for (JsonReader change : gait.objects("changes")) {
    swim::GaitChange c;
    const swim::GaitPreset& before = swim.changes.empty() ? swim.gait : swim.changes.back().gait;
    c.time = change.number("time", c.time, 0, 1e6);
    c.blend = change.number("blend", c.blend, 0, 1e3);
    if (!change.has("time")) change.fail("", "a gait change needs a \"time\" (seconds)");
    if (c.time < free_from)
      change.fail("time", "this change starts before the one before it has finished blending (at " +
                              format_seconds(free_from) + ")");
    free_from = c.time + c.blend;
    c.gait =
        change.has("mode") ? swim::gait_preset(change.choice("mode", swim::SwimMode::carangiform, kSwimModes)) : before;
    if (c.gait.wave.plane != swim.gait.wave.plane)
      change.fail("mode", "a gait cannot change between the lateral and the dorsoventral plane");
    if (!change.has("speed") && !change.has("mode")) change.fail("", "a gait change needs a \"speed\" or a \"mode\"");
    const double previous = swim.changes.empty() ? swim.speed : swim.changes.back().speed;
    if (!(previous > 0) && !change.has("speed"))
      change.fail("", "give this change a \"speed\": the gait before it has none");
    c.speed = change.number("speed", previous, 0, 100);
    if (!(swim.speed > 0)) gait.fail("changes", "gait changes need the gait's \"speed\" to start from");
    c.frequency = swim::frequency_for_speed(c.gait, c.speed);
    change.finish();
    swim.changes.push_back(c);
  }
}

// fish.path: the points a travelling fish swims through.
void read_path(JsonReader& fish, swim::RigSpec& rig) {
  JsonReader path = fish.object("path");
  for (Vec3f p : path.vec3_list("points")) rig.path.push_back(to_double(p));
  rig.path_closed = path.boolean("closed", rig.path_closed);
  if (rig.path.size() < (rig.path_closed ? 3u : 2u))
    path.fail("points", std::string("a") + (rig.path_closed ? " closed" : "n open") + " path needs at least " +
                            (rig.path_closed ? "3" : "2") + " points");
  try {
    swim::SwimPath check(rig.path, rig.path_closed);
  } catch (const std::invalid_argument& e) {
    path.fail("points", e.what());
  }
  for (const char* key : {"position", "heading"})
    if (fish.has(key)) fish.fail(key, std::string("a fish on a path starts at its first point: drop \"") + key + "\"");
  if (!(rig.swim.speed > 0)) path.fail("", "a fish on a path travels along it: give the gait a \"speed\"");
  rig.swim.travel = true;
  path.finish();
}

// One of fish.fins.regions.
fish::FinRegion read_fin_region(JsonReader region) {
  fish::FinRegion r;
  r.name = region.string("name", r.name);
  if (r.name.empty()) region.fail("", "a fin region needs a \"name\"");
  r.kind = region.choice("kind", fish::FinKind::pectoral, kFinKinds);
  if (region.has("side")) r.side = region.choice("side", "left", {"left", "right"}) == "left" ? 1.0f : -1.0f;
  r.part = region.string("part", r.part);
  r.vertices = region.index_list("vertices");
  if (region.has("box")) {
    JsonReader box = region.object("box");
    r.box = std::pair{box.vec3("min", {}), box.vec3("max", {})};
    if (!box.has("min") || !box.has("max")) box.fail("", "a box needs \"min\" and \"max\"");
    box.finish();
  }
  if (region.has("sphere")) {
    JsonReader sphere = region.object("sphere");
    r.sphere = std::pair{sphere.vec3("center", {}), float(sphere.number("radius", 0, 0, 1e6))};
    if (!sphere.has("center") || !sphere.has("radius")) sphere.fail("", "a sphere needs \"center\" and \"radius\"");
    sphere.finish();
  }
  if (region.has("half_space")) {
    JsonReader half = region.object("half_space");
    r.half_space = std::pair{half.vec3("point", {}), half.vec3("normal", {})};
    if (!half.has("point") || length(r.half_space->second) == 0)
      half.fail("", "a half space needs a \"point\" and a non-zero \"normal\"");
    half.finish();
  }
  if (r.part.empty() && r.vertices.empty() && !r.box && !r.sphere && !r.half_space)
    region.fail("", "a fin region needs a selector: \"part\", \"vertices\", \"box\", \"sphere\" or \"half_space\"");
  region.finish();
  return r;
}

// fish.track: the file read, and the one fish it replays.
void read_fish_track(JsonReader& fish, FishDesc& f) {
  for (const char* key : {"path", "heading"})
    if (fish.has(key)) fish.fail(key, std::string("a tracked fish swims where its track goes: drop \"") + key + "\"");
  f.rig.swim.travel = false;  // the track says where it goes
  JsonReader reader = fish.object("track");
  TrackDesc desc = read_track_desc(reader);
  TrackFile file = read_track(desc, f.length, to_double(f.rig.position), f.rig.swim.frame_rate);
  if (file.finray && desc.options.smooth < 0) desc.options.smooth = 0;
  std::vector<std::string> ids;
  for (const swim::TrackedFish& t : file.fish) ids.push_back(t.id);
  std::size_t pick = 0;
  if (!desc.individual.empty()) {
    const auto it = std::find(ids.begin(), ids.end(), desc.individual);
    if (it == ids.end()) {
      const std::string near = nearest(desc.individual, ids);
      reader.fail("individual", "no fish \"" + desc.individual + "\" in " + desc.file.filename().string() +
                                    (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
    }
    pick = std::size_t(it - ids.begin());
  } else if (file.fish.size() > 1) {
    file.warnings.push_back("it has " + std::to_string(file.fish.size()) + " fish: this one replays \"" + ids[0] +
                            "\" (give \"individual\", or give the file to a school's \"track\")");
  }
  f.tracked = std::make_shared<const swim::TrackedFish>(std::move(file.fish[pick]));
  for (std::string& w : file.warnings) f.track_warnings.push_back(desc.file.filename().string() + ": " + w);
  f.track = std::move(desc);
}

}  // namespace

std::vector<std::string> replay_warnings(const swim::TrackReport& r, const swim::TrackOptions& options) {
  std::vector<std::string> out;
  char line[256];
  if (r.missing > 0) {
    std::snprintf(line, sizeof line, "%zu of its %zu tracked points are missing, bridged in time", r.missing, r.points);
    out.push_back(line);
  }
  if (r.longest_gap > options.long_gap) {
    std::snprintf(line, sizeof line, "a point is missing for %.3g s from %.3g s: the replay there is a straight line",
                  r.longest_gap, r.longest_gap_at);
    out.push_back(line);
  }
  return out;
}

std::optional<std::string> coverage_warning(std::span<const swim::TrackedFish> tracks, double shot_end) {
  double first = 1e300, last = -1e300;
  for (const swim::TrackedFish& t : tracks)
    first = std::min(first, t.times.front()), last = std::max(last, t.times.back());
  char line[256];
  if (last < shot_end)
    std::snprintf(line, sizeof line,
                  "it ends at %.3g s, before the shot's last frame (%.3g s): from there the fish holds its last pose",
                  last, shot_end);
  else if (first > 0)
    std::snprintf(line, sizeof line,
                  "it begins at %.3g s, after the shot's first frame: until then the fish holds its first pose", first);
  else return std::nullopt;
  return std::string(line);
}

FishDesc read_fish(JsonReader fish, double frame_rate) {
  FishDesc f;
  f.place = fish.place();
  f.rig.swim.frame_rate = frame_rate;
  read_source(fish, f);
  f.length = float(fish.number("length", f.length, 1e-3, 100));
  f.length_given = fish.has("length");
  if (fish.has("scale")) {
    if (f.model.empty()) fish.fail("scale", "\"scale\" is for a model file; a species takes \"length\"");
    if (f.length_given) fish.fail("scale", "give a model either \"scale\" or \"length\", not both");
    f.scale = float(fish.number("scale", f.scale, 1e-6, 1e6));
  }
  f.rings = fish.integer("rings", f.rings, 8, 100000);
  f.ring_vertices = fish.integer("ring_vertices", f.ring_vertices, 8, 100000);
  f.rig.position = fish.vec3("position", f.rig.position);
  f.rig.heading_deg = float(fish.number("heading", f.rig.heading_deg, -360, 360));
  read_axis(fish.object("axis"), f);
  JsonReader gait = fish.object("gait");
  read_gait(gait, f.rig);
  read_changes(gait, f.rig.swim);
  if (f.rig.swim.travel && !(f.rig.swim.speed > 0)) gait.fail("travel", "a fish that travels needs a \"speed\"");
  gait.finish();
  if (fish.has("path")) read_path(fish, f.rig);
  if (fish.has("track")) read_fish_track(fish, f);

  JsonReader fins = fish.object("fins");
  f.fin_source = fins.choice("find", FinSource::model, kFinSources);
  for (JsonReader region : fins.objects("regions")) f.fin_regions.push_back(read_fin_region(region));
  f.highlight_fins = fins.boolean("highlight", f.highlight_fins);
  f.rig.fin_spacing = fins.choice("spacing", swim::FinSpacing::clustered, kFinSpacings);
  fins.finish();
  fish.finish();
  return f;
}

}  // namespace finray::app
