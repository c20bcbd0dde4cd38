#pragma once
// The bad-input corpus of tests/invalid/: its case names and the first line of a message. Shared
// by the loader test (tests/invalid/invalid_corpus_test.cc) and the binary test
// (tests/app/cli_corpus_test.cc).
#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace dmiasim::corpus {

inline std::filesystem::path corpus_dir() {
  return std::filesystem::path(DMIASIM_SOURCE_DIR) / "tests" / "invalid";
}

/// Every NN-name.yaml of the corpus, by stem, sorted.
inline std::vector<std::string> corpus_cases() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(corpus_dir(), ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The text up to the first line break, without a CR before it.
inline std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

}  // namespace dmiasim::corpus
