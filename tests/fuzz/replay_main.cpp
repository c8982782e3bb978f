// Runs the fuzz target on every file of the given corpus folders, then on a
// bounded number of deterministic mutations of them (byte flips, insertions of
// JSON tokens, truncations, splices): a short fuzzing pass that needs no
// libFuzzer. Usage: scene_fuzz_replay (or model_fuzz_replay) MUTATIONS DIR...
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void run(const std::string& s) { LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); }

std::string mutate(const std::vector<std::string>& corpus, std::mt19937& rng) {
  static const char* tokens[] = {"{",         "}",       "[",       "]",     ",",  ":",           "\"",
                                 "null",      "true",    "-1e999",  "1e308", "-0", "\"extends\"", "\"fish\"",
                                 "\"image\"", "\"spp\"", "\\u0000", "//",    "/*", "\n"};
  std::string s = corpus[rng() % corpus.size()];
  const int edits = 1 + int(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = s.empty() ? 0 : rng() % s.size();
    switch (rng() % 5) {
      case 0:
        if (!s.empty()) s[at] = char(rng());
        break;
      case 1:
        s.insert(at, tokens[rng() % (sizeof tokens / sizeof *tokens)]);
        break;
      case 2:
        s.resize(at);
        break;
      case 3:
        if (!s.empty()) s.erase(at, 1 + rng() % 8);
        break;
      default: {
        const std::string& other = corpus[rng() % corpus.size()];
        const std::size_t from = other.empty() ? 0 : rng() % other.size();
        s.insert(at, other.substr(from, 1 + rng() % 64));
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MUTATIONS DIR...\n", argv[0]);
    return 2;
  }
  const long mutations = std::strtol(argv[1], nullptr, 10);
  std::vector<std::string> corpus;
  for (int a = 2; a < argc; ++a)
    for (const auto& e : std::filesystem::recursive_directory_iterator(argv[a]))
      if (e.is_regular_file()) {
        std::ifstream in(e.path(), std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        corpus.push_back(text.str());
      }
  if (corpus.empty()) {
    std::fprintf(stderr, "no files in the corpus\n");
    return 2;
  }
  for (const std::string& s : corpus) run(s);
  std::mt19937 rng(20031);  // fixed: the same mutations every run
  for (long i = 0; i < mutations; ++i) run(mutate(corpus, rng));
  std::printf("%zu corpus files and %ld mutations read without a crash\n", corpus.size(), mutations);
  return 0;
}
