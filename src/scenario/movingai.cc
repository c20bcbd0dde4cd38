#include "scenario/movingai.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace dmiasim {
namespace {

constexpr int kMaxSide = 1 << 15;  // cells; far above any MovingAI map

struct Line {
  std::string_view text;  // without the line break (and without a CR before it)
  int number = 0;         // 1-based
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  std::size_t pos = 0;
  int number = 1;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);  // CRLF files
    lines.push_back({l, number++});
    pos = end + 1;
  }
  return lines;
}

struct Token {
  std::string_view text;
  int col = 0;  // 1-based
};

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

bool blank(std::string_view l) { return split_fields(l).empty(); }

// Control and non-ASCII bytes are shown as \xNN and long text is cut, so a binary file gives a
// one-line, printable message.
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

[[noreturn]] void fail(const std::string& file, int line, int col, const std::string& problem,
                       const std::string& fix) {
  throw InputError(SourceLoc{file, line, col}, "", problem, fix);
}

bool parse_int(std::string_view s, int& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

bool parse_double(std::string_view s, double& v) {
  // from_chars for double is in libstdc++ 11+; it rejects "inf"/"nan" spelled oddly, as wanted.
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(SourceLoc{path, 0, 0}, "", std::string("cannot open ") + what + ": " + std::strerror(err),
                     "check the path");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

GridMap parse_movingai_map(const std::string& text, const std::string& file_name) {
  const std::vector<Line> lines = split_lines(text);
  std::size_t li = 0;
  auto next_nonblank = [&]() -> const Line* {
    while (li < lines.size() && blank(lines[li].text)) ++li;
    return li < lines.size() ? &lines[li++] : nullptr;
  };
  const int eof_line = lines.empty() ? 1 : lines.back().number + (lines.back().text.empty() ? 0 : 1);
  const char* header_fix = "a MovingAI map starts with 'type octile', 'height H', 'width W', 'map'";

  // Header: type, then height and width (either order), then "map".
  GridMap g;
  bool have_type = false, have_h = false, have_w = false;
  while (true) {
    const Line* l = next_nonblank();
    if (!l) fail(file_name, eof_line, 0, "the file ends inside the header (no 'map' line)", header_fix);
    const std::vector<Token> t = split_fields(l->text);
    const std::string_view key = t[0].text;
    if (key == "map") {
      if (t.size() != 1) fail(file_name, l->number, t[1].col, "unexpected text after 'map'", header_fix);
      break;
    }
    if (key == "type") {
      if (t.size() != 2) fail(file_name, l->number, t[0].col, "'type' takes one word", header_fix);
      have_type = true;
      continue;
    }
    if (key == "height" || key == "width") {
      int v = 0;
      if (t.size() != 2) fail(file_name, l->number, t[0].col, "'" + std::string(key) + "' takes one number", header_fix);
      if (!parse_int(t[1].text, v) || v <= 0 || v > kMaxSide) {
        fail(file_name, l->number, t[1].col, std::string(key) + " " + quoted(t[1].text) + " is not a whole number in 1.." + std::to_string(kMaxSide),
             header_fix);
      }
      (key == "height" ? g.height : g.width) = v;
      (key == "height" ? have_h : have_w) = true;
      continue;
    }
    fail(file_name, l->number, t[0].col, "unknown header line " + quoted(key), header_fix);
  }
  if (!have_type || !have_h || !have_w) {
    const int at = li > 0 ? lines[li - 1].number : 1;
    fail(file_name, at, 1,
         std::string("the header lacks ") + (!have_type ? "'type'" : !have_h ? "'height'" : "'width'"),
         header_fix);
  }

  // Rows: file row r (top first) becomes lattice row height-1-r.
  g.blocked.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  for (int r = 0; r < g.height; ++r) {
    if (li >= lines.size() || (li + 1 == lines.size() && lines[li].text.empty())) {
      fail(file_name, eof_line, 0,
           "the file ends after " + std::to_string(r) + " of " + std::to_string(g.height) + " map rows",
           "add the missing rows or fix 'height'");
    }
    const Line& l = lines[li++];
    if (static_cast<int>(l.text.size()) != g.width) {
      const bool is_short = static_cast<int>(l.text.size()) < g.width;
      fail(file_name, l.number, is_short ? static_cast<int>(l.text.size()) + 1 : g.width + 1,
           "map row " + std::to_string(r + 1) + " has " + std::to_string(l.text.size()) + " characters, expected " +
               std::to_string(g.width),
           is_short ? "the row is short: fix the row or 'width'" : "the row is long: fix the row or 'width'");
    }
    const std::size_t y = static_cast<std::size_t>(g.height - 1 - r);
    for (int x = 0; x < g.width; ++x) {
      const char c = l.text[x];
      std::uint8_t b;
      switch (c) {
        case '.': case 'G': case 'S': b = 0; break;
        case '@': case 'O': case 'T': case 'W': b = 1; break;
        default:
          fail(file_name, l.number, x + 1,
               "bad map character " + (c >= 32 && c < 127 ? quoted(std::string_view(&c, 1)) : "code " + std::to_string(int(c))),
               "passable cells are . G S, blocked cells are @ O T W");
      }
      g.blocked[y * g.width + x] = b;
    }
  }
  while (li < lines.size()) {
    if (!blank(lines[li].text)) {
      fail(file_name, lines[li].number, 1, "more map rows than 'height' " + std::to_string(g.height),
           "remove the extra rows or fix 'height'");
    }
    ++li;
  }
  return g;
}

GridMap load_movingai_map(const std::string& path) {
  return parse_movingai_map(read_file(path, "map file"), path);
}

namespace {

ScenFile parse_scen(const std::string& text, const std::string& file_name) {
  ScenFile out;
  const std::vector<Line> lines = split_lines(text);
  std::size_t li = 0;
  while (li < lines.size() && blank(lines[li].text)) ++li;
  if (li < lines.size()) {
    const std::vector<Token> t = split_fields(lines[li].text);
    if (t[0].text == "version") {
      const int n = lines[li].number;
      if (t.size() != 2) fail(file_name, n, 1, "'version' takes one number", "write 'version 1'");
      const std::string_view v = t[1].text;
      if (v == "2" || v == "2.0") {
        fail(file_name, n, t[1].col,
             "version 2 (GPPC dynamic) scenario where a version 1 file was expected",
             "read it with load_gppc_scen / `dmiasim scen`, which replays its patch file");
      }
      if (v != "1" && v != "1.0") {
        fail(file_name, n, t[1].col, "unsupported scenario version " + quoted(v), "use a version 1 scenario file");
      }
      ++li;
    }
    // A file without a version line is read as version 1.
  }
  const char* fields_fix = "each line is: bucket map width height start_x start_y goal_x goal_y optimal_length";
  for (; li < lines.size(); ++li) {
    const Line& l = lines[li];
    const std::vector<Token> t = split_fields(l.text);
    if (t.empty()) continue;
    if (t.size() != 9) {
      fail(file_name, l.number, t.size() > 9 ? t[9].col : static_cast<int>(l.text.size()) + 1,
           "expected 9 fields, found " + std::to_string(t.size()), fields_fix);
    }
    ScenQuery q;
    q.line = l.number;
    q.map_name = std::string(t[1].text);
    int* ints[] = {&q.bucket, nullptr, &q.map_width, &q.map_height, &q.start_file.x, &q.start_file.y,
                   &q.goal_file.x, &q.goal_file.y};
    static const char* names[] = {"bucket", "map", "map width", "map height", "start x", "start y", "goal x", "goal y"};
    for (int i = 0; i < 8; ++i) {
      if (!ints[i]) continue;
      if (!parse_int(t[i].text, *ints[i]) || (i > 0 && *ints[i] < 0)) {
        fail(file_name, l.number, t[i].col, std::string(names[i]) + " " + quoted(t[i].text) + " is not a whole number >= 0",
             fields_fix);
      }
    }
    if (!parse_double(t[8].text, q.optimal_length)) {
      fail(file_name, l.number, t[8].col, "optimal length " + quoted(t[8].text) + " is not a number", fields_fix);
    }
    if (q.start_file.x >= q.map_width || q.start_file.y >= q.map_height) {
      fail(file_name, l.number, t[4].col, "the start lies outside the map's " + std::to_string(q.map_width) + "x" +
                                              std::to_string(q.map_height) + " cells", fields_fix);
    }
    if (q.goal_file.x >= q.map_width || q.goal_file.y >= q.map_height) {
      fail(file_name, l.number, t[6].col, "the goal lies outside the map's " + std::to_string(q.map_width) + "x" +
                                              std::to_string(q.map_height) + " cells", fields_fix);
    }
    out.queries.push_back(std::move(q));
  }
  return out;
}

}  // namespace

ScenFile load_movingai_scen(const std::string& path) {
  return parse_scen(read_file(path, "scenario file"), path);
}

}  // namespace dmiasim
