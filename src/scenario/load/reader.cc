// The loader's shared helpers: names and paths in messages, scalars, the YAML parse and the
// text check that runs before it.
#include "scenario/load/internal.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace dmiasim::load {

// ---------------------------------------------------------------------------------------------
// Small string helpers.

std::string join_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string join_list(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

std::string printable(std::string_view s, std::size_t max_len) {
  std::string out;
  for (char ch : s.substr(0, max_len)) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  if (s.size() > max_len) out += "...";
  return out;
}

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}


}  // namespace

/// The allowed name closest to `got`, if it is close enough to be a likely typo.
std::optional<std::string> closest(std::string_view got, const std::vector<std::string>& allowed) {
  auto lower = [](std::string_view v) {
    std::string out(v);
    for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
  };
  const std::string g = lower(got);
  for (const auto& name : allowed) {
    if (lower(name) == g) return name;  // only the case differs
  }
  if (g.size() >= 3) {
    for (const auto& name : allowed) {
      if (lower(name).rfind(g, 0) == 0) return name;  // a shortened name: dstar -> dstar-lite
    }
  }
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& name : allowed) {
    const std::size_t d = edit_distance(got, name);
    if (d < best_d) {
      best_d = d;
      best = name;
    }
  }
  const std::size_t tolerance = std::max<std::size_t>(1, (got.size() + 2) / 3);
  if (best && best_d <= tolerance) return best;
  return std::nullopt;
}

std::string fmt_double(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  // Shortest text that reads back to the same value.
  for (int p = 1; p <= 17; ++p) {
    std::ostringstream t;
    t.precision(p);
    t << v;
    if (std::stod(t.str()) == v) return t.str();
  }
  return os.str();
}

std::string cell_text(Cell c) { return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")"; }

bool is_quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      if (is_quoted(n)) return "the quoted string \"" + printable(n.Scalar()) + "\"";
      return "'" + printable(n.Scalar()) + "'";
  }
  return "an unknown node";
}


// ---------------------------------------------------------------------------------------------
// Scalars.

namespace {

bool is_special_float(const std::string& t, bool* nan) {
  static const char* const kNan[] = {".nan", ".NaN", ".NAN", "nan", "NaN", "NAN"};
  static const char* const kInf[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf",
                                     "-.INF", "inf", "-inf", "+inf", "infinity", "-infinity", "Infinity",
                                     "-Infinity"};
  for (const char* s : kNan) {
    if (t == s) {
      *nan = true;
      return true;
    }
  }
  for (const char* s : kInf) {
    if (t == s) {
      *nan = false;
      return true;
    }
  }
  return false;
}


}  // namespace

double read_number(const Reader& r, const YAML::Node& n, const std::string& path, const NumRange& range) {
  const std::string allowed = "allowed: " + range.text();
  if (!n.IsScalar() || is_quoted(n)) r.fail(n, path, "expected a number, got " + describe(n), allowed);
  const std::string& t = n.Scalar();
  bool nan = false;
  if (is_special_float(t, &nan)) {
    r.fail(n, path, "got " + t + (nan ? " (not a number)" : " (infinite)"), "allowed: " + range.text());
  }
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) r.fail(n, path, "got " + t + " (too large)", allowed);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    r.fail(n, path, "expected a number, got " + describe(n), allowed);
  }
  if (!std::isfinite(v)) r.fail(n, path, "got " + t + " (not a finite number)", allowed);
  if (!range.contains(v)) r.fail(n, path, "got " + t, allowed);
  return v;
}

namespace {

std::string int_range_text(long long lo, long long hi) {
  if (hi == std::numeric_limits<long long>::max()) return "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}


}  // namespace

long long read_int(const Reader& r, const YAML::Node& n, const std::string& path, long long lo, long long hi,
                   const std::string& allowed_text) {
  const std::string allowed = "allowed: " + (allowed_text.empty() ? int_range_text(lo, hi) : allowed_text);
  if (!n.IsScalar() || is_quoted(n)) r.fail(n, path, "expected an integer, got " + describe(n), allowed);
  const std::string& t = n.Scalar();
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) r.fail(n, path, "got " + t + " (too large)", allowed);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    r.fail(n, path, "expected an integer, got " + describe(n), allowed);
  }
  if (v < lo || v > hi) r.fail(n, path, "got " + t, allowed);
  return v;
}

int read_int32(const Reader& r, const YAML::Node& n, const std::string& path, long long lo, long long hi) {
  return static_cast<int>(read_int(r, n, path, lo, std::min<long long>(hi, std::numeric_limits<int>::max())));
}

std::uint64_t read_u64(const Reader& r, const YAML::Node& n, const std::string& path) {
  const std::string allowed = "allowed: an integer in [0, 18446744073709551615]";
  if (!n.IsScalar() || is_quoted(n)) r.fail(n, path, "expected an integer, got " + describe(n), allowed);
  const std::string& t = n.Scalar();
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (!s.empty() && s.front() == '-') r.fail(n, path, "got " + t, allowed);
  std::uint64_t v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) r.fail(n, path, "got " + t + " (too large)", allowed);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
    r.fail(n, path, "expected an integer, got " + describe(n), allowed);
  }
  return v;
}

bool read_bool(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (n.IsScalar() && !is_quoted(n)) {
    const std::string& t = n.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
  }
  r.fail(n, path, "expected true or false, got " + describe(n), "allowed: true, false");
}

std::string read_string(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) r.fail(n, path, "expected a string, got " + describe(n), "write text, quoted if it has ':' or '#'");
  return n.Scalar();
}

