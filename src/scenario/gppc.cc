#include "scenario/gppc.h"

#include <algorithm>
#include <string_view>

#include "core/error.h"
#include "scenario/text_fields.h"
#include "lattice/lattice.h"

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


// Walks the non-blank lines of a file.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : lines_(split_lines(text)) {}
  const Line* next() {
    while (i_ < lines_.size() && blank(lines_[i_].text)) ++i_;
    return i_ < lines_.size() ? &lines_[i_++] : nullptr;
  }
  /// The line number a message about a missing line should name (one past the last).
  int eof_line() const { return text::end_line(lines_); }

 private:
  std::vector<Line> lines_;
  std::size_t i_ = 0;
};

// `key N` with N a whole number in [lo, hi].
int header_int(const std::string& file, const Line& l, std::string_view key, int lo, int hi, const char* fix) {
  const std::vector<Token> t = split_fields(l.text);
  if (t[0].text != key) fail(file, l.number, t[0].col, "expected " + quoted(key) + ", found " + quoted(t[0].text), fix);
  if (t.size() != 2) fail(file, l.number, t[0].col, quoted(key) + " takes one number", fix);
  int v = 0;
  if (!parse_int(t[1].text, v) || v < lo || v > hi) {
    fail(file, l.number, t[1].col,
         std::string(key) + " " + quoted(t[1].text) + " is not a whole number in " + std::to_string(lo) + ".." +
             std::to_string(hi),
         fix);
  }
  return v;
}

}  // namespace

bool is_gppc_version2(const std::string& text) {
  for (const Line& l : split_lines(text)) {
    const std::vector<Token> t = split_fields(l.text);
    if (t.empty()) continue;
    return t.size() == 2 && t[0].text == "version" && (t[1].text == "2" || t[1].text == "2.0");
  }
  return false;
}

