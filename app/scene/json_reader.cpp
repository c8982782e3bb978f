#include "app/scene/json_reader.h"

#include "core/json_nesting.h"

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

namespace finray::app {
namespace {

std::string format_error(const std::filesystem::path& path, SourceLocation at, const std::string& what) {
  std::ostringstream out;  // (not string concatenation: GCC 12 bug 105651 warns falsely on it)
  out << path.string();
  if (at.line > 0) out << ':' << at.line << ':' << at.column;
  out << ": error: " << what;
  return out.str();
}

// RFC 6901 escaping of one pointer segment.
std::string escape_pointer(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

// Walks text that nlohmann has already accepted, recording where every value
// and every object key starts. Handles comments the way nlohmann does.
class LocationScanner {
 public:
  LocationScanner(const std::string& text, int file, std::map<std::string, SourceLocation>& out)
      : s_(text), file_(file), out_(out) {}
  void run() {
    skip();
    value("");
  }

 private:
  SourceLocation here() const { return {file_, line_, col_}; }
  void advance() {
    if (s_[i_] == '\n') ++line_, col_ = 1;
    else if ((static_cast<unsigned char>(s_[i_]) & 0xC0) != 0x80) ++col_;  // count UTF-8 code points
    ++i_;
  }
  void skip() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n' && s_[i_] != '\r') advance();  // as nlohmann ends it
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        advance(), advance();
        while (i_ + 1 < s_.size() && !(s_[i_] == '*' && s_[i_ + 1] == '/')) advance();
        if (i_ + 1 < s_.size()) advance(), advance();
      } else {
        break;
      }
    }
  }
  std::string string_token() {
    advance();  // opening quote
    std::string raw;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') raw += s_[i_], advance();
      raw += s_[i_];
      advance();
    }
    advance();  // closing quote
    // Decode escapes through nlohmann so keys compare equal to the parsed ones.
    return nlohmann::json::parse("\"" + raw + "\"").get<std::string>();
  }
  void value(const std::string& pointer) {
    out_.emplace(pointer, here());
    const char c = s_[i_];
    if (c == '{') {
      advance(), skip();
      while (s_[i_] != '}') {
        const SourceLocation key_at = here();
        const std::string key = string_token();
        const std::string child = pointer + "/" + escape_pointer(key);
        skip(), advance(), skip();  // ':'
        value(child);
        out_[child] = key_at;  // errors about a member point at its key
        skip();
        if (s_[i_] == ',') advance(), skip();
      }
      advance();
    } else if (c == '[') {
      advance(), skip();
      for (int k = 0; s_[i_] != ']'; ++k) {
        value(pointer + "/" + std::to_string(k));
        skip();
        if (s_[i_] == ',') advance(), skip();
      }
      advance();
    } else if (c == '"') {
      string_token();
    } else {
      while (i_ < s_.size() && std::string_view(",]} \t\r\n/").find(s_[i_]) == std::string_view::npos) advance();
    }
  }

  const std::string& s_;
  int file_;
  std::map<std::string, SourceLocation>& out_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

SourceLocation location_of_byte(const std::string& text, std::size_t byte) {
  SourceLocation at{0, 1, 1};
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++at.line, at.column = 1;
    else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++at.column;
  }
  return at;
}

const char* type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "true/false";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

}  // namespace

