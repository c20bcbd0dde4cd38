#include "scenario/text_fields.h"

#include <cerrno>
#include <charconv>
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
  // from_chars rejects leading '+', spaces and trailing text, as wanted.
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string read_text_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > max_bytes) {
    fail(path, 0, 0, std::string(what) + " is " + std::to_string(bytes) + " bytes",
         "allowed: at most " + std::to_string(max_bytes >> 20) + " MiB (" + std::to_string(max_bytes) +
             " bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    fail(path, 0, 0, std::string("cannot open ") + what + ": " + std::strerror(err), "check the path");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace dmiasim::text
