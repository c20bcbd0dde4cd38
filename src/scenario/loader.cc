// The YAML scenario loader: text -> YAML tree -> overrides -> validated ScenarioSpec.
// The only file in dmiasim that includes yaml-cpp. Every problem becomes one InputError that
// names file:line:col (1-based), the key path and what would be accepted instead.
#include "scenario/loader.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "lattice/lattice.h"
#include "model/polygon.h"
#include "scenario/movingai.h"
#include "scenario/rosmap.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

// Limits (documented in scenarios/README.md, section "Limits").
constexpr long long kMaxCells = kMaxLatticeCells;
constexpr long long kMaxSide = kMaxCells;
constexpr std::size_t kMaxObstacles = 10'000;
constexpr std::size_t kMaxPolygonVertices = 1024;
constexpr std::size_t kMaxListEntries = 100'000;  // waypoints, crawler cells, schedule entries
constexpr long long kMaxSteps = 10'000'000;
constexpr std::uintmax_t kMaxScenarioBytes = 16u << 20;  // 16 MiB
constexpr std::uintmax_t kMaxMapBytes = 64u << 20;       // 64 MiB
constexpr long long kMaxPopulation = 100'000;
constexpr long long kMaxGenerations = 10'000'000;

const char* const kSetFile = "--set";

// ---------------------------------------------------------------------------------------------
// Small string helpers.

std::string join_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string join_list(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

std::string printable(std::string_view s, std::size_t max_len = 40) {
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

// ---------------------------------------------------------------------------------------------
// The reader: knows the file name and which nodes came from --set, and turns nodes into locations.

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  void mark_override(const YAML::Node& n) { override_nodes_.push_back(n); }

  bool from_override(const YAML::Node& n) const {
    return std::any_of(override_nodes_.begin(), override_nodes_.end(),
                       [&](const YAML::Node& o) { return o.is(n); });
  }

  SourceLoc loc(const YAML::Node& n) const {
    if (from_override(n)) return {kSetFile, 0, 0};
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& problem,
                         const std::string& fix) const {
    throw InputError(loc(at), path, problem, fix);
  }

  [[noreturn]] void fail_at(SourceLoc where, const std::string& path, const std::string& problem,
                            const std::string& fix) const {
    throw InputError(std::move(where), path, problem, fix);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<YAML::Node> override_nodes_;
};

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
// A YAML map with a fixed set of allowed keys: rejects unknown and repeated keys up front.

class Fields {
 public:
  Fields(const Reader& r, const YAML::Node& node, std::string path, std::vector<std::string> allowed)
      : r_(r), node_(node), path_(std::move(path)), allowed_(std::move(allowed)) {
    if (!node.IsMap()) {
      r.fail(node, path_, "expected a map, got " + describe(node),
             "allowed keys: " + join_list(allowed_));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        r.fail(key, path_, "a key must be a plain name, got " + describe(key),
               "allowed keys: " + join_list(allowed_));
      }
      const std::string name = key.Scalar();
      const std::string key_path = join_path(path_, name);
      if (std::find(allowed_.begin(), allowed_.end(), name) == allowed_.end()) {
        if (auto near = closest(name, allowed_)) {
          r.fail(key, key_path, "unknown key", "did you mean " + *near + "?");
        }
        r.fail(key, key_path, "unknown key", "allowed keys: " + join_list(allowed_));
      }
      for (const auto& e : entries_) {
        if (e.name == name) {
          r.fail(key, key_path, "repeated key (first at line " + std::to_string(r.loc(e.key).line) + ")",
                 "give each key once");
        }
      }
      entries_.push_back({name, key, it->second});
    }
  }

  bool has(std::string_view key) const { return find(key) != nullptr; }

  std::optional<YAML::Node> get(std::string_view key) const {
    if (const Entry* e = find(key)) return e->value;
    return std::nullopt;
  }

  /// A required key: missing keys are reported at this map's own position.
  YAML::Node need(std::string_view key, const std::string& what) const {
    if (const Entry* e = find(key)) return e->value;
    r_.fail(node_, join_path(path_, key), "missing required key", "add " + std::string(key) + ": " + what);
  }

  /// The key node itself (for errors about the key rather than its value).
  YAML::Node key_node(std::string_view key) const {
    const Entry* e = find(key);
    return e ? e->key : node_;
  }

  std::string path(std::string_view key) const { return join_path(path_, key); }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }

 private:
  struct Entry {
    std::string name;
    YAML::Node key, value;
  };
  const Entry* find(std::string_view key) const {
    for (const auto& e : entries_) {
      if (e.name == key) return &e;
    }
    return nullptr;
  }

  const Reader& r_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> allowed_;
  std::vector<Entry> entries_;
};

// ---------------------------------------------------------------------------------------------
// Scalars.

struct NumRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const {
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  std::string text() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi) {
      return std::string("a number in ") + (lo_open ? "(" : "[") + fmt_double(lo) + ", " + fmt_double(hi) +
             (hi_open ? ")" : "]");
    }
    if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + fmt_double(lo);
    if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + fmt_double(hi);
    return "a finite number";
  }
};

const NumRange kAnyNumber{};
const NumRange kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
const NumRange kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
const NumRange kProbability{0.0, 1.0, false, false};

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

std::string int_range_text(long long lo, long long hi) {
  if (hi == std::numeric_limits<long long>::max()) return "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

long long read_int(const Reader& r, const YAML::Node& n, const std::string& path, long long lo, long long hi,
                   const std::string& allowed_text = "") {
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
                      const std::vector<std::string>& names, const std::string& noun = "value") {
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

Vec2 read_vec2(const Reader& r, const YAML::Node& n, const std::string& path, const NumRange& range = kAnyNumber) {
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

// ---------------------------------------------------------------------------------------------
// Overrides: `a.b[2].c=value` applied to the tree before validation.

struct PathStep {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};

std::vector<PathStep> parse_key_path(const std::string& path) {
  auto bad = [&]() {
    throw InputError({kSetFile, 0, 0}, path, "bad key path",
                     "write keys separated by dots and list entries as [index], e.g. obstacles[2].crawler.move_probability");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  if (path.empty()) bad();
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1 || steps.empty()) bad();
      std::size_t idx = 0;
      const auto res = std::from_chars(path.data() + i + 1, path.data() + close, idx);
      if (res.ec != std::errc() || res.ptr != path.data() + close) bad();
      steps.push_back({true, "", idx});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad();
      } else if (i < path.size() && path[i] != '[') {
        bad();
      }
    } else {
      std::size_t end = i;
      while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
      if (end == i) bad();
      steps.push_back({false, path.substr(i, end - i), 0});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad();
      }
    }
  }
  return steps;
}

void mark_tree(Reader& r, const YAML::Node& n) {
  r.mark_override(n);
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) mark_tree(r, n[i]);
  } else if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      r.mark_override(it->first);
      mark_tree(r, it->second);
    }
  }
}

/// Marks the key node of `key` in map `m` as coming from --set.
void mark_key(Reader& r, const YAML::Node& m, const std::string& key) {
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) r.mark_override(it->first);
  }
}

