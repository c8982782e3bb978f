// How deep a JSON text nests, checked before a parser reads it: readers
// that recurse over the parsed tree (or the parser itself) overflow the stack
// on a text nested 100,000 levels deep, as a fuzzer or a broken exporter
// writes. Scene files and glTF files are both checked.
#pragma once

#include <cstddef>
#include <string_view>

namespace finray {

// The byte at which `text` nests arrays and objects deeper than `max_depth`,
// or std::string_view::npos. Strings and comments (// and /* */) are skipped
// as a parser skips them.
std::size_t json_nesting_exceeded_at(std::string_view text, int max_depth);

}  // namespace finray
