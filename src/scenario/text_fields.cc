#include "scenario/text_fields.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace dmiasim::text {

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  std::size_t pos = 0;
  int number = 1;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back({l, number++});
    pos = end + 1;
  }
  return lines;
}

std::vector<Token> split_fields(std::string_view l) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    if (i >= l.size()) break;
    const std::size_t s = i;
    while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
    out.push_back({l.substr(s, i - s), static_cast<int>(s) + 1});
  }
  return out;
}

std::string quoted(std::string_view s) {
  std::string r(1, '\'');  // built by appends: GCC 12 warns falsely (-Wrestrict) on "'" + str
  constexpr std::size_t kMaxShown = 40;
  for (std::size_t i = 0; i < s.size() && i < kMaxShown; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      r.append(buf);
    } else {
      r.push_back(s[i]);
    }
  }
  if (s.size() > kMaxShown) r.append("...");
  r.push_back('\'');
  return r;
}

void fail(const std::string& file, int line, int col, const std::string& problem, const std::string& fix) {
  throw InputError(SourceLoc{file, line, col}, "", problem, fix);
}

bool parse_int(std::string_view s, int& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

bool parse_double(std::string_view s, double& v) {
  // from_chars rejects leading '+', spaces and trailing text, as wanted; it accepts "nan" and
  // "inf", which no benchmark file means (a nan expected cost would match nothing, or everything).
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

std::string read_text_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  const std::string too_big_fix =
      "allowed: at most " + std::to_string(max_bytes >> 20) + " MiB (" + std::to_string(max_bytes) + " bytes)";
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) fail(path, 0, 0, std::string("cannot open ") + what + ": file not found", "check the path");
  // Regular files only: /dev/zero would be read until memory runs out, a FIFO blocks forever.
  if (!std::filesystem::is_regular_file(st)) {
    fail(path, 0, 0, std::string(what) + " is not a regular file", "give the path of a file (not a device, FIFO or folder)");
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > max_bytes) fail(path, 0, 0, std::string(what) + " is " + std::to_string(bytes) + " bytes", too_big_fix);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail(path, 0, 0, std::string("cannot open ") + what + ": " + std::strerror(err), "check the path");
  }
  // Read at most max_bytes + 1, in case the file grows while it is read.
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) fail(path, 0, 0, std::string(what) + " is larger than " + std::to_string(max_bytes) + " bytes", too_big_fix);
  }
  return text;
}

}  // namespace dmiasim::text