void apply_override(YAML::Node& root, Reader& r, const std::string& key_path, const std::string& value_text) {
  const std::vector<PathStep> steps = parse_key_path(key_path);
  const YAML::Node value = parse_yaml(value_text, kSetFile, key_path);
  YAML::Node cur;
  cur.reset(root);
  std::string done;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last = s + 1 == steps.size();
    if (step.is_index) {
      const std::string here = index_path(done, step.index);
      if (!cur.IsSequence()) {
        throw InputError({kSetFile, 0, 0}, here, done + " is " + describe(cur) + ", not a list",
                         "index only into lists");
      }
      if (step.index >= cur.size()) {
        throw InputError({kSetFile, 0, 0}, here, "index " + std::to_string(step.index) + " is out of range",
                         "the list has " + std::to_string(cur.size()) + " entries");
      }
      if (last) {
        cur[step.index] = value;
      } else {
        YAML::Node next = cur[step.index];
        cur.reset(next);
      }
      done = here;
      continue;
    }
    const std::string here = join_path(done, step.key);
    if (cur.IsNull()) {  // e.g. `expect:` written empty
      cur = YAML::Node(YAML::NodeType::Map);
      r.mark_override(cur);
    }
    if (!cur.IsMap()) {
      throw InputError({kSetFile, 0, 0}, here, (done.empty() ? "the scenario" : done) + " is " + describe(cur) + ", not a map",
                       "set keys only inside maps");
    }
    const YAML::Node& view = cur;  // const lookup: does not insert the key
    const bool existed = static_cast<bool>(view[step.key]);
    if (!existed && !last && steps[s + 1].is_index) {
      throw InputError({kSetFile, 0, 0}, here, "no such list in the scenario", "an index needs a list that exists");
    }
    if (last) {
      cur[step.key] = value;
    } else if (!existed) {
      cur[step.key] = YAML::Node(YAML::NodeType::Map);
      r.mark_override(cur[step.key]);
    }
    if (!existed) mark_key(r, cur, step.key);
    if (!last) {
      YAML::Node next = cur[step.key];
      cur.reset(next);
    }
    done = here;
  }
  mark_tree(r, value);
}

// ---------------------------------------------------------------------------------------------
// The scenario itself.

const std::vector<std::string> kTopKeys = {"name",  "description", "seed",      "lattice", "dt_s",
                                           "max_steps", "cost", "map", "obstacles", "robot",
                                           "planner", "output", "expect"};
const std::vector<std::string> kPlannerNames = {"astar", "dstar-lite", "dmia", "ais"};
const std::vector<std::string> kMotionNames = {"static", "velocity", "waypoints", "dynamic", "crawler"};
const std::vector<std::string> kModeNames = {"loop", "pingpong", "once"};
const std::vector<std::string> kActionNames = {"appear", "disappear", "jump"};
const std::vector<std::string> kFramesNames = {"none", "events", "every"};
const std::vector<std::string> kMetricNames = {"unit", "octile"};
const std::vector<std::string> kMapKeys = {"rows", "file", "ros", "image", "occupied_thresh", "free_thresh", "negate", "mode"};
const std::vector<std::string> kRosModeNames = {"trinary", "scale", "raw"};
const std::vector<std::string> kOutcomeNames = {"reached", "timeout", "no_path"};
const std::vector<std::string> kClonalKeys = {"clones",          "population",        "selected",
                                              "clonal_rate",     "mutation_rate",     "crossover_rate",
                                              "stall_generations", "max_generations", "budget_ms",
                                              "infeasible_penalty"};

const char* const kBlockedChars = "#@OTW";
const char* const kMapCharsText = "allowed: '.' free; '#', '@', 'O', 'T', 'W' blocked";

bool map_char_blocked(char ch, bool* ok) {
  *ok = true;
  if (ch == '.') return false;
  if (std::strchr(kBlockedChars, ch) != nullptr && ch != '\0') return true;
  *ok = false;
  return false;
}

class Loader {
 public:
  Loader(Reader& r, std::string base_dir) : r_(r), base_dir_(std::move(base_dir)) {}

  ScenarioSpec load(const YAML::Node& root) {
    if (root.IsNull() || !root.IsDefined()) {
      r_.fail_at({r_.file(), 0, 0}, "", "the scenario is empty", "write at least lattice (or map) and robot");
    }
    Fields top(r_, root, "", kTopKeys);
    ScenarioSpec s;
    s.name = fs::path(r_.file()).stem().string();
    if (auto n = top.get("name")) s.name = read_string(r_, *n, "name");
    if (auto n = top.get("description")) s.description = read_string(r_, *n, "description");
    if (auto n = top.get("seed")) s.seed = read_u64(r_, *n, "seed");
    if (auto n = top.get("dt_s")) s.dt_s = read_number(r_, *n, "dt_s", kPositive);
    if (auto n = top.get("max_steps")) s.max_steps = static_cast<long>(read_int(r_, *n, "max_steps", 1, kMaxSteps));
    if (auto n = top.get("cost")) read_cost(*n, s.cost);

    std::optional<Fields> lattice;
    if (auto n = top.get("lattice")) {
      lattice.emplace(r_, *n, "lattice", std::vector<std::string>{"width", "height", "cell_m"});
      if (auto c = lattice->get("cell_m")) s.cell_m = read_number(r_, *c, "lattice.cell_m", kPositive);
    }
    if (auto n = top.get("map")) read_map(*n, s, lattice && lattice->has("cell_m"));
    read_size(top, lattice, s);
    if (s.map.blocked.empty()) s.map.blocked.assign(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height), 0);