namespace {

constexpr int kMaxExtendsDepth = 16;

std::string read_file(const std::filesystem::path& path, const std::filesystem::path& named_by,
                      SourceLocation named_at) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SceneError(format_error(named_by, named_at, path.string() + " is not a regular file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(format_error(named_by, named_at, "cannot open " + path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// What a JSON syntax error most likely means, in the words of a person: a
// value where a comma or the end belongs is a missing comma after the value
// before it; a '}' or ']' where a member or an element belongs follows a
// comma too many. Empty when neither.
std::string syntax_hint(const std::string& text, std::size_t at, const std::string& what) {
  if (at >= text.size()) return "";  // the text ended: nothing to point at
  // The last character before the offending token's start, past blanks.
  auto before = [&](std::size_t i) {
    while (i > 0 && std::isspace(static_cast<unsigned char>(text[i - 1]))) --i;
    return i > 0 ? i - 1 : std::string::npos;
  };
  if (what.find("; expected '}'") != std::string::npos || what.find("; expected ']'") != std::string::npos) {
    std::size_t start = at;  // back to the token's start: a string's opening quote, or the blank before a word
    if (text[at] == '"')
      while (start > 0 && text[start - 1] != '"') --start;
    if (text[at] == '"' && start > 0) --start;
    else
      while (start > 0 && !std::isspace(static_cast<unsigned char>(text[start - 1])) && text[start - 1] != ',') --start;
    if (const std::size_t prev = before(start); prev != std::string::npos)
      return ": missing a comma after line " + std::to_string(location_of_byte(text, prev).line) + "?";
  }
  if ((text[at] == '}' || text[at] == ']') &&
      what.find("unexpected '" + std::string(1, text[at]) + "'") != std::string::npos)
    if (const std::size_t prev = before(at); prev != std::string::npos && text[prev] == ',')
      return ": a comma after the last " + std::string(text[at] == '}' ? "member" : "element") + " (line " +
             std::to_string(location_of_byte(text, prev).line) + "), which JSON does not take?";
  return "";
}

// A scene is a few levels deep; anything past this is not one.
constexpr int kMaxNesting = 256;

// Parses one file (no extends) into doc.files[file].
void parse_one(const std::string& text, JsonDocument& doc, int file) {
  const std::filesystem::path& path = doc.files[std::size_t(file)];
  // nlohmann stops reading at a NUL byte as if the text ended there; a scene is text.
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    throw SceneError(format_error(path, location_of_byte(text, nul), "a NUL byte: this is not a text file"));
  if (const std::size_t deep = json_nesting_exceeded_at(text, kMaxNesting); deep != std::string::npos)
    throw SceneError(format_error(path, location_of_byte(text, deep),
                                  "arrays and objects nested more than " + std::to_string(kMaxNesting) +
                                      " levels deep: this is not a scene file"));
  try {
    doc.root = nlohmann::json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's byte is one past the offending character.
    std::string what = e.what();
    if (const auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    throw SceneError(format_error(path, location_of_byte(text, at), what + syntax_hint(text, at, what)));
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double: nlohmann names the literal but not its place.
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    SourceLocation at{};
    const auto q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0)
      if (const auto byte = text.find(what.substr(q0 + 1, q1 - q0 - 1)); byte != std::string::npos)
        at = location_of_byte(text, byte);
    throw SceneError(format_error(path, at, what));
  }
  LocationScanner(text, file, doc.locations).run();
}

JsonDocument parse_chain(const std::string& text, const std::filesystem::path& path, int depth) {
  JsonDocument doc;
  doc.path = path;
  doc.files = {path};
  parse_one(text, doc, 0);
  if (!doc.root.is_object() || !doc.root.contains("extends")) return doc;
  const SourceLocation at = doc.locations["/extends"];
  const nlohmann::json& ext = doc.root["extends"];
  if (!ext.is_string()) throw SceneError(format_error(path, at, "\"extends\" must be a file name (a string)"));
  if (depth >= kMaxExtendsDepth)
    throw SceneError(format_error(
        path, at, "\"extends\" nests deeper than " + std::to_string(kMaxExtendsDepth) + " files (a cycle?)"));
  const std::filesystem::path base_path = path.parent_path() / ext.get<std::string>();
  JsonDocument base = parse_chain(read_file(base_path, path, at), base_path, depth + 1);
  if (!base.root.is_object())
    throw SceneError(format_error(base_path, {0, 1, 1}, "a scene that is extended must be a JSON object"));
  // The merged document: this file first, then the files of the base's chain.
  JsonDocument merged;
  merged.path = path;
  merged.files = {path};
  merged.files.insert(merged.files.end(), base.files.begin(), base.files.end());
  for (auto [pointer, loc] : base.locations) {
    loc.file += 1;
    merged.locations[pointer] = loc;
  }
  for (const auto& [pointer, loc] : doc.locations) merged.locations[pointer] = loc;
  merged.root = std::move(base.root);
  doc.root.erase("extends");
  merge(merged.root, doc.root);
  return merged;
}

}  // namespace

JsonDocument parse_json(const std::string& text, const std::filesystem::path& path) {
  return parse_chain(text, path, 0);
}

void merge(nlohmann::json& base, const nlohmann::json& over) {
  if (!base.is_object() || !over.is_object()) {
    base = over;
    return;
  }
  for (const auto& [key, value] : over.items()) {
    auto it = base.find(key);
    if (it == base.end()) base[key] = value;
    else merge(*it, value);
  }
}

JsonDocument overlay(const JsonDocument& doc, const std::string& pointer, const std::string& drop) {
  JsonDocument out;
  out.path = doc.path;
  out.files = doc.files;
  out.root = doc.root;
  out.root.erase(drop);
  // Appended, not "/" + ...: GCC 12 warns falsely (-Wrestrict) on the operator+ of a literal and a temporary.
  std::string dropped = "/";
  dropped += escape_pointer(drop);
  auto under = [](const std::string& p, const std::string& prefix) {
    return p.size() > prefix.size() && p.compare(0, prefix.size(), prefix) == 0 && p[prefix.size()] == '/';
  };
  for (const auto& [p, loc] : doc.locations)
    if (p != dropped && !under(p, dropped)) out.locations[p] = loc;
  for (const auto& [p, loc] : doc.locations)
    if (under(p, pointer)) out.locations[p.substr(pointer.size())] = loc;
  merge(out.root, doc.root.at(nlohmann::json::json_pointer(pointer)));
  return out;
}

JsonDocument load_json(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw SceneError(format_error(path, {}, "not a regular file"));
  std::ifstream in(path, std::ios::binary);
  if (!in && !std::filesystem::exists(path, ec)) {
    // A name mistyped: the nearest scene file beside where it was looked for.
    std::vector<std::string> beside;
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    for (const auto& e : std::filesystem::directory_iterator(folder, ec))
      if (e.path().extension() == ".json") beside.push_back(e.path().filename().string());
    const std::string best = nearest(path.filename().string(), beside);
    throw SceneError(format_error(
        path, {},
        "no such file" + (best.empty() ? std::string() : " (did you mean " + (folder / best).string() + "?)")));
  }
  if (!in) throw SceneError(format_error(path, {}, "cannot open the file"));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_json(text.str(), path);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps
  // of neighbouring letters, one edit each (the typo "widht" is one from "width").
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

JsonReader::JsonReader(const JsonDocument& doc, std::string pointer) : doc_(&doc), pointer_(std::move(pointer)) {
  node_ = &doc.root.at(nlohmann::json::json_pointer(pointer_));
  if (!node_->is_object()) fail("", std::string("expected an object, found ") + type_name(*node_));
}

std::string JsonReader::child(const std::string& key) const { return pointer_ + "/" + escape_pointer(key); }

void JsonReader::fail(const std::string& key, const std::string& what) const {
  fail_at(key.empty() ? pointer_ : child(key), what);
}

void JsonReader::fail_at(const std::string& ptr, const std::string& what) const {
  const auto it = doc_->locations.find(ptr);
  if (it == doc_->locations.end()) throw SceneError(format_error(doc_->path, {}, what));
  throw SceneError(format_error(doc_->files[std::size_t(it->second.file)], it->second, what));
}

ScenePlace JsonReader::place(const std::string& key) const {
  const auto it = doc_->locations.find(key.empty() ? pointer_ : child(key));
  if (it == doc_->locations.end()) return {doc_->path, {}};
  return {doc_->files[std::size_t(it->second.file)], it->second};
}

std::string ScenePlace::error(const std::string& what) const {
  return file.empty() ? what : format_error(file, at, what);
}

bool JsonReader::has(const std::string& key) const { return node_->contains(key); }

int JsonReader::file_of(const std::string& key) const {
  if (!has(key)) return -1;
  const auto it = doc_->locations.find(child(key));
  return it == doc_->locations.end() ? 0 : it->second.file;
}

const nlohmann::json* JsonReader::value(const std::string& key) {
  known_.insert(key);
  const auto it = node_->find(key);
  return it == node_->end() ? nullptr : &*it;
}

double JsonReader::number(const std::string& key, double fallback, double lo, double hi) {
  const nlohmann::json* v = value(key);
  if (!v) return fallback;
  if (!v->is_number()) fail(key, "\"" + key + "\" must be a number, not " + type_name(*v));
  const double d = v->get<double>();
  if (!(d >= lo && d <= hi)) {
    std::ostringstream range;
    range << "\"" << key << "\" = " << d << " is out of range [" << lo << ", " << hi << "]";
    fail(key, range.str());
  }
  return d;
}

int JsonReader::integer(const std::string& key, int fallback, int lo, int hi) {
  const nlohmann::json* v = value(key);
  if (!v) return fallback;
  if (!v->is_number_integer()) fail(key, "\"" + key + "\" must be a whole number, not " + v->dump());
  const auto i = v->get<long long>();
  if (i < lo || i > hi)
    fail(key, "\"" + key + "\" = " + std::to_string(i) + " is out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  return int(i);
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  const nlohmann::json* v = value(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "\"" + key + "\" must be true or false, not " + type_name(*v));
  return v->get<bool>();
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
  const nlohmann::json* v = value(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, "\"" + key + "\" must be a string, not " + type_name(*v));
  return v->get<std::string>();
}

std::filesystem::path JsonReader::path(const std::string& key, const std::filesystem::path& fallback) {
  const bool given = has(key);
  const std::filesystem::path p = string(key, fallback.string());
  if (p.is_absolute()) return p;
  std::filesystem::path from = doc_->path;
  if (given)
    if (const auto it = doc_->locations.find(child(key)); it != doc_->locations.end())
      from = doc_->files[std::size_t(it->second.file)];
  return (from.parent_path() / p).lexically_normal();  // "out/water", not "scenes/../out/water"
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               std::span<const char* const> choices) {
  const std::string s = string(key, fallback);
  std::string list;
  std::vector<std::string> names;
  for (const char* c : choices) {
    if (s == c) return s;
    list += std::string(list.empty() ? "" : ", ") + "\"" + c + "\"";
    names.emplace_back(c);
  }
  const std::string best = nearest(s, names);
  fail(key, "\"" + key + "\" must be one of " + list + ", not \"" + s + "\"" +
                (best.empty() ? "" : " (did you mean \"" + best + "\"?)"));
}

std::array<double, 3> JsonReader::array3(const std::string& key, std::array<double, 3> fallback) {
  const nlohmann::json* v = value(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != 3 || !std::all_of(v->begin(), v->end(), [](auto& e) { return e.is_number(); }))
    fail(key, "\"" + key + "\" must be an array of 3 numbers, not " + v->dump());
  return {(*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>()};
}

Vec3f JsonReader::vec3(const std::string& key, Vec3f fallback) {
  const auto a = array3(key, {fallback.x, fallback.y, fallback.z});
  return {float(a[0]), float(a[1]), float(a[2])};
}

JsonReader JsonReader::object(const std::string& key) {
  const nlohmann::json* v = value(key);
  if (!v) {
    // An absent section reads as {}: every value takes its default.
    JsonReader r = *this;
    r.pointer_ = child(key);
    r.empty_ = std::make_shared<const nlohmann::json>(nlohmann::json::object());
    r.node_ = r.empty_.get();
    r.known_.clear();
    return r;
  }
  if (!v->is_object()) fail(key, "\"" + key + "\" must be an object, not " + type_name(*v));
  return JsonReader(*doc_, child(key));
}

const nlohmann::json* JsonReader::array(const std::string& key) {
  const nlohmann::json* v = value(key);
  if (v && !v->is_array()) fail(key, "\"" + key + "\" must be an array, not " + type_name(*v));
  return v;
}

std::vector<JsonReader> JsonReader::objects(const std::string& key) {
  std::vector<JsonReader> out;
  if (const nlohmann::json* v = array(key))
    for (std::size_t i = 0; i < v->size(); ++i) out.emplace_back(*doc_, child(key) + "/" + std::to_string(i));
  return out;
}

// The elements of the array `key`, each taken by `get` once `valid` has
// accepted it; one it refuses is an error at that element, saying that the
// array must hold `what`.
template <class T, class Valid, class Get>
std::vector<T> JsonReader::elements(const std::string& key, const char* what, Valid valid, Get get) {
  std::vector<T> out;
  if (const nlohmann::json* v = array(key))
    for (std::size_t i = 0; i < v->size(); ++i) {
      const nlohmann::json& e = (*v)[i];
      if (!valid(e))
        fail_at(child(key) + "/" + std::to_string(i), "\"" + key + "\" must hold " + what + ", not " + e.dump());
      out.push_back(get(e));
    }
  return out;
}

std::vector<Vec3f> JsonReader::vec3_list(const std::string& key) {
  return elements<Vec3f>(
      key, "arrays of 3 numbers",
      [](const nlohmann::json& e) {
        return e.is_array() && e.size() == 3 && std::all_of(e.begin(), e.end(), [](auto& x) { return x.is_number(); });
      },
      [](const nlohmann::json& e) {
        return Vec3f{e[0].get<float>(), e[1].get<float>(), e[2].get<float>()};
      });
}

std::vector<std::uint32_t> JsonReader::index_list(const std::string& key) {
  return elements<std::uint32_t>(
      key, "vertex indices",
      [](const nlohmann::json& e) { return e.is_number_unsigned() && e.get<unsigned long long>() <= 0xFFFFFFFEull; },
      [](const nlohmann::json& e) { return e.get<std::uint32_t>(); });
}

std::vector<std::string> JsonReader::strings(const std::string& key) {
  return elements<std::string>(
      key, "strings", [](const nlohmann::json& e) { return e.is_string(); },
      [](const nlohmann::json& e) { return e.get<std::string>(); });
}

std::vector<std::string> JsonReader::choices(const std::string& key, std::span<const std::string> allowed) {
  std::vector<std::string> out = strings(key);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (std::find(allowed.begin(), allowed.end(), out[i]) == allowed.end()) {
      const std::string best = nearest(out[i], allowed);
      std::string all;
      for (const std::string& a : allowed) all += (all.empty() ? "" : ", ") + a;
      fail_at(child(key) + "/" + std::to_string(i),
              "\"" + out[i] + "\" is not one of " + all + (best.empty() ? "" : " (did you mean \"" + best + "\"?)"));
    }
  return out;
}

std::optional<std::pair<double, double>> JsonReader::range(const std::string& key, double lo, double hi) {
  const nlohmann::json* v = value(key);
  if (!v) return std::nullopt;
  if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
    fail(key, "\"" + key + "\" must be a range [low, high] of 2 numbers, not " + v->dump());
  const double a = (*v)[0].get<double>(), b = (*v)[1].get<double>();
  if (a > b)
    fail(key, "\"" + key + "\" runs the wrong way round: give [" + (*v)[1].dump() + ", " + (*v)[0].dump() + "]");
  if (a < lo || b > hi) {
    char within[64];
    std::snprintf(within, sizeof within, "%g to %g", lo, hi);
    fail(key, "\"" + key + "\" must lie within " + within);
  }
  return std::pair{a, b};
}

std::vector<std::string> JsonReader::element_pointers(const std::string& key) {
  std::vector<std::string> out;
  if (const nlohmann::json* v = array(key))
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_string() && !(*v)[i].is_object())
        fail_element(key, i, "\"" + key + "\" must hold names or objects, not " + (*v)[i].dump());
      out.push_back(child(key) + "/" + std::to_string(i));
    }
  return out;
}

void JsonReader::fail_element(const std::string& key, std::size_t index, const std::string& what) const {
  fail_at(child(key) + "/" + std::to_string(index), what);
}

std::string nearest(const std::string& word, std::span<const std::string> candidates) {
  // Only close spellings: at most 2 edits, and fewer than half the letters
  // (so "jpeg" suggests nothing rather than "png").
  std::string best;
  std::size_t best_d = 3;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d && 2 * d < std::max(word.size(), c.size())) best_d = d, best = c;
  }
  return best;
}

void JsonReader::finish() const {
  for (const auto& [key, unused] : node_->items()) {
    if (known_.count(key)) continue;
    const std::vector<std::string> known(known_.begin(), known_.end());
    const std::string best = nearest(key, known);
    fail(key, "unknown key \"" + key + "\"" + (best.empty() ? "" : " (did you mean \"" + best + "\"?)"));
  }
}

}  // namespace finray::app
