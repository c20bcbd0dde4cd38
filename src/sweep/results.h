// DIR/results.jsonl: one JSON object per finished run, appended by the sweep, read back on resume
// and by the report. A last line without its newline (a crash mid-write) is not a result.
#pragma once

#include <cstddef>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace dmiasim {

/// A results file or sweep folder could not be read or written (the CLI exits 3).
class SweepIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ResultsScan {
  std::vector<nlohmann::json> records;  ///< complete lines with a string run_id, in file order
  std::set<std::string> ids;
  std::size_t good_bytes = 0;     ///< bytes up to and including the last complete line's newline
  bool truncated_tail = false;    ///< text after the last newline (ignored; the run is repeated)
  std::vector<std::size_t> bad_lines;  ///< 1-based numbers of complete lines that are not results
};

/// Result lines nest a few levels (the effective scenario is the deepest part); a line deeper
/// than this is not a result and is not handed to the (recursive) JSON parser.
inline constexpr int kMaxJsonDepth = 64;

/// True when `text` nests arrays/objects deeper than `max_depth` (brackets inside strings do not count).
bool json_too_deep(std::string_view text, int max_depth);

/// Splits results text into records. Duplicate run ids keep the first record.
ResultsScan scan_results(std::string_view text);

/// Reads and scans a file; a missing file is an empty scan. Throws SweepIoError.
ResultsScan read_results(const std::string& path);

/// Appends result lines: O_APPEND, an exclusive flock held while open (a second sweep into the
/// same folder is refused), one write() per line under a mutex, so lines never interleave.
class ResultsAppender {
 public:
  /// Opens (creating) `path` and takes the lock; then, under the lock, reads what is there
  /// (existing()) and cuts the file after its last complete line (drops a torn last line), so
  /// nothing can be appended between the read and the cut. Throws SweepIoError.
  explicit ResultsAppender(const std::string& path, bool fsync_each = false);
  ~ResultsAppender();
  ResultsAppender(const ResultsAppender&) = delete;
  ResultsAppender& operator=(const ResultsAppender&) = delete;

  /// The results that were in the file when it was opened.
  const ResultsScan& existing() const { return existing_; }

  /// Writes `line` plus a newline. Thread-safe. Throws SweepIoError.
  void append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
  bool fsync_each_ = false;
  ResultsScan existing_;
  std::mutex mutex_;
};

}  // namespace dmiasim
