// A CSV file as cells that remember where they were: for readers whose every
// refusal names the file, line and column (the tracking files of
// app/scene/track_file.h). Quoted cells (RFC 4180), a comma, semicolon or tab
// delimiter found from the first row, lines starting with '#' kept apart as
// comments, blank lines skipped.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "app/scene/json_reader.h"

namespace finray::app {

struct CsvCell {
  std::string text;
  int line = 0, column = 0;  // 1-based, where the cell starts
};

// Read row by row (a tracking file can hold millions of rows): the cells of
// one row at a time, in storage reused from row to row.
class CsvReader {
 public:
  // `name` stands for the file in messages; `text` must outlive the reader.
  CsvReader(std::string_view text, std::string name);
  // The next non-blank row into `row`; false at the end.
  bool next(std::vector<CsvCell>& row);
  // The comment lines seen so far, without their '#'.
  const std::vector<std::string>& comments() const { return comments_; }
  const std::string& name() const { return name_; }
  int line() const { return line_; }  // of the row read last
  // Lines not yet read (an upper bound on the rows left: for reserving).
  std::size_t lines_left() const;

  // The cell as a number: empty, "nan" or "NaN" read as NaN (a tracker's
  // lost point); text, or a number that is infinite, a SceneError there.
  double number(const CsvCell& cell, std::string_view column) const;
  // "NAME:LINE:COL: error: what" at the cell (or at the line's start for a missing one).
  [[noreturn]] void fail(const CsvCell& cell, const std::string& what) const;
  [[noreturn]] void fail_at(int line, int column, const std::string& what) const;

 private:
  std::string_view text_;
  std::string name_;
  char delimiter_ = ',';
  std::size_t i_ = 0;
  int line_ = 1, next_line_ = 1;
  std::vector<std::string> comments_;
};

}  // namespace finray::app