/// One of a fixed set of names; returns its index.
std::size_t read_enum(const Reader& r, const YAML::Node& n, const std::string& path,
                      const std::vector<std::string>& names, const std::string& noun) {
  const std::string allowed = "allowed: " + join_list(names);
  if (!n.IsScalar()) r.fail(n, path, "expected a name, got " + describe(n), allowed);
  const std::string& t = n.Scalar();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == t) return i;
  }
  if (auto near = closest(t, names)) {
    r.fail(n, path, "unknown " + noun + " '" + printable(t) + "'", "did you mean " + *near + "? " + allowed);
  }
  r.fail(n, path, "unknown " + noun + " '" + printable(t) + "'", allowed);
}

void need_list(const Reader& r, const YAML::Node& n, const std::string& path, const std::string& of_what,
               std::size_t min_n, std::size_t max_n) {
  if (!n.IsSequence()) r.fail(n, path, "expected a list of " + of_what + ", got " + describe(n), "write [a, b, ...]");
  if (n.size() < min_n || n.size() > max_n) {
    r.fail(n, path, "has " + std::to_string(n.size()) + " entries",
           "allowed: " + std::to_string(min_n) + " to " + std::to_string(max_n) + " " + of_what);
  }
}

Vec2 read_vec2(const Reader& r, const YAML::Node& n, const std::string& path, const NumRange& range) {
  if (!n.IsSequence() || n.size() != 2) {
    r.fail(n, path, "expected [x, y], got " + (n.IsSequence() ? "a list of " + std::to_string(n.size()) : describe(n)),
           "write two numbers in metres, e.g. [1.5, 2]");
  }
  return {read_number(r, n[0], index_path(path, 0), range), read_number(r, n[1], index_path(path, 1), range)};
}

Cell read_cell(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 2) {
    r.fail(n, path, "expected a cell [x, y], got " + (n.IsSequence() ? "a list of " + std::to_string(n.size()) : describe(n)),
           "write two integers, e.g. [3, 4] (x right, y up, (0, 0) bottom-left)");
  }
  const long long lim = std::numeric_limits<int>::max();
  const std::string what = "an integer cell coordinate";
  return {static_cast<int>(read_int(r, n[0], index_path(path, 0), -lim, lim, what)),
          static_cast<int>(read_int(r, n[1], index_path(path, 1), -lim, lim, what))};
}


namespace {

// ---------------------------------------------------------------------------------------------
// The pre-pass: refuse aliases (no alias bombs) and extra documents before building the tree.

class StructureCheck : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { last_doc_ = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    if (!alias_) alias_ = mark;
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  std::optional<YAML::Mark> alias_;
  YAML::Mark last_doc_;
};

SourceLoc mark_loc(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

/// The first tab in a line's leading whitespace, on lines 1..last_line: the usual cause of a
/// syntax error that yaml-cpp reports as something vaguer.
std::optional<SourceLoc> leading_tab(const std::string& text, const std::string& file, int last_line) {
  int line = 1;
  bool at_indent = true;
  int col = 1;
  for (char ch : text) {
    if (line > last_line) break;
    if (ch == '\n') {
      ++line;
      col = 1;
      at_indent = true;
      continue;
    }
    if (at_indent && ch == '\t') return SourceLoc{file, line, col};
    if (ch != ' ') at_indent = false;
    ++col;
  }
  return std::nullopt;
}


}  // namespace

/// Parses `text` (one document, no aliases) into a node. `where` is how errors name it.
YAML::Node parse_yaml(const std::string& text, const std::string& file, const std::string& key_path) {
  const bool cli = file == kSetFile;
  auto where = [&](const YAML::Mark& m) { return cli ? SourceLoc{file, 0, 0} : mark_loc(file, m); };
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    StructureCheck check;
    int docs = 0;
    while (parser.HandleNextDocument(check)) {
      if (check.alias_) {
        throw InputError(where(*check.alias_), key_path, "YAML aliases (*name) are not supported",
                         "write the value out in full");
      }
      if (++docs == 2) {
        throw InputError(where(check.last_doc_), key_path, "more than one YAML document",
                         "a scenario is one document: remove the '---' and what follows it");
      }
    }
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(where(e.mark), key_path, "YAML nesting is too deep",
                     "a scenario needs only a few levels of maps and lists");
  } catch (const YAML::ParserException& e) {
    if (cli) {
      throw InputError({file, 0, 0}, key_path, "cannot parse the value as YAML: " + e.msg,
                       "write a number, a name or a flow list such as [5, 6]");
    }
    if (const std::optional<SourceLoc> tab = leading_tab(text, file, e.mark.line + 1)) {
      throw InputError(*tab, key_path, "tab character in the indentation", "YAML indents with spaces only");
    }
    throw InputError(mark_loc(file, e.mark), key_path, "YAML syntax error: " + e.msg,
                     "check the indentation, quotes and brackets here");
  }
}

/// Rejects binary and control bytes and invalid UTF-8 with a position, so yaml-cpp sees only text.
void check_text(std::string_view text, const std::string& file) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto u = static_cast<unsigned char>(text[i]);
    std::size_t len = 1;
    if (u < 0x80) {
      if ((u < 0x20 && u != '\t' && u != '\n' && u != '\r') || u == 0x7f) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "0x%02x", u);
        throw InputError({file, line, col}, "", std::string("control byte ") + buf + " in the file",
                         "a scenario is a UTF-8 text file");
      }
    } else {
      len = (u >> 5) == 0x6 ? 2 : (u >> 4) == 0xe ? 3 : (u >> 3) == 0x1e ? 4 : 0;
      bool ok = len != 0 && i + len <= text.size();
      for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
      if (!ok) {
        throw InputError({file, line, col}, "", "invalid UTF-8 byte sequence", "a scenario is a UTF-8 text file");
      }
    }
    if (u == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
}

}  // namespace dmiasim::load