GppcScen parse_gppc_scen(const std::string& text, const std::string& file_name) {
  const char* header_fix =
      "a version 2 scenario starts with 'version 2', 'height H', 'width W', 'cost 1 octile', 'patch FILE', "
      "'commands'";
  Cursor cur(text);
  auto need = [&](const char* what) -> const Line& {
    const Line* l = cur.next();
    if (!l) fail(file_name, cur.eof_line(), 0, std::string("the file ends before '") + what + "'", header_fix);
    return *l;
  };
  GppcScen s;
  {
    const Line& l = need("version");
    const std::vector<Token> t = split_fields(l.text);
    if (t[0].text != "version" || t.size() != 2 || (t[1].text != "2" && t[1].text != "2.0")) {
      fail(file_name, l.number, t.size() > 1 ? t[1].col : t[0].col, "not a version 2 scenario", header_fix);
    }
  }
  s.height = header_int(file_name, need("height"), "height", 1, text::kMaxGridSide, header_fix);
  s.width = header_int(file_name, need("width"), "width", 1, text::kMaxGridSide, header_fix);
  if (static_cast<long long>(s.width) * s.height > kMaxLatticeCells) {
    fail(file_name, 3, 1, std::to_string(s.width) + " x " + std::to_string(s.height) + " cells is too large",
         "allowed: at most 16777216 cells");
  }
  {
    const Line& l = need("cost");
    const std::vector<Token> t = split_fields(l.text);
    if (t[0].text != "cost") fail(file_name, l.number, t[0].col, "expected 'cost', found " + quoted(t[0].text), header_fix);
    // Only the octile metric with unit weight is defined by the track.
    if (t.size() != 3 || t[1].text != "1" || t[2].text != "octile") {
      fail(file_name, l.number, t.size() > 1 ? t[1].col : t[0].col, "unsupported cost line",
           "only 'cost 1 octile' (8-connected, diagonal sqrt 2) is supported");
    }
  }
  {
    const Line& l = need("patch");
    const std::vector<Token> t = split_fields(l.text);
    if (t[0].text != "patch" || t.size() != 2) {
      fail(file_name, l.number, t[0].col, "expected 'patch FILE'", header_fix);
    }
    s.patch_file = std::string(t[1].text);
  }
  {
    const Line& l = need("commands");
    const std::vector<Token> t = split_fields(l.text);
    if (t[0].text != "commands" || t.size() != 1) fail(file_name, l.number, t[0].col, "expected 'commands'", header_fix);
  }
  const char* p_fix = "a patch command is: P bucket patch_id x y";
  const char* q_fix = "a query is: Q bucket start_x start_y goal_x goal_y cost";
  while (const Line* l = cur.next()) {
    const std::vector<Token> t = split_fields(l->text);
    GppcCommand c;
    c.line = l->number;
    const bool patch = t[0].text == "P", query = t[0].text == "Q";
    if (!patch && !query) {
      fail(file_name, l->number, t[0].col, "unknown command " + quoted(t[0].text), "commands are P (patch) and Q (query)");
    }
    const std::size_t want = patch ? 5 : 7;
    const char* fix = patch ? p_fix : q_fix;
    if (t.size() != want) {
      fail(file_name, l->number, t.size() > want ? t[want].col : static_cast<int>(l->text.size()) + 1,
           "expected " + std::to_string(want) + " fields, found " + std::to_string(t.size()), fix);
    }
    c.kind = patch ? GppcCommand::Kind::Patch : GppcCommand::Kind::Query;
    int* ints_p[] = {&c.bucket, &c.patch_id, &c.at_file.x, &c.at_file.y};
    int* ints_q[] = {&c.bucket, &c.start_file.x, &c.start_file.y, &c.goal_file.x, &c.goal_file.y};
    static const char* names_p[] = {"bucket", "patch id", "x", "y"};
    static const char* names_q[] = {"bucket", "start x", "start y", "goal x", "goal y"};
    const std::size_t n_ints = patch ? 4 : 5;
    for (std::size_t i = 0; i < n_ints; ++i) {
      int* v = patch ? ints_p[i] : ints_q[i];
      const char* name = patch ? names_p[i] : names_q[i];
      if (!parse_int(t[i + 1].text, *v) || *v < 0) {
        fail(file_name, l->number, t[i + 1].col, std::string(name) + " " + quoted(t[i + 1].text) + " is not a whole number >= 0",
             fix);
      }
    }
    if (query) {
      if (!parse_double(t[6].text, c.cost) || (c.cost < 0.0 && c.cost != -1.0)) {
        fail(file_name, l->number, t[6].col, "cost " + quoted(t[6].text) + " is not a number >= 0 or -1", q_fix);
      }
      for (int k = 0; k < 2; ++k) {
        const Cell at = k == 0 ? c.start_file : c.goal_file;
        if (at.x >= s.width || at.y >= s.height) {
          fail(file_name, l->number, t[k == 0 ? 2 : 4].col,
               std::string(k == 0 ? "the start" : "the goal") + " lies outside the map's " + std::to_string(s.width) +
                   "x" + std::to_string(s.height) + " cells",
               q_fix);
        }
      }
    }
    s.commands.push_back(c);
  }
  return s;
}

GppcScen load_gppc_scen(const std::string& path) {
  return parse_gppc_scen(text::read_text_file(path, "scenario file"), path);
}

