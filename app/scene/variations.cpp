#include "app/scene/variations.h"

#include <cmath>
#include <numbers>

#include "app/scene/fish_section.h"
#include "app/scene/scene_sections.h"
#include "fish/species_list.h"

namespace finray::app {
namespace {

template <class T, std::size_t N>
std::vector<std::string> names_of(const T (&table)[N], std::initializer_list<const char*> more = {}) {
  std::vector<std::string> out(more.begin(), more.end());
  for (const T& t : table) {
    if constexpr (std::is_same_v<T, const char*>) out.push_back(t);
    else out.push_back(t.name);
  }
  return out;
}

// A shot's draws: a SplitMix64 stream from the seed and the shot's number,
// the same on every machine and in every process.
class Draw {
 public:
  Draw(std::uint64_t seed, int shot) : state_(seed ^ (0x9E3779B97F4A7C15ull * std::uint64_t(shot + 1))) {}
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double in(const Range& r) { return r.first + (r.second - r.first) * uniform(); }
  std::size_t index(std::size_t n) { return std::min(n - 1, std::size_t(uniform() * double(n))); }
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

nlohmann::json direction(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * std::numbers::pi / 180, a = azimuth_deg * std::numbers::pi / 180;
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

}  // namespace

Variations read_variations(JsonReader r, const JsonDocument& doc, bool school, double frame_rate) {
  Variations v;
  v.count = r.integer("count", v.count, 1, 10000000);
  v.seed = std::uint64_t(r.integer("seed", 0, 0));
  v.fish = r.element_pointers("fish");
  const std::vector<std::string> species = names_of(fish::kSpeciesNames);
  for (std::size_t i = 0; i < v.fish.size(); ++i) {  // a species' name, or a fish section read as one
    const nlohmann::json& f = doc.root.at(nlohmann::json::json_pointer(v.fish[i]));
    if (f.is_object()) read_fish(JsonReader(doc, v.fish[i]), frame_rate);
    if (f.is_string() && !fish::is_species(f.get<std::string>())) {
      const std::string best = nearest(f.get<std::string>(), species);
      r.fail_element("fish", i,
                     "no species \"" + f.get<std::string>() + "\"" +
                         (best.empty() ? "" : " (did you mean \"" + best + "\"?)") +
                         ": give a species' name or a fish section (\"photo\", \"model\", ...)");
    }
  }
  auto range = [&](const char* key, double lo, double hi) -> std::optional<Range> { return r.range(key, lo, hi); };
  v.length = range("length", 1e-3, 100);
  v.gait = r.choices("gait", names_of(kSwimModes));
  v.speed = range("speed", 0, 100);
  v.school_size = range("school_size", 1, 100000);
  v.colour_spread = range("colour_spread", 0, 0.5);
  v.water = r.choices("water", names_of(kWaterTypes, {"none"}));
  v.turbidity = range("turbidity", 0, 100);
  v.sun_elevation = range("sun_elevation", -90, 90);
  v.sun_azimuth = range("sun_azimuth", -360, 360);
  v.camera_distance = range("camera_distance", 1e-3, 1e5);
  v.camera_elevation = range("camera_elevation", -89, 89);
  v.camera_azimuth = range("camera_azimuth", -360, 360);
  v.floor = r.choices("floor", names_of(kFloorKinds, {"none"}));
  if (!school)
    for (const char* key : {"school_size", "colour_spread"})
      if (r.has(key)) r.fail(key, std::string("\"") + key + "\" varies a school: the scene has none");
  r.finish();
  return v;
}

JsonDocument shot_document(const JsonDocument& doc, const Variations& v, int shot, nlohmann::json& drawn) {
  JsonDocument out = doc;
  out.root.erase("variations");
  nlohmann::json& root = out.root;
  Draw d(v.seed, shot);
  drawn = {{"shot", shot}};
  root["seed"] = root.value("seed", 0) + shot;
  if (root.contains("school")) root["school"]["seed"] = d.next() >> 33;
  nlohmann::json& fish = root["fish"];
  if (!v.fish.empty()) {  // a fish of the list in place of the scene's: its body, the scene's gait
    const std::string& from = v.fish[d.index(v.fish.size())];
    const nlohmann::json& chosen = doc.root.at(nlohmann::json::json_pointer(from));
    for (const char* key : {"species", "model", "photo", "length"}) fish.erase(key);
    if (chosen.is_string()) {
      fish["species"] = chosen;
    } else {
      merge(fish, chosen);
      for (const auto& [p, loc] : doc.locations)  // its values keep their places in the file
        if (p.rfind(from + "/", 0) == 0) out.locations["/fish" + p.substr(from.size())] = loc;
    }
    drawn["fish"] = chosen;
  }
  if (v.length) {
    const double length = d.in(*v.length);
    (fish.contains("photo") ? fish["photo"] : fish)["length"] = length;
    drawn["length"] = length;
  }
  if (!v.gait.empty()) drawn["gait"] = fish["gait"]["mode"] = v.gait[d.index(v.gait.size())];
  if (v.speed) {
    const double speed = d.in(*v.speed);
    if (root.contains("school")) root["school"]["behaviour"]["speed"] = std::max(0.01, speed);
    else fish["gait"]["speed"] = speed;
    drawn["speed"] = speed;
  }
  if (v.school_size)
    drawn["school_size"] = root["school"]["count"] =
        int(std::floor(d.in({v.school_size->first, v.school_size->second + 0.999})));
  if (v.colour_spread) drawn["colour_spread"] = root["school"]["colour_spread"] = d.in(*v.colour_spread);
  if (!v.water.empty()) {
    const std::string w = v.water[d.index(v.water.size())];
    drawn["water"] = w;
    if (w == "none") root.erase("water");
    else root["water"]["preset"] = w;
  }
  if (v.turbidity && root.contains("water")) {
    const double t = d.in(*v.turbidity);
    const render::Medium m = *water_preset(root["water"].value("preset", kDefaultWater));
    root["water"]["scattering"] = {m.scattering.x * t, m.scattering.y * t, m.scattering.z * t};
    root["water"]["absorption"] = {m.absorption.x * t, m.absorption.y * t, m.absorption.z * t};
    drawn["turbidity"] = t;
  }
  if (v.sun_elevation || v.sun_azimuth) {
    const double e = v.sun_elevation ? d.in(*v.sun_elevation) : 60, a = v.sun_azimuth ? d.in(*v.sun_azimuth) : 0;
    root["sun"]["direction"] = direction(e, a);
    drawn["sun"] = {{"elevation", e}, {"azimuth", a}};
  }
  if (v.camera_distance || v.camera_elevation || v.camera_azimuth) {
    nlohmann::json& camera = root["camera"];
    const nlohmann::json at = camera.value("look_at", nlohmann::json{0, 0, 0});
    const double r = v.camera_distance ? d.in(*v.camera_distance) : 3;
    const double e = v.camera_elevation ? d.in(*v.camera_elevation) : 0,
                 a = v.camera_azimuth ? d.in(*v.camera_azimuth) : 0;
    const nlohmann::json dir = direction(e, a);
    camera["position"] = {at[0].get<double>() + r * dir[0].get<double>(),
                          at[1].get<double>() + r * dir[1].get<double>(),
                          at[2].get<double>() + r * dir[2].get<double>()};
    if (root.contains("school")) camera["on_school"] = true;  // about the school, wherever it has swum to
    drawn["camera"] = {{"distance", r}, {"elevation", e}, {"azimuth", a}};
  }
  if (!v.floor.empty()) {
    const std::string f = v.floor[d.index(v.floor.size())];
    drawn["floor"] = f;
    if (f == "none") root.erase("floor");
    else root["floor"]["kind"] = f;
  }
  return out;
}

}  // namespace finray::app
