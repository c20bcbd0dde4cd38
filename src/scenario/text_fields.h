#pragma once
// Line and field splitting for the plain-text benchmark formats (MovingAI .map/.scen, GPPC
// .scen/.patch): 1-based line and column numbers for error messages, CRLF accepted.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dmiasim::text {

struct Line {
  std::string_view text;  // without the line break (and without a CR before it)
  int number = 0;         // 1-based
};

/// Splits at '\n'; a '\r' before it is dropped (CRLF files). A final line without a break counts.
std::vector<Line> split_lines(std::string_view text);

struct Token {
  std::string_view text;
  int col = 0;  // 1-based
};

/// Fields separated by runs of spaces and tabs.
std::vector<Token> split_fields(std::string_view line);

inline bool blank(std::string_view line) { return split_fields(line).empty(); }

/// The line number a message about a missing line names: one past the last line.
inline int end_line(const std::vector<Line>& lines) {
  return lines.empty() ? 1 : lines.back().number + (lines.back().text.empty() ? 0 : 1);
}

/// Cells per side the map readers (.map, GPPC patches) accept; far above any benchmark map.
inline constexpr int kMaxGridSide = 1 << 15;

/// 'text' in quotes for a message; control and non-ASCII bytes are shown as \xNN and text past
/// 40 characters is cut with "...", so a binary file still gives a one-line, printable message.
std::string quoted(std::string_view s);

/// Throws InputError at file:line:col (line or col 0: not shown).
[[noreturn]] void fail(const std::string& file, int line, int col, const std::string& problem,
                       const std::string& fix);

/// The whole string is one number (no sign for unsigned, no spaces, no trailing text).
bool parse_int(std::string_view s, int& v);
bool parse_double(std::string_view s, double& v);

/// Default limit on a benchmark text file: 64 MiB, as the scenario loader's map files.
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Reads a whole file; `what` names it in errors ("map file", "patch file"). A file over
/// `max_bytes` or one that cannot be opened is an InputError naming the path.
std::string read_text_file(const std::string& path, const char* what,
                           std::uintmax_t max_bytes = kMaxTextFileBytes);

}  // namespace dmiasim::text
