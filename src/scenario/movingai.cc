#include "scenario/movingai.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>
#include <string_view>

#include "core/error.h"
#include "scenario/text_fields.h"

namespace dmiasim {
namespace {


using text::blank;
using text::fail;
using text::Line;
using text::parse_double;
using text::parse_int;
using text::quoted;
using text::split_fields;
using text::split_lines;
using text::Token;


}  // namespace

GridMap parse_movingai_map(const std::string& text_in, const std::string& file_name) {
  // A UTF-8 byte-order mark (some editors write one) is accepted and skipped.
  const std::string_view text = std::string_view(text_in).substr(text_in.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0);
  const std::vector<Line> lines = split_lines(text);
  std::size_t li = 0;
  auto next_nonblank = [&]() -> const Line* {
    while (li < lines.size() && blank(lines[li].text)) ++li;
    return li < lines.size() ? &lines[li++] : nullptr;
  };
  const int eof_line = text::end_line(lines);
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
      if (have_type) fail(file_name, l->number, t[0].col, "a second 'type' line", "give each header line once");
      // Only octile grids are square-cell maps; 'type hex' and others would be read wrongly.
      if (t[1].text != "octile") {
        fail(file_name, l->number, t[1].col, "unsupported map type " + quoted(t[1].text),
             "only 'type octile' (square cells) is supported");
      }
      have_type = true;
      continue;
    }
    if (key == "height" || key == "width") {
      int v = 0;
      if (t.size() != 2) fail(file_name, l->number, t[0].col, "'" + std::string(key) + "' takes one number", header_fix);
      if (key == "height" ? have_h : have_w) {
        fail(file_name, l->number, t[0].col, "a second '" + std::string(key) + "' line", "give each header line once");
      }
      if (!parse_int(t[1].text, v) || v <= 0 || v > text::kMaxGridSide) {
        fail(file_name, l->number, t[1].col, std::string(key) + " " + quoted(t[1].text) + " is not a whole number in 1.." + std::to_string(text::kMaxGridSide),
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

  // Rows: file row r (top first) becomes lattice row height-1-r. The grid grows row by row as
  // rows are read, so a tiny file declaring 32768 x 32768 fails at its first missing row and
  // never allocates the 1 GiB its header claims.
  std::vector<std::uint8_t> file_rows;  // row-major, top row first
  file_rows.reserve(std::min<std::size_t>(static_cast<std::size_t>(g.width) * g.height, text.size()));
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
      file_rows.push_back(b);
    }
  }
  g.blocked.resize(file_rows.size());
  const std::size_t w = static_cast<std::size_t>(g.width);
  for (std::size_t r = 0; r < static_cast<std::size_t>(g.height); ++r) {
    std::copy_n(file_rows.begin() + static_cast<std::ptrdiff_t>(r * w), w,
                g.blocked.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(g.height) - 1 - r) * w));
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
  return parse_movingai_map(text::read_text_file(path, "map file"), path);
}

namespace {

ScenFile parse_scen(const std::string& text, const std::string& file_name) {
  ScenFile out;
  const std::vector<Line> lines = split_lines(text);
  std::size_t li = 0;
  while (li < lines.size() && blank(lines[li].text)) ++li;
  // The version line is required: without it an empty or cut-off file would pass as "0 queries".
  if (li == lines.size()) {
    fail(file_name, lines.empty() ? 1 : lines.back().number, 1, "no 'version' line (the file has no content)",
         "a MovingAI scenario file starts with 'version 1', then one query per line");
  }
  {
    const std::vector<Token> t = split_fields(lines[li].text);
    const int n = lines[li].number;
    if (t[0].text != "version") {
      fail(file_name, n, t[0].col, "expected the 'version' line first, found " + quoted(t[0].text),
           "a MovingAI scenario file starts with 'version 1'");
    }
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
  return parse_scen(text::read_text_file(path, "scenario file"), path);
}

}  // namespace dmiasim
