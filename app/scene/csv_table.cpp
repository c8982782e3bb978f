#include "app/scene/csv_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace finray::app {
namespace {

// The delimiter of the first data line: whichever of comma, semicolon and tab it has most of (a comma on a tie).
char find_delimiter(std::string_view text) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    if (!line.empty() && line[0] != '#' && line.find_first_not_of(" \t\r") != std::string_view::npos) {
      char best = ',';
      std::size_t most = 0;
      for (char c : {',', ';', '\t'}) {
        const std::size_t n = std::size_t(std::count(line.begin(), line.end(), c));
        if (n > most) best = c, most = n;
      }
      return best;
    }
    begin = end + 1;
  }
  return ',';
}

void trim(std::string& s) {
  const std::size_t b = s.find_last_not_of(" \t\r");
  s.erase(b == std::string::npos ? 0 : b + 1);
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a != 0 && a != std::string::npos) s.erase(0, a);
}

}  // namespace

CsvReader::CsvReader(std::string_view text, std::string name)
    : text_(text), name_(std::move(name)), delimiter_(find_delimiter(text)) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;  // a UTF-8 byte order mark
}

bool CsvReader::next(std::vector<CsvCell>& row) {
  const std::string_view& t = text_;
  while (i_ < t.size()) {
    line_ = next_line_;
    if (t[i_] == '#') {  // a comment line
      const std::size_t end = std::min(t.find('\n', i_), t.size());
      comments_.emplace_back(t.substr(i_ + 1, end - i_ - 1));
      trim(comments_.back());
      i_ = end + 1, ++next_line_;
      continue;
    }
    std::size_t cells = 0;
    int column = 1;
    bool more = true;
    while (more) {
      if (row.size() <= cells) row.emplace_back();
      CsvCell& cell = row[cells++];
      cell.text.clear(), cell.line = next_line_, cell.column = column;
      bool quoted = false;
      if (i_ < t.size() && t[i_] == '"') {
        quoted = true, ++i_, ++column;
        while (i_ < t.size() && !(t[i_] == '"' && (i_ + 1 >= t.size() || t[i_ + 1] != '"'))) {
          if (t[i_] == '"') ++i_, ++column;  // a doubled quote stands for one
          if (t[i_] == '\n') ++next_line_, column = 0;
          cell.text += t[i_++], ++column;
        }
        if (i_ >= t.size()) fail(cell, "a quoted cell is never closed");
        ++i_, ++column;
      }
      const std::size_t from = i_;
      while (i_ < t.size() && t[i_] != delimiter_ && t[i_] != '\n') ++i_;
      cell.text.append(t.substr(from, i_ - from));
      column += int(i_ - from);
      if (!quoted) trim(cell.text);
      more = i_ < t.size() && t[i_] == delimiter_;
      if (more) ++i_, ++column;
    }
    ++i_, ++next_line_;
    row.resize(cells);
    if (!(cells == 1 && row[0].text.empty())) return true;  // a blank line is skipped
  }
  return false;
}

std::size_t CsvReader::lines_left() const {
  return i_ >= text_.size() ? 0 : std::size_t(std::count(text_.begin() + std::ptrdiff_t(i_), text_.end(), '\n')) + 1;
}

double CsvReader::number(const CsvCell& cell, std::string_view column) const {
  const std::string& s = cell.text;
  if (s.empty() || s == "nan" || s == "NaN" || s == "NAN") return std::nan("");
  double x = 0;
  const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size())
    fail(cell, "\"" + s + "\" in column \"" + std::string(column) + "\" is not a number");
  if (!std::isfinite(x)) fail(cell, "\"" + s + "\" in column \"" + std::string(column) + "\" is not finite");
  return x;
}

void CsvReader::fail(const CsvCell& cell, const std::string& what) const { fail_at(cell.line, cell.column, what); }

void CsvReader::fail_at(int line, int column, const std::string& what) const {
  std::ostringstream out;
  out << name_;
  if (line > 0) out << ':' << line << ':' << column;
  out << ": error: " << what;
  throw SceneError(out.str());
}

}  // namespace finray::app
