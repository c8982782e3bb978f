// Reading a JSON scene file so that every error names its place:
//   scenes/shot.json:12:7: error: unknown key "ampltude" (did you mean "amplitude"?)
//
// nlohmann-json parses and validates (comments allowed); a second pass over
// the text records where each value starts, keyed by JSON pointer, because
// nlohmann does not keep positions. A document may extend another
// ("extends": "base.json", relative to the file that says it): the base is
// loaded first and the extending file's values replace its values key by key,
// objects merging recursively; every value keeps the file it came from.
// JsonReader then reads an object key by key, checks types and ranges, and
// reports every key it was never asked for.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vecmath.h"

namespace finray::app {

// A scene or usage error the user can fix; what() is the full message.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command's option, or a combination of its options, refused once the
// command line has parsed: said as the parser's own refusals are
// ("finray render: ...", then a line pointing at --help), status 2.
class OptionError : public SceneError {
 public:
  OptionError(std::string command, const std::string& what) : SceneError(what), command_(std::move(command)) {}
  const std::string& command() const { return command_; }

 private:
  std::string command_;  // "render"
};

struct SourceLocation {
  int file = 0;    // index into JsonDocument::files
  int line = 0;    // 1-based; 0 = unknown
  int column = 0;  // 1-based
};

// A place in a scene file, kept for an error found later than the reading
// (a rig that cannot be made of what the section asks): its message reads
// "PATH:LINE:COL: error: what" as the reader's own do.
struct ScenePlace {
  std::filesystem::path file;  // empty: no place known
  SourceLocation at;
  std::string error(const std::string& what) const;
};

struct JsonDocument {
  std::filesystem::path path;                       // the file as given, for messages
  std::vector<std::filesystem::path> files;         // files[0] = path, then the files it extends
  nlohmann::json root;                              // merged, without "extends"
  std::map<std::string, SourceLocation> locations;  // JSON pointer -> where its value (or key) starts
};

// Throws SceneError "PATH:LINE:COL: error: ..." for a missing file or bad JSON.
JsonDocument load_json(const std::filesystem::path& path);
// The same from text in memory (`path` is only used in messages).
JsonDocument parse_json(const std::string& text, const std::filesystem::path& path);

// Merges `over` into `base`: objects key by key, recursively; anything else replaces.
void merge(nlohmann::json& base, const nlohmann::json& over);

// The document with the object at `pointer` merged over its root (as a file
// extending it would be), and the root's key `drop` removed; values keep
// their places in the file, so errors in the merged values point into the
// object at `pointer`. For a figure's panel: its changes over the figure.
JsonDocument overlay(const JsonDocument& doc, const std::string& pointer, const std::string& drop);

// Edit distance (a swap of neighbouring letters counts as one edit), for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest `word` within a small edit distance, or "" (for "did you mean").
std::string nearest(const std::string& word, std::span<const std::string> candidates);

// An enum's spelling in scene files: each value with its name. One table per
// enum serves reading (JsonReader::choice) and writing (name_in).
template <class E>
struct Named {
  const char* name;
  E value;
};
template <class E, std::size_t N>
const char* name_in(const Named<E> (&names)[N], E value) {
  for (const Named<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

class JsonReader {
 public:
  // Reads the object at `pointer` ("" = the root); it must be an object.
  JsonReader(const JsonDocument& doc, std::string pointer = "");

  bool has(const std::string& key) const;
  // Optional values: the default when the key is absent; a SceneError when it
  // is present with the wrong type or outside [lo, hi].
  double number(const std::string& key, double fallback, double lo = -1e300, double hi = 1e300);
  int integer(const std::string& key, int fallback, int lo = -2147483647, int hi = 2147483647);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  // A file path, resolved against the folder of the file that gave it (or of
  // the scene file, for the fallback).
  std::filesystem::path path(const std::string& key, const std::filesystem::path& fallback);
  // A string that must be one of `choices` (else an error listing them, with
  // the nearest as a "did you mean").
  std::string choice(const std::string& key, const std::string& fallback, std::span<const char* const> choices);
  std::string choice(const std::string& key, const std::string& fallback, std::initializer_list<const char*> choices) {
    return choice(key, fallback, std::span<const char* const>(choices.begin(), choices.size()));
  }
  // An enum by its name in `names`.
  template <class E, std::size_t N>
  E choice(const std::string& key, E fallback, const Named<E> (&names)[N]) {
    std::array<const char*, N> spelled;
    for (std::size_t i = 0; i < N; ++i) spelled[i] = names[i].name;
    const std::string s = choice(key, name_in(names, fallback), spelled);
    for (const Named<E>& n : names)
      if (s == n.name) return n.value;
    return fallback;
  }
  Vec3f vec3(const std::string& key, Vec3f fallback);
  std::array<double, 3> array3(const std::string& key, std::array<double, 3> fallback);
  // A nested object; absent keys read as an empty object.
  JsonReader object(const std::string& key);
  // Arrays (absent: empty): of objects, of 3-vectors, of vertex indices.
  std::vector<JsonReader> objects(const std::string& key);
  std::vector<Vec3f> vec3_list(const std::string& key);
  std::vector<std::uint32_t> index_list(const std::string& key);
  std::vector<std::string> strings(const std::string& key);
  // Strings each of which must be one of `allowed` (else an error at it,
  // with "did you mean").
  std::vector<std::string> choices(const std::string& key, std::span<const std::string> allowed);
  // [low, high], both in [lo, hi] and low first (absent: nullopt).
  std::optional<std::pair<double, double>> range(const std::string& key, double lo, double hi);
  // The JSON pointers of an array's elements (absent: none), each a string
  // or an object.
  std::vector<std::string> element_pointers(const std::string& key);
  // "PATH:LINE:COL: error: what", at element `index` of the array at `key`.
  [[noreturn]] void fail_element(const std::string& key, std::size_t index, const std::string& what) const;

  // Which file gave the key: 0 for the scene itself, higher for the files it
  // extends (farther down the chain), -1 when absent.
  int file_of(const std::string& key) const;

  // Throws for the first key never read, suggesting the nearest known key.
  void finish() const;

  // "PATH:LINE:COL: error: what", at `key` (or at this object when empty).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // Where `key` (or this object, when empty) is, for an error found later.
  ScenePlace place(const std::string& key = "") const;

 private:
  const nlohmann::json* value(const std::string& key);
  const nlohmann::json* array(const std::string& key);  // nullptr when absent; fails if not an array
  template <class T, class Valid, class Get>
  std::vector<T> elements(const std::string& key, const char* what, Valid valid, Get get);
  [[noreturn]] void fail_at(const std::string& pointer, const std::string& what) const;
  std::string child(const std::string& key) const;

  const JsonDocument* doc_;
  std::string pointer_;
  const nlohmann::json* node_;
  std::shared_ptr<const nlohmann::json> empty_;  // stands in for an absent object
  std::set<std::string> known_;                  // every key asked for
};

}  // namespace finray::app
