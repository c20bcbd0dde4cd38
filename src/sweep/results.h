// DIR/results.jsonl: one JSON object per finished run, appended by the sweep, read back on resume
// and by the report. A last line without its newline (a crash mid-write) is not a result.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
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
  std::vector<std::size_t> record_lines;  ///< 1-based line number of each record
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

/// Reads `path` in blocks and calls on_line(line_no, offset, text) for every complete line
/// (1-based number, byte offset of its first byte, text without the newline), so memory is one
/// block plus the longest line, not the file. Returns true when text follows the last newline
/// (a torn last line, not passed on). Throws SweepIoError naming the system error.
bool for_each_line(const std::string& path,
                   const std::function<void(std::uint64_t line_no, std::uint64_t offset, std::string_view text)>& on_line);

/// The line of `path` that starts at byte `offset`, without its newline. Throws SweepIoError.
std::string line_at(const std::string& path, std::uint64_t offset);

/// Writes `text` to a new file beside `dest` under a name no one else can have made (O_CREAT |
/// O_EXCL: an existing name, a planted symlink included, is never opened), fsyncs and closes it,
/// and returns its path. On failure nothing is left and SweepIoError names `dest` and the reason.
std::string write_temp_beside(const std::string& dest, const std::string& text);

/// `dest` replaced by `text` in one rename (readers see the old file or the new one, never half).
void write_file_atomically(const std::string& dest, const std::string& text);

/// Appends result lines: O_APPEND, an exclusive flock held while open (a second sweep into the
/// same folder is refused), one write() per line under a mutex, so lines never interleave.
class ResultsAppender {
 public:
  /// Opens (creating) `path` and takes the lock; then, under the lock, reads what is there
  /// (existing()). Throws SweepIoError.
  explicit ResultsAppender(const std::string& path, bool fsync_each = false);

  /// Cuts the file after its last complete line (drops a torn last line); called once the folder
  /// is known to be this sweep's, under the lock, so nothing is appended between read and cut.
  void drop_torn_tail();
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
  std::size_t existing_bytes_ = 0;
  std::mutex mutex_;
};

}  // namespace dmiasim