    read_robot(top.need("robot", "{start: [x, y], goal: [x, y]}"), s);
    if (auto n = top.get("obstacles")) read_obstacles(*n, s);
    if (auto n = top.get("planner")) read_planner(*n, s.planner);
    if (auto n = top.get("output")) read_output(*n, s.output);
    if (auto n = top.get("expect")) read_expect(*n, s.expect);
    return s;
  }

 private:
  // -- cost ---------------------------------------------------------------------------------
  void read_cost(const YAML::Node& n, CostModel& c) {
    Fields f(r_, n, "cost", {"connectivity", "metric", "w_distance", "w_turn", "w_clearance"});
    if (auto v = f.get("connectivity")) {
      const long long k = read_int(r_, *v, "cost.connectivity", 0, 1000);
      if (k != 4 && k != 8) r_.fail(*v, "cost.connectivity", "got " + v->Scalar(), "allowed: 4 or 8");
      c.connectivity = k == 4 ? Connectivity::Four : Connectivity::Eight;
    }
    if (auto v = f.get("metric")) c.metric = read_enum(r_, *v, "cost.metric", kMetricNames, "metric") == 0 ? Metric::Unit : Metric::Octile;
    if (auto v = f.get("w_distance")) c.weights.distance = read_number(r_, *v, "cost.w_distance", kNonNegative);
    if (auto v = f.get("w_turn")) c.weights.turn = read_number(r_, *v, "cost.w_turn", kNonNegative);
    if (auto v = f.get("w_clearance")) c.weights.clearance = read_number(r_, *v, "cost.w_clearance", kNonNegative);
  }

  // -- map ----------------------------------------------------------------------------------
  void read_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given) {
    Fields f(r_, n, "map", kMapKeys);
    MapSpec& m = s.map;
    m.loc = r_.loc(n);
    std::vector<std::string> sources;
    for (const char* k : {"rows", "file", "ros", "image"}) {
      if (f.has(k)) sources.push_back(k);
    }
    if (sources.size() != 1) {
      r_.fail(n, "map", sources.empty() ? "has none of rows, file, ros, image" : "has both " + sources[0] + " and " + sources[1],
              "give exactly one: rows: [...] (inline ASCII), file: <MovingAI .map>, ros: <map_server .yaml> or "
              "image: <PGM or PNG>");
    }
    if (sources[0] != "image") {
      for (const char* k : {"occupied_thresh", "free_thresh", "negate", "mode"}) {
        if (f.has(k)) {
          r_.fail(f.key_node(k), f.path(k), "only for map.image",
                  sources[0] == "ros" ? "the ROS YAML sets it; remove it here" : "remove it");
        }
      }
    }
    if (sources[0] == "rows") {
      read_rows(*f.get("rows"), s);
    } else if (sources[0] == "file") {
      read_map_file(*f.get("file"), s);
    } else if (sources[0] == "ros") {
      read_ros_map(*f.get("ros"), s, cell_m_given);
    } else {
      read_image_map(f, s);
    }
  }

  /// A map file named by `key` (relative to the scenario's folder): checked, resolved, returned.
  fs::path map_path(const YAML::Node& n, const std::string& key, const std::string& what, MapSpec& m) {
    m.file = read_string(r_, n, key);
    if (m.file.empty()) r_.fail(n, key, "empty path", "write the path of " + what);
    fs::path p(m.file);
    if (p.is_relative() && !base_dir_.empty()) p = fs::path(base_dir_) / p;
    p = p.lexically_normal();
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (ec || !fs::exists(st)) {
      r_.fail(n, key, "file not found: " + p.string(), "relative paths start at the scenario file's folder");
    }
    if (!fs::is_regular_file(st)) r_.fail(n, key, "not a regular file: " + p.string(), "give the path of " + what);
    const std::uintmax_t bytes = fs::file_size(p, ec);
    if (ec) r_.fail(n, key, "cannot read " + p.string(), "check the file's permissions");
    if (bytes > kMaxMapBytes) {
      r_.fail(n, key, "map file is " + std::to_string(bytes) + " bytes", "allowed: at most 64 MiB (67108864 bytes)");
    }
    m.file_resolved = fs::absolute(p, ec).lexically_normal().string();
    if (ec) m.file_resolved = p.string();
    return p;
  }

  void take_grid(const YAML::Node& n, const std::string& key, GridMap g, ScenarioSpec& s) {
    check_cells(n, key, g.width, g.height);
    s.width = g.width;
    s.height = g.height;
    s.map.blocked = std::move(g.blocked);
  }

  void read_ros_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given) {
    const fs::path p = map_path(n, "map.ros", "a ROS map_server .yaml file", s.map);
    MapSpec& m = s.map;
    m.format = "ros";
    RosMapYaml info;
    GridMap g = load_ros_map(p.string(), p.string(), &info);  // errors name the YAML's or the image's position
    std::error_code ec;
    m.image_resolved = fs::absolute(info.image_resolved, ec).lexically_normal().string();
    m.occupancy = info.rule;
    m.resolution_m = info.resolution_m;
    m.origin = info.origin;
    if (!cell_m_given) s.cell_m = info.resolution_m;
    take_grid(n, "map.ros", std::move(g), s);
  }

  void read_image_map(const Fields& f, ScenarioSpec& s) {
    MapSpec& m = s.map;
    OccupancyRule& rule = m.occupancy;
    if (auto v = f.get("occupied_thresh")) rule.occupied_thresh = read_number(r_, *v, "map.occupied_thresh", kProbability);
    if (auto v = f.get("free_thresh")) rule.free_thresh = read_number(r_, *v, "map.free_thresh", kProbability);
    if (auto v = f.get("negate")) rule.negate = read_bool(r_, *v, "map.negate");
    if (auto v = f.get("mode")) rule.mode = static_cast<RosMapMode>(read_enum(r_, *v, "map.mode", kRosModeNames, "mode"));
    if (rule.free_thresh > rule.occupied_thresh) {
      const YAML::Node at = f.has("free_thresh") ? *f.get("free_thresh") : *f.get("occupied_thresh");
      r_.fail(at, f.has("free_thresh") ? "map.free_thresh" : "map.occupied_thresh",
              "free_thresh " + fmt_double(rule.free_thresh) + " is above occupied_thresh " + fmt_double(rule.occupied_thresh),
              "free_thresh must be <= occupied_thresh");
    }
    const YAML::Node n = *f.get("image");
    const fs::path p = map_path(n, "map.image", "a PGM or PNG image", m);
    m.format = "image";
    take_grid(n, "map.image", load_occupancy_image(p.string(), p.string(), rule), s);
  }

  void read_rows(const YAML::Node& n, ScenarioSpec& s) {
    MapSpec& m = s.map;
    need_list(r_, n, "map.rows", "rows", 1, static_cast<std::size_t>(kMaxSide));
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = index_path("map.rows", i);
      const std::string row = read_string(r_, n[i], p);
      if (row.empty()) r_.fail(n[i], p, "empty row", "every row has one character per cell");
      if (i > 0 && row.size() != m.rows[0].size()) {
        r_.fail(n[i], p, "row has " + std::to_string(row.size()) + " characters, the first row has " +
                             std::to_string(m.rows[0].size()),
                "every row has the same length (one character per cell)");
      }
      m.rows.push_back(row);
    }
    const long long w = static_cast<long long>(m.rows[0].size()), h = static_cast<long long>(m.rows.size());
    check_cells(n, "map.rows", w, h);
    m.format = "ascii";
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    m.blocked.assign(static_cast<std::size_t>(w * h), 0);
    for (std::size_t i = 0; i < m.rows.size(); ++i) {
      const std::string& row = m.rows[i];
      const long long y = h - 1 - static_cast<long long>(i);  // the top row first
      for (std::size_t x = 0; x < row.size(); ++x) {
        bool ok = false;
        const bool blocked = map_char_blocked(row[x], &ok);
        if (!ok) {
          SourceLoc at = r_.loc(n[i]);
          if (at.col > 0) at.col += static_cast<int>(x) + (is_quoted(n[i]) ? 1 : 0);
          r_.fail_at(at, index_path("map.rows", i),
                     "unknown map character '" + printable(std::string(1, row[x])) + "' at column " + std::to_string(x + 1),
                     kMapCharsText);
        }
        m.blocked[static_cast<std::size_t>(y * w) + x] = blocked ? 1 : 0;
      }
    }
  }

  void read_map_file(const YAML::Node& n, ScenarioSpec& s) {
    const fs::path p = map_path(n, "map.file", "a MovingAI .map file", s.map);
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext != ".map") {
      const bool yaml = ext == ".yaml" || ext == ".yml";
      const bool img = ext == ".pgm" || ext == ".png" || ext == ".ppm";
      r_.fail(n, "map.file", "unknown map format '" + printable(ext.empty() ? p.filename().string() : ext) + "'",
              yaml  ? "for a ROS map_server YAML write map: {ros: " + s.map.file + "}"
              : img ? "for an occupancy image write map: {image: " + s.map.file + "}"
                    : "allowed: a MovingAI .map file (or map.ros, map.image)");
    }
    s.map.format = "movingai";
    take_grid(n, "map.file", load_movingai_map(p.string()), s);  // its own errors name the map's line and column
  }

  void check_cells(const YAML::Node& at, const std::string& path, long long w, long long h) {
    if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide || w * h > kMaxCells) {
      r_.fail(at, path, std::to_string(w) + " x " + std::to_string(h) + " cells is too large",
              "allowed: at most 16777216 cells (e.g. 4096 x 4096)");
    }
  }

  // -- lattice size -------------------------------------------------------------------------
  void read_size(const Fields& top, const std::optional<Fields>& lattice, ScenarioSpec& s) {
    const bool have_map = !s.map.format.empty();
    const YAML::Node parent = lattice ? lattice->node() : top.node();
    for (int k = 0; k < 2; ++k) {
      const char* key = k == 0 ? "width" : "height";
      const std::string path = std::string("lattice.") + key;
      int& field = k == 0 ? s.width : s.height;
      std::optional<YAML::Node> v = lattice ? lattice->get(key) : std::nullopt;
      if (!v) {
        if (!have_map) r_.fail(parent, path, "missing required key", std::string("add lattice: {") + key + ": <cells>} or a map");
        continue;
      }
      const int got = read_int32(r_, *v, path, 1, kMaxSide);
      if (have_map && got != field) {
        r_.fail(*v, path, "got " + v->Scalar() + " but the map is " + std::to_string(field) + " cells " +
                              (k == 0 ? "wide" : "high"),
                "remove it (it defaults to the map's) or write " + std::to_string(field));
      }
      field = got;
    }
    if (!have_map) check_cells(lattice->node(), "lattice", s.width, s.height);
  }

  bool inside(const ScenarioSpec& s, Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < s.width && c.y < s.height; }
  bool map_blocked(const ScenarioSpec& s, Cell c) const {
    return s.map.blocked[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(s.width) + static_cast<std::size_t>(c.x)] != 0;
  }
  std::string lattice_range(const ScenarioSpec& s) const {
    return "allowed: x in [0, " + std::to_string(s.width - 1) + "], y in [0, " + std::to_string(s.height - 1) + "]";
  }

  Cell read_free_cell(const YAML::Node& n, const std::string& path, const ScenarioSpec& s) {
    const Cell c = read_cell(r_, n, path);
    if (!inside(s, c)) {
      r_.fail(n, path, "cell " + cell_text(c) + " is outside the " + std::to_string(s.width) + " x " +
                           std::to_string(s.height) + " lattice",
              lattice_range(s));
    }
    if (map_blocked(s, c)) r_.fail(n, path, "cell " + cell_text(c) + " is blocked in the map", "choose a free ('.') cell");
    return c;
  }

  // -- robot --------------------------------------------------------------------------------
  void read_robot(const YAML::Node& n, ScenarioSpec& s) {
    Fields f(r_, n, "robot", {"start", "goal", "speed_mps", "radius_m", "sensor_range_m"});
    RobotSpec& rb = s.robot;
    rb.loc = r_.loc(n);
    rb.start = read_free_cell(f.need("start", "[x, y]"), "robot.start", s);
    rb.goal = read_free_cell(f.need("goal", "[x, y]"), "robot.goal", s);
    rb.speed_mps = s.cell_m / s.dt_s;  // one cell per step
    rb.radius_m = 0.3 * s.cell_m;
    if (auto v = f.get("speed_mps")) rb.speed_mps = read_number(r_, *v, "robot.speed_mps", kPositive);
    if (auto v = f.get("radius_m")) rb.radius_m = read_number(r_, *v, "robot.radius_m", kPositive);
    if (auto v = f.get("sensor_range_m")) rb.sensor_range_m = read_number(r_, *v, "robot.sensor_range_m", kNonNegative);
  }

  // -- obstacles ----------------------------------------------------------------------------
  void read_obstacles(const YAML::Node& n, ScenarioSpec& s) {
    if (n.IsNull()) return;  // `obstacles:` with nothing after it
    need_list(r_, n, "obstacles", "obstacles", 0, kMaxObstacles);
    std::map<std::string, std::size_t> ids;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = index_path("obstacles", i);
      ObstacleSpec o = read_obstacle(n[i], p, s);
      const auto [it, fresh] = ids.emplace(o.id, i);
      if (!fresh) {
        r_.fail(n[i]["id"], p + ".id", "duplicate id '" + printable(o.id) + "' (also obstacles[" + std::to_string(it->second) + "])",
                "give every obstacle its own id");
      }
      s.obstacles.push_back(std::move(o));
    }
  }

  ObstacleSpec read_obstacle(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
    static const std::vector<std::string> all = {"id",       "type",    "shape",    "pose",    "velocity_mps",
                                                 "angular_velocity_dps", "waypoints", "dynamic", "crawler",
                                                 "present",  "schedule"};
    Fields f(r_, n, p, all);
    ObstacleSpec o;
    o.loc = r_.loc(n);
    const YAML::Node idn = f.need("id", "<a name>");
    o.id = read_string(r_, idn, p + ".id");
    if (o.id.empty()) r_.fail(idn, p + ".id", "empty id", "give the obstacle a name");
    if (auto v = f.get("type")) o.motion = static_cast<MotionKind>(read_enum(r_, *v, p + ".type", kMotionNames, "type"));
    const std::string type_name = kMotionNames[static_cast<std::size_t>(o.motion)];

    // Keys that belong to another motion type are mistakes, not silently ignored.
    std::vector<std::string> allowed = {"id", "type", "present", "schedule"};
    switch (o.motion) {
      case MotionKind::Static: allowed.insert(allowed.end(), {"shape", "pose"}); break;
      case MotionKind::Velocity: allowed.insert(allowed.end(), {"shape", "pose", "velocity_mps", "angular_velocity_dps"}); break;
      case MotionKind::Waypoints: allowed.insert(allowed.end(), {"shape", "pose", "waypoints"}); break;
      case MotionKind::Dynamic: allowed.insert(allowed.end(), {"shape", "pose", "dynamic"}); break;
      case MotionKind::Crawler: allowed.insert(allowed.end(), {"crawler"}); break;
    }
    for (const std::string& key : f.keys()) {
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        r_.fail(f.key_node(key), f.path(key), "not used by an obstacle of type " + type_name,
                "allowed for " + type_name + ": " + join_list(allowed));
      }
    }

    if (o.motion == MotionKind::Crawler) {
      read_crawler(f.need("crawler", "{cells: [[x, y], ...]}"), p + ".crawler", s, o.crawler);
    } else {
      read_shape(f.need("shape", "{box: [width_m, height_m]}, {circle: radius_m} or {polygon: [[x, y], ...]}"),
                 p + ".shape", o.shape);
      if (auto v = f.get("pose")) {
        o.pose = read_pose(*v, p + ".pose", false);
      }
    }
    if (o.motion == MotionKind::Velocity) {
      if (auto v = f.get("velocity_mps")) o.velocity_mps = read_vec2(r_, *v, p + ".velocity_mps");
      if (auto v = f.get("angular_velocity_dps")) o.angular_velocity_dps = read_number(r_, *v, p + ".angular_velocity_dps", kAnyNumber);
    }
    if (o.motion == MotionKind::Waypoints) {
      read_waypoints(f.need("waypoints", "{points_m: [[x, y], ...], speed_mps: 1}"), p + ".waypoints", o.waypoints);
      if (!f.has("pose")) o.pose.position_m = o.waypoints.points_m.front();
    }
    if (o.motion == MotionKind::Dynamic) {
      if (auto v = f.get("dynamic")) read_dynamic(*v, p + ".dynamic", o.dynamic);
    }
    if (auto v = f.get("present")) o.present = read_bool(r_, *v, p + ".present");
    if (auto v = f.get("schedule")) read_schedule(*v, p + ".schedule", s, o);
    return o;
  }

  void read_shape(const YAML::Node& n, const std::string& p, ShapeSpec& sh) {
    Fields f(r_, n, p, {"polygon", "box", "circle"});
    const std::vector<std::string> keys = f.keys();
    if (keys.size() != 1) {
      r_.fail(n, p, keys.empty() ? "no shape given" : "more than one shape given (" + join_list(keys) + ")",
              "give exactly one of polygon, box, circle");
    }
    if (auto v = f.get("polygon")) {
      const std::string pp = p + ".polygon";
      sh.kind = ShapeKind::Polygon;
      need_list(r_, *v, pp, "vertices", 3, kMaxPolygonVertices);
      for (std::size_t i = 0; i < v->size(); ++i) sh.vertices_m.push_back(read_vec2(r_, (*v)[i], index_path(pp, i)));
      if (auto why = polygon_problem(sh.vertices_m, 0.01, static_cast<int>(kMaxPolygonVertices))) {
        r_.fail(*v, pp, *why, "allowed: a simple polygon (edges meet only at shared corners, no zero area) of 3 to 1024 vertices");
      }
    } else if (auto b = f.get("box")) {
      sh.kind = ShapeKind::Box;
      const Vec2 size = read_vec2(r_, *b, p + ".box", kPositive);
      sh.half_width_m = size.x() / 2.0;
      sh.half_height_m = size.y() / 2.0;
    } else if (auto c = f.get("circle")) {
      sh.kind = ShapeKind::Circle;
      sh.radius_m = read_number(r_, *c, p + ".circle", kPositive);
    }
  }

  PoseSpec read_pose(const YAML::Node& n, const std::string& p, bool need_position) {
    Fields f(r_, n, p, {"position_m", "angle_deg"});
    PoseSpec pose;
    if (need_position) {
      pose.position_m = read_vec2(r_, f.need("position_m", "[x, y]"), p + ".position_m");
    } else if (auto v = f.get("position_m")) {
      pose.position_m = read_vec2(r_, *v, p + ".position_m");
    }
    if (auto v = f.get("angle_deg")) pose.angle_deg = read_number(r_, *v, p + ".angle_deg", kAnyNumber);
    return pose;
  }

  void read_waypoints(const YAML::Node& n, const std::string& p, WaypointsSpec& w) {
    Fields f(r_, n, p, {"points_m", "speed_mps", "mode"});
    const YAML::Node pts = f.need("points_m", "[[x, y], ...]");
    need_list(r_, pts, p + ".points_m", "points", 1, kMaxListEntries);
    for (std::size_t i = 0; i < pts.size(); ++i) w.points_m.push_back(read_vec2(r_, pts[i], index_path(p + ".points_m", i)));
    if (auto v = f.get("speed_mps")) w.speed_mps = read_number(r_, *v, p + ".speed_mps", kPositive);
    if (auto v = f.get("mode")) w.mode = static_cast<WaypointMode>(read_enum(r_, *v, p + ".mode", kModeNames, "mode"));
  }

  void read_dynamic(const YAML::Node& n, const std::string& p, DynamicSpec& d) {
    Fields f(r_, n, p, {"velocity_mps", "angular_velocity_dps", "restitution", "friction", "density_kgpm2"});
    if (auto v = f.get("velocity_mps")) d.velocity_mps = read_vec2(r_, *v, p + ".velocity_mps");
    if (auto v = f.get("angular_velocity_dps")) d.angular_velocity_dps = read_number(r_, *v, p + ".angular_velocity_dps", kAnyNumber);
    if (auto v = f.get("restitution")) d.restitution = read_number(r_, *v, p + ".restitution", kProbability);
    if (auto v = f.get("friction")) d.friction = read_number(r_, *v, p + ".friction", kNonNegative);
    if (auto v = f.get("density_kgpm2")) d.density_kgpm2 = read_number(r_, *v, p + ".density_kgpm2", kPositive);
  }

  /// A crawler body: head first, each cell sharing a side with the previous, no repeats, all free.
  std::vector<Cell> read_chain(const YAML::Node& n, const std::string& p, const ScenarioSpec& s) {
    need_list(r_, n, p, "cells", 1, kMaxListEntries);
    std::vector<Cell> cells;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string ip = index_path(p, i);
      const Cell c = read_free_cell(n[i], ip, s);
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j] == c) r_.fail(n[i], ip, "cell " + cell_text(c) + " repeats " + index_path(p, j), "a crawler visits each cell once");
      }
      if (i > 0) {
        const Cell b = cells.back();
        if (std::abs(c.x - b.x) + std::abs(c.y - b.y) != 1) {
          r_.fail(n[i], ip, "cell " + cell_text(c) + " does not share a side with " + cell_text(b),
                  "a crawler is a 4-connected chain, head first");
        }
      }
      cells.push_back(c);
    }
    return cells;
  }

  void read_crawler(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, CrawlerSpec& c) {
    Fields f(r_, n, p, {"cells", "move_probability"});
    c.cells = read_chain(f.need("cells", "[[x, y], ...] (head first)"), p + ".cells", s);
    if (auto v = f.get("move_probability")) c.move_probability = read_number(r_, *v, p + ".move_probability", kProbability);
  }

  /// Step k has time k * dt_s; `at_s` is the first step whose time is >= at_s.
  long step_at(double at_s, double dt_s) const {
    double k = std::ceil(at_s / dt_s);
    while (k > 0 && (k - 1) * dt_s >= at_s) k -= 1;
    while (k * dt_s < at_s) k += 1;
    return static_cast<long>(k);
  }

  void read_schedule(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, ObstacleSpec& o) {
    if (n.IsNull()) return;
    need_list(r_, n, p, "schedule entries", 0, kMaxListEntries);
    const bool crawler = o.motion == MotionKind::Crawler;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string ip = index_path(p, i);
      Fields f(r_, n[i], ip, {"at_step", "at_s", "action", "pose", "cells"});
      ScheduleSpec e;
      e.loc = r_.loc(n[i]);
      if (f.has("at_step") == f.has("at_s")) {
        r_.fail(n[i], ip, f.has("at_s") ? "has both at_step and at_s" : "has neither at_step nor at_s",
                "give exactly one: at_step: <step> or at_s: <seconds>");
      }
      if (auto v = f.get("at_step")) e.step = static_cast<long>(read_int(r_, *v, ip + ".at_step", 0, kMaxSteps));
      if (auto v = f.get("at_s")) {
        const double t = read_number(r_, *v, ip + ".at_s", NumRange{0.0, static_cast<double>(kMaxSteps) * s.dt_s, false, false});
        e.step = step_at(t, s.dt_s);
      }
      e.action = static_cast<ScheduleAction>(read_enum(r_, f.need("action", "appear, disappear or jump"), ip + ".action",
                                                       kActionNames, "action"));
      const std::string used = crawler ? "cells" : "pose";
      const std::string unused = crawler ? "pose" : "cells";
      if (f.has(unused)) {
        r_.fail(f.key_node(unused), f.path(unused), std::string("not used by ") + (crawler ? "a crawler" : "a non-crawler"),
                crawler ? "a crawler jumps to new cells: write cells: [[x, y], ...]" : "write pose: {position_m: [x, y]}");
      }
      if (e.action != ScheduleAction::Jump) {
        if (f.has(used)) {
          r_.fail(f.key_node(used), f.path(used), "only a jump takes a " + used, "remove it or write action: jump");
        }
      } else if (crawler) {
        e.cells = read_chain(f.need("cells", "[[x, y], ...]"), ip + ".cells", s);
        if (e.cells.size() != o.crawler.cells.size()) {
          r_.fail(*f.get("cells"), ip + ".cells", "has " + std::to_string(e.cells.size()) + " cells, the crawler has " +
                                                     std::to_string(o.crawler.cells.size()),
                  "a crawler keeps its length");
        }
      } else {
        e.pose = read_pose(f.need("pose", "{position_m: [x, y]}"), ip + ".pose", true);
      }
      o.schedule.push_back(std::move(e));
    }
    std::stable_sort(o.schedule.begin(), o.schedule.end(),
                     [](const ScheduleSpec& a, const ScheduleSpec& b) { return a.step < b.step; });
  }

  // -- planner, output, expect --------------------------------------------------------------
  void read_clonal(const Fields& f, const std::string& p, ClonalParams& c) {
    auto i32 = [&](const char* key, int& field, long long lo, long long hi) {
      if (auto v = f.get(key)) field = read_int32(r_, *v, join_path(p, key), lo, hi);
    };
    auto num = [&](const char* key, double& field, const NumRange& range) {
      if (auto v = f.get(key)) field = read_number(r_, *v, join_path(p, key), range);
    };
    i32("clones", c.clones, 1, kMaxPopulation);
    i32("population", c.population, 1, kMaxPopulation);
    i32("selected", c.selected, 1, kMaxPopulation);
    num("clonal_rate", c.clonal_rate, kProbability);
    num("mutation_rate", c.mutation_rate, kProbability);
    num("crossover_rate", c.crossover_rate, kProbability);
    i32("stall_generations", c.stall_generations, 1, kMaxGenerations);
    i32("max_generations", c.max_generations, 1, kMaxGenerations);
    num("budget_ms", c.budget_ms, kNonNegative);
    num("infeasible_penalty", c.infeasible_penalty, kNonNegative);
  }

  void read_planner(const YAML::Node& n, PlannerSpec& pl) {
    Fields f(r_, n, "planner", {"algorithm", "dmia", "ais"});
    pl.loc = r_.loc(n);
    if (auto v = f.get("algorithm")) pl.algorithm = kPlannerNames[read_enum(r_, *v, "planner.algorithm", kPlannerNames, "planner")];
    if (auto v = f.get("dmia")) {
      std::vector<std::string> keys = kClonalKeys;
      keys.insert(keys.end(), {"danger_radius", "max_radius"});
      Fields d(r_, *v, "planner.dmia", keys);
      read_clonal(d, "planner.dmia", pl.dmia);
      if (auto x = d.get("danger_radius")) pl.dmia.danger_radius = read_int32(r_, *x, "planner.dmia.danger_radius", 1, kMaxSide);
      if (auto x = d.get("max_radius")) pl.dmia.max_radius = read_int32(r_, *x, "planner.dmia.max_radius", 1, kMaxSide);
      if (pl.dmia.max_radius < pl.dmia.danger_radius) {
        const YAML::Node at = d.get("max_radius") ? *d.get("max_radius") : *d.get("danger_radius");
        r_.fail(at, d.get("max_radius") ? "planner.dmia.max_radius" : "planner.dmia.danger_radius",
                "max_radius " + std::to_string(pl.dmia.max_radius) + " is below danger_radius " +
                    std::to_string(pl.dmia.danger_radius),
                "allowed: max_radius >= danger_radius");
      }
    }
    if (auto v = f.get("ais")) {
      Fields a(r_, *v, "planner.ais", kClonalKeys);
      read_clonal(a, "planner.ais", pl.ais);
    }
  }

  void read_output(const YAML::Node& n, OutputSpec& o) {
    Fields f(r_, n, "output", {"frames", "frame_width_px", "pixels_per_cell", "dump_lattice", "frame_wall_time"});
    if (auto v = f.get("frames")) o.frames = static_cast<FramesMode>(read_enum(r_, *v, "output.frames", kFramesNames, "frames mode"));
    if (auto v = f.get("frame_width_px")) o.frame_width_px = read_int32(r_, *v, "output.frame_width_px", 16, 16384);
    if (auto v = f.get("pixels_per_cell")) o.pixels_per_cell = read_int32(r_, *v, "output.pixels_per_cell", 0, 256);
    if (auto v = f.get("dump_lattice")) o.dump_lattice = read_bool(r_, *v, "output.dump_lattice");
    if (auto v = f.get("frame_wall_time")) o.frame_wall_time = read_bool(r_, *v, "output.frame_wall_time");
  }

  void read_expect(const YAML::Node& n, ExpectSpec& e) {
    e.loc = r_.loc(n);
    if (n.IsNull()) return;
    Fields f(r_, n, "expect", {"outcome", "collisions_max", "replans_min", "replans_max", "f_max", "steps_max"});
    const long long big = std::numeric_limits<long>::max();
    if (auto v = f.get("outcome")) e.outcome = kOutcomeNames[read_enum(r_, *v, "expect.outcome", kOutcomeNames, "outcome")];
    if (auto v = f.get("collisions_max")) e.collisions_max = static_cast<long>(read_int(r_, *v, "expect.collisions_max", 0, big));
    if (auto v = f.get("replans_min")) e.replans_min = static_cast<long>(read_int(r_, *v, "expect.replans_min", 0, big));
    if (auto v = f.get("replans_max")) e.replans_max = static_cast<long>(read_int(r_, *v, "expect.replans_max", 0, big));
    if (auto v = f.get("f_max")) e.f_max = read_number(r_, *v, "expect.f_max", kNonNegative);
    if (auto v = f.get("steps_max")) e.steps_max = static_cast<long>(read_int(r_, *v, "expect.steps_max", 0, big));
    if (e.replans_min && e.replans_max && *e.replans_max < *e.replans_min) {
      r_.fail(*f.get("replans_max"), "expect.replans_max", "is below replans_min (" + std::to_string(*e.replans_min) + ")",
              "allowed: replans_max >= replans_min");
    }
  }

  Reader& r_;
  std::string base_dir_;
};

