#include "app/scene/school_section.h"

#include <string>

namespace finray::app {
namespace {

constexpr Named<swim::SchoolShape> kSchoolShapes[] = {
    {"box", swim::SchoolShape::box}, {"sphere", swim::SchoolShape::sphere}, {"ring", swim::SchoolShape::ring}};

Vec3d vec3d(JsonReader& r, const char* key, Vec3d fallback) { return to_double(r.vec3(key, to_float(fallback))); }

// A school's fish are placed and moved by the school: their sections may not.
void check_unplaced(JsonReader fish) {
  for (const char* key : {"position", "heading", "path"})
    if (fish.has(key))
      fish.fail(key, std::string("the school places its fish: drop \"") + key + "\" (see \"school.start\")");
  JsonReader gait = fish.object("gait");
  for (const char* key : {"travel", "changes"})
    if (gait.has(key))
      gait.fail(key, std::string("a school's fish swim as the school moves them: drop \"") + key + "\"");
}

void read_behaviour(JsonReader b, swim::SchoolBehaviour& k) {
  k.repulsion = b.number("repulsion", k.repulsion, 0.05, 100);
  k.orientation = b.number("orientation", k.orientation, 0.05, 100);
  k.attraction = b.number("attraction", k.attraction, 0.05, 1000);
  if (k.orientation < k.repulsion) b.fail("orientation", "the orientation zone must reach past the repulsion zone");
  if (k.attraction < k.orientation) b.fail("attraction", "the attraction zone must reach past the orientation zone");
  k.crowded_alignment = b.number("crowded_alignment", k.crowded_alignment, 0, 100);
  k.field_of_view_deg = b.number("field_of_view", k.field_of_view_deg, 10, 360);
  k.turn_rate_deg = b.number("turn_rate", k.turn_rate_deg, 1, 3600);
  k.noise_deg = b.number("noise", k.noise_deg, 0, 180);
  k.max_pitch_deg = b.number("max_pitch", k.max_pitch_deg, 0, 90);
  k.speed = b.number("speed", k.speed, 0.01, 100);
  k.speed_spread = b.number("speed_spread", k.speed_spread, 0, 1);
  k.speed_change = b.number("speed_change", k.speed_change, 0.01, 1000);
  k.flee_distance = b.number("flee_distance", k.flee_distance, 0, 1000);
  k.flee_speed = b.number("flee_speed", k.flee_speed, 0.01, 100);
  k.flee_turn_rate_deg = b.number("flee_turn_rate", k.flee_turn_rate_deg, 1, 36000);
  b.finish();
}

swim::SchoolObstacle read_obstacle(JsonReader o, std::optional<FishDesc>& fish, double frame_rate) {
  swim::SchoolObstacle ob;
  if (o.has("position") == o.has("path")) o.fail("", "an obstacle needs either a \"position\" or a \"path\"");
  if (o.has("position")) ob.path = {vec3d(o, "position", {})};
  for (Vec3f p : o.vec3_list("path")) ob.path.push_back(to_double(p));
  if (o.has("path") && ob.path.size() < 2) o.fail("path", "a path needs at least 2 points");
  ob.closed = o.boolean("closed", ob.closed);
  ob.speed = o.number("speed", ob.speed, 0, 1000);
  if (o.has("path") && !(ob.speed > 0)) o.fail("speed", "an obstacle on a path needs a \"speed\" (metres per second)");
  ob.radius = o.number("radius", ob.radius, 1e-3, 1000);
  ob.predator = o.boolean("predator", ob.predator);
  if (o.has("fish")) {  // drawn as this fish, swimming the obstacle's path
    if (!o.has("path")) o.fail("fish", "a fish drawn for an obstacle needs the obstacle to have a \"path\"");
    check_unplaced(o.object("fish"));
    fish = read_fish(o.object("fish"), frame_rate);
  }
  o.finish();
  return ob;
}

// school.track: every fish of the file, which the school's fish swim in its order.
void read_school_track(JsonReader& school, JsonReader& fish, double frame_rate, SchoolDesc& s) {
  if (school.has("count")) school.fail("count", "a tracked school has as many fish as its track: drop \"count\"");
  for (const char* key : {"start", "behaviour", "mill", "obstacles", "warmup"})
    if (school.has(key)) school.fail(key, std::string("a tracked school swims as its track says: drop \"") + key + "\"");
  TrackDesc desc = read_track_desc(school.object("track"));
  TrackFile file = read_track(desc, fish.number("length", 1, 1e-3, 100), {0, 0, 0}, frame_rate);
  if (file.finray && desc.options.smooth < 0) desc.options.smooth = 0;
  s.count = int(file.fish.size());
  s.tracked = std::move(file.fish);
  for (const swim::TrackedFish& f : s.tracked) {  // each fish's gaps, as a replay reports them
    swim::TrackReport report;
    try {
      swim::resample(f, std::span(f.times).first(1), desc.options, report);
    } catch (const std::invalid_argument& e) {
      school.fail("track", desc.file.filename().string() + ": fish \"" + f.id + "\": " + e.what());
    }
    for (const std::string& w : replay_warnings(report, desc.options))
      file.warnings.push_back("fish \"" + f.id + "\": " + w);
  }
  for (std::string& w : file.warnings) s.track_warnings.push_back(desc.file.filename().string() + ": " + w);
  s.track = std::move(desc);
}

}  // namespace

SchoolDesc read_school(JsonReader school, JsonReader fish, double frame_rate) {
  SchoolDesc s;
  if (school.has("track")) read_school_track(school, fish, frame_rate, s);
  else s.count = school.integer("count", s.count, 1, 1000000);
  for (JsonReader kind : school.objects("kinds")) {
    SchoolKind k;
    k.share = kind.number("share", k.share, 0, 1e9);
    if (!kind.has("fish")) kind.fail("", "a school's kind needs a \"fish\" (a species or a model, as the scene's)");
    check_unplaced(kind.object("fish"));
    k.fish = read_fish(kind.object("fish"), frame_rate);
    kind.finish();
    s.kinds.push_back(std::move(k));
  }
  double shares = 0;
  for (const SchoolKind& k : s.kinds) shares += k.share;
  if (!s.kinds.empty() && !(shares > 0)) school.fail("kinds", "the kinds' shares add up to nothing");
  if (s.kinds.empty()) check_unplaced(fish);
  s.length_spread = school.number("length_spread", s.length_spread, 0, 0.5);
  s.colour_spread = school.number("colour_spread", s.colour_spread, 0, 0.5);
  s.pose_variants = school.integer("pose_variants", s.pose_variants, 0, 256);
  swim::SchoolSpec& spec = s.spec;
  spec.seed = std::uint64_t(school.integer("seed", int(spec.seed), 0));
  spec.warmup = school.number("warmup", spec.warmup, 0, 600);
  JsonReader start = school.object("start");
  spec.start.shape = start.choice("shape", spec.start.shape, kSchoolShapes);
  spec.start.centre = vec3d(start, "centre", spec.start.centre);
  spec.start.size = vec3d(start, "size", spec.start.size);
  if (!(spec.start.size.x > 0) || spec.start.size.y < 0 || spec.start.size.z < 0 ||
      (spec.start.shape == swim::SchoolShape::box && !(spec.start.size.y > 0 && spec.start.size.z > 0)))
    start.fail("size", "the start region needs a positive size");
  spec.start.heading_deg = start.number("heading", spec.start.heading_deg, -360, 360);
  spec.start.heading_spread_deg = start.number("heading_spread", spec.start.heading_spread_deg, 0, 360);
  start.finish();
  read_behaviour(school.object("behaviour"), spec.behaviour);
  if (school.has("mill")) {
    JsonReader mill = school.object("mill");
    swim::Mill m;
    m.centre = vec3d(mill, "centre", m.centre);
    m.radius = mill.number("radius", m.radius, 1e-3, 1e4);
    m.strength = mill.number("strength", m.strength, 0, 100);
    mill.finish();
    spec.mill.push_back(m);
  }
  for (JsonReader o : school.objects("obstacles")) {
    s.obstacle_fish.emplace_back();
    spec.obstacles.push_back(read_obstacle(o, s.obstacle_fish.back(), frame_rate));
  }
  school.finish();
  return s;
}

}  // namespace finray::app