std::vector<GppcPatch> parse_gppc_patches(const std::string& text, const std::string& file_name) {
  const char* fix = "a patch file is 'type patch', 'patches N', then N blocks 'patch i', 'height h', 'width w', 'map', h rows";
  Cursor cur(text);
  auto need = [&](const char* what) -> const Line& {
    const Line* l = cur.next();
    if (!l) fail(file_name, cur.eof_line(), 0, std::string("the file ends before '") + what + "'", fix);
    return *l;
  };
  {
    const Line& l = need("type patch");
    const std::vector<Token> t = split_fields(l.text);
    if (t.size() != 2 || t[0].text != "type" || t[1].text != "patch") {
      fail(file_name, l.number, t[0].col, "expected 'type patch'", fix);
    }
  }
  const int n = header_int(file_name, need("patches"), "patches", 0, 1'000'000, fix);
  std::vector<GppcPatch> out;
  out.reserve(static_cast<std::size_t>(n));
  long long total_cells = 0;
  for (int i = 0; i < n; ++i) {
    GppcPatch p;
    {
      const Line& l = need("patch");
      p.line = l.number;
      const int id = header_int(file_name, l, "patch", 0, 1'000'000, fix);
      if (id != i) {
        fail(file_name, l.number, split_fields(l.text)[1].col,
             "patch " + std::to_string(id) + " where patch " + std::to_string(i) + " was expected",
             "number the patches 0, 1, 2, ... in order");
      }
    }
    p.height = header_int(file_name, need("height"), "height", 1, text::kMaxGridSide, fix);
    p.width = header_int(file_name, need("width"), "width", 1, text::kMaxGridSide, fix);
    total_cells += static_cast<long long>(p.width) * p.height;
    if (total_cells > kMaxLatticeCells * 4) {
      fail(file_name, p.line, 1, "the patches hold more than 67108864 cells in all", "use smaller patches");
    }
    {
      const Line& l = need("map");
      const std::vector<Token> t = split_fields(l.text);
      if (t.size() != 1 || t[0].text != "map") fail(file_name, l.number, t[0].col, "expected 'map'", fix);
    }
    p.blocked.assign(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height), 0);
    for (int r = 0; r < p.height; ++r) {
      const Line* l = cur.next();
      if (!l) {
        fail(file_name, cur.eof_line(), 0,
             "patch " + std::to_string(i) + " ends after " + std::to_string(r) + " of " + std::to_string(p.height) +
                 " rows",
             "add the missing rows or fix its 'height'");
      }
      if (static_cast<int>(l->text.size()) != p.width) {
        fail(file_name, l->number, std::min(static_cast<int>(l->text.size()), p.width) + 1,
             "patch " + std::to_string(i) + " row " + std::to_string(r + 1) + " has " + std::to_string(l->text.size()) +
                 " characters, expected " + std::to_string(p.width),
             "fix the row or the patch's 'width'");
      }
      for (int x = 0; x < p.width; ++x) {
        const char ch = l->text[static_cast<std::size_t>(x)];
        std::uint8_t b = 0;
        switch (ch) {
          case '.': case 'G': case 'S': b = 0; break;
          case '@': case 'O': case 'T': case 'W': b = 1; break;
          default:
            fail(file_name, l->number, x + 1,
                 "bad patch character " + (ch >= 32 && ch < 127 ? quoted(std::string_view(&ch, 1)) : "code " + std::to_string(int(ch))),
                 "passable cells are . G S, blocked cells are @ O T W");
        }
        p.blocked[static_cast<std::size_t>(r) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(x)] = b;
      }
    }
    out.push_back(std::move(p));
  }
  if (const Line* l = cur.next()) {
    fail(file_name, l->number, 1, "text after the last of " + std::to_string(n) + " patches", "fix 'patches N' or remove it");
  }
  return out;
}

std::vector<GppcPatch> load_gppc_patches(const std::string& path) {
  return parse_gppc_patches(text::read_text_file(path, "patch file"), path);
}

void check_gppc_commands(const GppcScen& scen, const std::vector<GppcPatch>& patches, const std::string& scen_file) {
  for (const GppcCommand& c : scen.commands) {
    if (c.kind != GppcCommand::Kind::Patch) continue;
    if (c.patch_id >= static_cast<int>(patches.size())) {
      fail(scen_file, c.line, 0,
           "patch " + std::to_string(c.patch_id) + " does not exist (the patch file has " +
               std::to_string(patches.size()) + ")",
           "use a patch id in 0.." + std::to_string(static_cast<int>(patches.size()) - 1));
    }
    const GppcPatch& p = patches[static_cast<std::size_t>(c.patch_id)];
    if (static_cast<long long>(c.at_file.x) + p.width > scen.width ||
        static_cast<long long>(c.at_file.y) + p.height > scen.height) {
      fail(scen_file, c.line, 0,
           "patch " + std::to_string(c.patch_id) + " (" + std::to_string(p.width) + "x" + std::to_string(p.height) +
               ") at (" + std::to_string(c.at_file.x) + "," + std::to_string(c.at_file.y) + ") does not fit the " +
               std::to_string(scen.width) + "x" + std::to_string(scen.height) + " map",
           "move the patch inside the map");
    }
  }
}

void apply_patch(Lattice& lat, const GppcPatch& patch, Cell top_left_file) {
  for (int r = 0; r < patch.height; ++r) {
    const int y = lat.height() - 1 - (top_left_file.y + r);  // file rows count down from the top
    for (int x = 0; x < patch.width; ++x) {
      const bool b = patch.blocked[static_cast<std::size_t>(r) * static_cast<std::size_t>(patch.width) +
                                   static_cast<std::size_t>(x)] != 0;
      const Cell c{top_left_file.x + x, y};
      if (lat.is_static(c) != b) lat.set_static(c, b);
    }
  }
}

}  // namespace dmiasim