nlohmann::json vec_json(const Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); }
nlohmann::json cell_json(Cell c) { return nlohmann::json::array({c.x, c.y}); }
nlohmann::json cells_json(const std::vector<Cell>& cells) {
  nlohmann::json out = nlohmann::json::array();
  for (Cell c : cells) out.push_back(cell_json(c));
  return out;
}
nlohmann::json pose_json(const PoseSpec& p) { return {{"position_m", vec_json(p.position_m)}, {"angle_deg", p.angle_deg}}; }

nlohmann::json clonal_json(const ClonalParams& c) {
  return {{"clones", c.clones},
          {"population", c.population},
          {"selected", c.selected},
          {"clonal_rate", c.clonal_rate},
          {"mutation_rate", c.mutation_rate},
          {"crossover_rate", c.crossover_rate},
          {"stall_generations", c.stall_generations},
          {"max_generations", c.max_generations},
          {"budget_ms", c.budget_ms},
          {"infeasible_penalty", c.infeasible_penalty}};
}

}  // namespace

// -------------------------------------------------------------------------------------------------
// ROS map_server YAML (declared in scenario/rosmap.h): read with the scenario's own checks.

RosMapYaml read_ros_map_yaml(const std::string& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({shown, 0, 0}, "", "cannot open the ROS map YAML", "check the path and its permissions");
  std::ostringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.size() > kMaxScenarioBytes) {
    throw InputError({shown, 0, 0}, "", "ROS map YAML is " + std::to_string(text.size()) + " bytes",
                     "allowed: at most 16 MiB (16777216 bytes)");
  }
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM
  try {
    check_text(text, shown);
  } catch (const InputError& e) {  // the same check as for scenarios, with this file's fix
    throw InputError(e.loc(), "", e.problem(), "a ROS map YAML is a UTF-8 text file (was the image given instead?)");
  }
  std::string lf;
  lf.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    lf += text[i];
  }
  Reader r(shown);
  const YAML::Node root = parse_yaml(lf, shown, "");
  if (!root.IsDefined() || root.IsNull()) {
    r.fail_at({shown, 0, 0}, "", "the ROS map YAML is empty",
              "write image, resolution, origin, occupied_thresh, free_thresh and negate");
  }
  static const std::vector<std::string> kRosKeys = {"image", "resolution", "origin", "occupied_thresh",
                                                     "free_thresh", "negate", "mode"};
  Fields f(r, root, "", kRosKeys);
  RosMapYaml y;
  const YAML::Node image = f.need("image", "<the PGM or PNG file, relative to this YAML>");
  y.image = read_string(r, image, "image");
  if (y.image.empty()) r.fail(image, "image", "empty path", "write the PGM or PNG file's path");
  y.resolution_m = read_number(r, f.need("resolution", "<metres per pixel, e.g. 0.05>"), "resolution", kPositive);
  const YAML::Node origin = f.need("origin", "[x_m, y_m, yaw_rad]");
  if (!origin.IsSequence() || origin.size() != 3) {
    r.fail(origin, "origin", "expected [x, y, yaw], got " + (origin.IsSequence() ? "a list of " + std::to_string(origin.size()) : describe(origin)),
           "write three numbers: the lower-left pixel's pose in metres and radians, e.g. [-10, -10, 0]");
  }
  for (std::size_t i = 0; i < 3; ++i) y.origin[i] = read_number(r, origin[i], index_path("origin", i), kAnyNumber);
  const YAML::Node occ = f.need("occupied_thresh", "<a probability, e.g. 0.65>");
  y.rule.occupied_thresh = read_number(r, occ, "occupied_thresh", kProbability);
  const YAML::Node fre = f.need("free_thresh", "<a probability, e.g. 0.196>");
  y.rule.free_thresh = read_number(r, fre, "free_thresh", kProbability);
  if (y.rule.free_thresh > y.rule.occupied_thresh) {
    r.fail(fre, "free_thresh", "free_thresh " + fre.Scalar() + " is above occupied_thresh " + occ.Scalar(),
           "free_thresh must be <= occupied_thresh");
  }
  const YAML::Node neg = f.need("negate", "0 (black is occupied) or 1 (white is occupied)");
  if (neg.IsScalar() && !is_quoted(neg) && (neg.Scalar() == "0" || neg.Scalar() == "1")) {
    y.rule.negate = neg.Scalar() == "1";
  } else if (neg.IsScalar() && !is_quoted(neg) && (neg.Scalar() == "true" || neg.Scalar() == "false")) {
    y.rule.negate = neg.Scalar() == "true";
  } else {
    r.fail(neg, "negate", "expected 0 or 1, got " + describe(neg), "allowed: 0, 1 (or false, true)");
  }
  if (auto v = f.get("mode")) y.rule.mode = static_cast<RosMapMode>(read_enum(r, *v, "mode", kRosModeNames, "mode"));

  fs::path img(y.image);
  if (img.is_relative()) img = fs::path(path).parent_path() / img;
  img = img.lexically_normal();
  y.image_resolved = img.string();
  std::error_code ec;
  const auto st = fs::status(img, ec);
  if (ec || !fs::exists(st)) r.fail(image, "image", "file not found: " + img.string(), "relative paths start at this YAML file's folder");
  if (!fs::is_regular_file(st)) r.fail(image, "image", "not a regular file: " + img.string(), "give a PGM or PNG file");
  const std::uintmax_t bytes = fs::file_size(img, ec);
  if (ec) r.fail(image, "image", "cannot read " + img.string(), "check the file's permissions");
  if (bytes > kMaxMapBytes) {
    r.fail(image, "image", "image file is " + std::to_string(bytes) + " bytes", "allowed: at most 64 MiB (67108864 bytes)");
  }
  return y;
}

// -------------------------------------------------------------------------------------------------

ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides) {
  if (yaml.size() > kMaxScenarioBytes) {
    throw InputError({file_name, 0, 0}, "", "scenario is " + std::to_string(yaml.size()) + " bytes",
                     "allowed: at most 16 MiB (16777216 bytes)");
  }
  std::string text(yaml);
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM
  check_text(text, file_name);
  // CRLF -> LF: yaml-cpp copes, but plain LF keeps columns and scalars free of stray '\r'.
  std::string lf;
  lf.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    lf += text[i];
  }

  Reader reader(file_name);
  YAML::Node root = parse_yaml(lf, file_name, "");
  if (!overrides.empty()) {
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) {
      throw InputError(reader.loc(root), "", "expected a map of keys at the top level, got " + describe(root),
                       "start the file with keys such as lattice:, map:, robot:");
    }
    for (const auto& [key, value] : overrides) apply_override(root, reader, key, value);
  }
  if (root.IsDefined() && !root.IsNull() && !root.IsMap()) {
    throw InputError(reader.loc(root), "", "expected a map of keys at the top level, got " + describe(root),
                     "start the file with keys such as lattice:, map:, robot:");
  }
  Loader loader(reader, base_dir);
  ScenarioSpec spec = loader.load(root);
  spec.source_file = file_name;
  spec.source_text = std::string(yaml);
  return spec;
}

ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError({path, 0, 0}, "", "cannot open the scenario: file not found", "check the path");
  if (!fs::is_regular_file(st)) throw InputError({path, 0, 0}, "", "cannot open the scenario: not a regular file", "give a .yaml file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxScenarioBytes) {
    throw InputError({path, 0, 0}, "", "scenario is " + std::to_string(bytes) + " bytes",
                     "allowed: at most 16 MiB (16777216 bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "", "cannot open the scenario: cannot read the file", "check its permissions");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string base_dir = fs::path(path).parent_path().string();
  return load_scenario_text(buf.str(), path, base_dir, overrides);
}

nlohmann::json spec_to_json(const ScenarioSpec& s) {
  using nlohmann::json;
  json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["seed"] = s.seed;
  j["lattice"] = {{"width", s.width}, {"height", s.height}, {"cell_m", s.cell_m}};
  j["dt_s"] = s.dt_s;
  j["max_steps"] = s.max_steps;
  j["cost"] = {{"connectivity", static_cast<int>(s.cost.connectivity)},
               {"metric", kMetricNames[static_cast<std::size_t>(s.cost.metric)]},
               {"w_distance", s.cost.weights.distance},
               {"w_turn", s.cost.weights.turn},
               {"w_clearance", s.cost.weights.clearance}};
  if (s.map.format == "ros") {
    j["map"] = {{"ros", s.map.file}};
  } else if (s.map.format == "image") {
    j["map"] = {{"image", s.map.file},
                {"occupied_thresh", s.map.occupancy.occupied_thresh},
                {"free_thresh", s.map.occupancy.free_thresh},
                {"negate", s.map.occupancy.negate},
                {"mode", kRosModeNames[static_cast<std::size_t>(s.map.occupancy.mode)]}};
  } else if (!s.map.file.empty()) {
    j["map"] = {{"file", s.map.file}};
  } else if (!s.map.rows.empty()) {
    j["map"] = {{"rows", s.map.rows}};
  } else if (std::any_of(s.map.blocked.begin(), s.map.blocked.end(), [](std::uint8_t b) { return b != 0; }) &&
             s.map.blocked.size() == static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height)) {
    // A spec built in code with only the blocked array: write it as rows, top row first.
    std::vector<std::string> rows;
    for (int y = s.height - 1; y >= 0; --y) {
      std::string row;
      for (int x = 0; x < s.width; ++x) {
        row += s.map.blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(s.width) + static_cast<std::size_t>(x)] ? '#' : '.';
      }
      rows.push_back(std::move(row));
    }
    j["map"] = {{"rows", rows}};
  }
  json obstacles = json::array();
  for (const ObstacleSpec& o : s.obstacles) {
    json jo;
    jo["id"] = o.id;
    jo["type"] = kMotionNames[static_cast<std::size_t>(o.motion)];
    jo["present"] = o.present;
    const bool crawler = o.motion == MotionKind::Crawler;
    if (crawler) {
      jo["crawler"] = {{"cells", cells_json(o.crawler.cells)}, {"move_probability", o.crawler.move_probability}};
    } else {
      json shape;
      switch (o.shape.kind) {
        case ShapeKind::Polygon: {
          json vs = json::array();
          for (const Vec2& v : o.shape.vertices_m) vs.push_back(vec_json(v));
          shape["polygon"] = vs;
          break;
        }
        case ShapeKind::Box: shape["box"] = {2.0 * o.shape.half_width_m, 2.0 * o.shape.half_height_m}; break;
        case ShapeKind::Circle: shape["circle"] = o.shape.radius_m; break;
      }
      jo["shape"] = shape;
      jo["pose"] = pose_json(o.pose);
    }
    if (o.motion == MotionKind::Velocity) {
      jo["velocity_mps"] = vec_json(o.velocity_mps);
      jo["angular_velocity_dps"] = o.angular_velocity_dps;
    }
    if (o.motion == MotionKind::Waypoints) {
      json pts = json::array();
      for (const Vec2& v : o.waypoints.points_m) pts.push_back(vec_json(v));
      jo["waypoints"] = {{"points_m", pts},
                         {"speed_mps", o.waypoints.speed_mps},
                         {"mode", kModeNames[static_cast<std::size_t>(o.waypoints.mode)]}};
    }
    if (o.motion == MotionKind::Dynamic) {
      jo["dynamic"] = {{"velocity_mps", vec_json(o.dynamic.velocity_mps)},
                       {"angular_velocity_dps", o.dynamic.angular_velocity_dps},
                       {"restitution", o.dynamic.restitution},
                       {"friction", o.dynamic.friction},
                       {"density_kgpm2", o.dynamic.density_kgpm2}};
    }
    json sched = json::array();
    for (const ScheduleSpec& e : o.schedule) {
      json je = {{"at_step", e.step}, {"action", kActionNames[static_cast<std::size_t>(e.action)]}};
      if (e.action == ScheduleAction::Jump) {
        if (crawler) {
          je["cells"] = cells_json(e.cells);
        } else {
          je["pose"] = pose_json(e.pose);
        }
      }
      sched.push_back(je);
    }
    jo["schedule"] = sched;
    obstacles.push_back(jo);
  }
  j["obstacles"] = obstacles;
  j["robot"] = {{"start", cell_json(s.robot.start)},
                {"goal", cell_json(s.robot.goal)},
                // A spec built in code may leave these at 0 ("default"): write the default out.
                {"speed_mps", s.robot.speed_mps > 0.0 ? s.robot.speed_mps : s.cell_m / s.dt_s},
                {"radius_m", s.robot.radius_m > 0.0 ? s.robot.radius_m : 0.3 * s.cell_m},
                {"sensor_range_m", s.robot.sensor_range_m}};
  json dmia = clonal_json(s.planner.dmia);
  dmia["danger_radius"] = s.planner.dmia.danger_radius;
  dmia["max_radius"] = s.planner.dmia.max_radius;
  j["planner"] = {{"algorithm", s.planner.algorithm}, {"dmia", dmia}, {"ais", clonal_json(s.planner.ais)}};
  j["output"] = {{"frames", kFramesNames[static_cast<std::size_t>(s.output.frames)]},
                 {"frame_width_px", s.output.frame_width_px},
                 {"pixels_per_cell", s.output.pixels_per_cell},
                 {"dump_lattice", s.output.dump_lattice},
                 {"frame_wall_time", s.output.frame_wall_time}};
  json ex = json::object();
  if (s.expect.outcome) ex["outcome"] = *s.expect.outcome;
  if (s.expect.collisions_max) ex["collisions_max"] = *s.expect.collisions_max;
  if (s.expect.replans_min) ex["replans_min"] = *s.expect.replans_min;
  if (s.expect.replans_max) ex["replans_max"] = *s.expect.replans_max;
  if (s.expect.f_max) ex["f_max"] = *s.expect.f_max;
  if (s.expect.steps_max) ex["steps_max"] = *s.expect.steps_max;
  j["expect"] = ex;
  return j;
}

}  // namespace dmiasim
