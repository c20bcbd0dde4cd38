// The scenario loader's private interface, shared by its section files in src/scenario/load/.
// The loader (src/scenario/load/*.cc) is the only code in dmiasim that includes yaml-cpp; this
// header is included by those files only. Every problem becomes one InputError that names
// file:line:col (1-based), the key path and what would be accepted instead.
//
// Where the rules are: reader.cc (names, scalars, the YAML parse and text check), top.cc (top-level
// keys, lattice size, the entry points), cost.cc, map.cc, ros_yaml.cc, obstacles.cc, robot.cc,
// planner.cc, output.cc, expect.cc, overrides.cc (--set), spec_json.cc (spec_to_json).
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lattice/lattice.h"
#include "scenario/loader.h"
#include "scenario/movingai.h"

namespace dmiasim::load {

namespace fs = std::filesystem;

// Limits (documented in scenarios/README.md, section "Limits").
inline constexpr long long kMaxCells = kMaxLatticeCells;
inline constexpr long long kMaxSide = kMaxCells;
inline constexpr std::size_t kMaxObstacles = 10'000;
inline constexpr std::size_t kMaxPolygonVertices = 1024;
inline constexpr std::size_t kMaxListEntries = 100'000;  // waypoints, crawler cells, schedule entries
inline constexpr long long kMaxSteps = 10'000'000;
inline constexpr std::uintmax_t kMaxScenarioBytes = 16u << 20;  // 16 MiB
inline constexpr std::uintmax_t kMaxMapBytes = 64u << 20;       // 64 MiB

inline constexpr const char* kSetFile = "--set";

// ---------------------------------------------------------------------------------------------
// Names of the enumerations, in the order of their C++ enums.

inline const std::vector<std::string> kTopKeys = {"name",      "description", "seed",  "lattice",   "dt_s",
                                                  "max_steps", "cost",        "map",   "obstacles", "robot",
                                                  "planner",   "output",      "expect"};
inline const std::vector<std::string> kActionNames = {"appear", "disappear", "jump"};
inline const std::vector<std::string> kFramesNames = {"none", "events", "every"};
inline const std::vector<std::string> kMetricNames = {"unit", "octile"};
inline const std::vector<std::string> kMapKeys = {"rows", "file", "ros", "image", "occupied_thresh", "free_thresh", "negate", "mode",
                                                  "unknown"};
inline const std::vector<std::string> kUnknownNames = {"blocked", "free"};
inline const std::vector<std::string> kRosModeNames = {"trinary", "scale", "raw"};
inline const std::vector<std::string> kOutcomeNames = {"reached", "timeout", "no_path", "infeasible"};

// ---------------------------------------------------------------------------------------------
// Small string helpers (reader.cc).

std::string join_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t i);
std::string join_list(const std::vector<std::string>& items, const char* sep = ", ");
/// `s` with control bytes as \xNN, cut to `max_len` bytes.
std::string printable(std::string_view s, std::size_t max_len = 40);
/// The allowed name closest to `got`, if it is close enough to be a likely typo.
std::optional<std::string> closest(std::string_view got, const std::vector<std::string>& allowed);
/// Shortest text that reads back to the same value.
std::string fmt_double(double v);
std::string cell_text(Cell c);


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

bool is_quoted(const YAML::Node& n);
std::string describe(const YAML::Node& n);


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

inline const NumRange kAnyNumber{};
inline const NumRange kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline const NumRange kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};
inline const NumRange kProbability{0.0, 1.0, false, false};

// Physical ranges (scenarios/README.md "Limits"). Box2D stores floats (max ~3.4e38, and areas
// under FLT_EPSILON trip its mass assert), the cost sums doubles: every value that reaches them is
// bounded here, so no product of them (position + velocity * time, density * area, F over a path)
// can leave float range or underflow to 0.
inline constexpr double kMaxLengthM = 1e7;       ///< |position|, size, lattice extent, sensor range
inline constexpr double kMinCellM = 1e-3;        ///< lattice.cell_m, ROS resolution
inline constexpr double kMinSizeM = 1e-3;        ///< box side, circle radius (area >> FLT_EPSILON)
inline constexpr double kMinRadiusM = 1e-4;      ///< robot.radius_m (default 0.3 * cell_m)
inline constexpr double kMinDtS = 1e-6, kMaxDtS = 1e3;
inline constexpr double kMinSpeedMps = 1e-6, kMaxSpeedMps = 1e6;  ///< also each velocity component
inline constexpr double kMaxAngleDeg = 1e6;      ///< |angle_deg|, |angular_velocity_dps|, |yaw| (rad)
inline constexpr double kMinDensity = 1e-6, kMaxDensity = 1e6;  ///< kg/m^2
inline constexpr double kMaxFriction = 10.0;                    ///< 1e20 between two dynamic bodies gives NaN poses
inline constexpr double kMaxF = 1e30;            ///< upper bound of F over any run (see top.cc)

inline const NumRange kCellRange{kMinCellM, kMaxLengthM, false, false};
inline const NumRange kPositionRange{-kMaxLengthM, kMaxLengthM, false, false};
inline const NumRange kSizeRange{kMinSizeM, kMaxLengthM, false, false};
inline const NumRange kRadiusRange{kMinRadiusM, kMaxLengthM, false, false};
inline const NumRange kRangeM{0.0, kMaxLengthM, false, false};
inline const NumRange kDtRange{kMinDtS, kMaxDtS, false, false};
inline const NumRange kSpeedRange{kMinSpeedMps, kMaxSpeedMps, false, false};
inline const NumRange kVelocityRange{-kMaxSpeedMps, kMaxSpeedMps, false, false};
inline const NumRange kAngleRange{-kMaxAngleDeg, kMaxAngleDeg, false, false};
inline const NumRange kDensityRange{kMinDensity, kMaxDensity, false, false};
inline const NumRange kFrictionRange{0.0, kMaxFriction, false, false};
inline const NumRange kFRange{0.0, kMaxF, false, false};

double read_number(const Reader& r, const YAML::Node& n, const std::string& path, const NumRange& range);
long long read_int(const Reader& r, const YAML::Node& n, const std::string& path, long long lo, long long hi,
                   const std::string& allowed_text = "");
int read_int32(const Reader& r, const YAML::Node& n, const std::string& path, long long lo, long long hi);
std::uint64_t read_u64(const Reader& r, const YAML::Node& n, const std::string& path);
bool read_bool(const Reader& r, const YAML::Node& n, const std::string& path);
std::string read_string(const Reader& r, const YAML::Node& n, const std::string& path);
/// One of a fixed set of names; returns its index.
std::size_t read_enum(const Reader& r, const YAML::Node& n, const std::string& path,
                      const std::vector<std::string>& names, const std::string& noun = "value");
void need_list(const Reader& r, const YAML::Node& n, const std::string& path, const std::string& of_what,
               std::size_t min_n, std::size_t max_n);
Vec2 read_vec2(const Reader& r, const YAML::Node& n, const std::string& path, const NumRange& range = kAnyNumber);
Cell read_cell(const Reader& r, const YAML::Node& n, const std::string& path);

// ---------------------------------------------------------------------------------------------
// Text and YAML (reader.cc), overrides (overrides.cc).

/// Parses `text` (one document, no aliases) into a node. `file` is how errors name it.
YAML::Node parse_yaml(const std::string& text, const std::string& file, const std::string& key_path);
/// Rejects binary and control bytes and invalid UTF-8 with a position, so yaml-cpp sees only text.
void check_text(std::string_view text, const std::string& file);
/// Applies one `a.b[2].c=value` override to the tree; marks the nodes it adds as from --set.
void apply_override(YAML::Node& root, Reader& r, const std::string& key_path, const std::string& value_text);

// ---------------------------------------------------------------------------------------------
// The scenario: one member function per section, defined in that section's file.

class Loader {
 public:
  Loader(Reader& r, std::string base_dir, PlannerCatalog planners)
      : r_(r), base_dir_(std::move(base_dir)), planners_(std::move(planners)) {}

  ScenarioSpec load(const YAML::Node& root);  // top.cc

 private:
  // cost.cc
  void read_cost(const YAML::Node& n, CostModel& c);

  // map.cc
  void read_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given);
  /// A map file named by `key` (relative to the scenario's folder): checked, resolved, returned.
  fs::path map_path(const YAML::Node& n, const std::string& key, const std::string& what, MapSpec& m);
  void take_grid(const YAML::Node& n, const std::string& key, GridMap g, ScenarioSpec& s);
  void read_ros_map(const YAML::Node& n, ScenarioSpec& s, bool cell_m_given);
  void read_image_map(const Fields& f, ScenarioSpec& s);
  void read_rows(const YAML::Node& n, ScenarioSpec& s);
  void read_map_file(const YAML::Node& n, ScenarioSpec& s);

  // top.cc: lattice size
  void check_cells(const YAML::Node& at, const std::string& path, long long w, long long h);
  void read_size(const Fields& top, const std::optional<Fields>& lattice, ScenarioSpec& s);
  /// Derived values: lattice extent, the default robot speed, the bound of F (top.cc).
  void check_derived(const Fields& top, const std::optional<Fields>& lattice, const ScenarioSpec& s);
  bool inside(const ScenarioSpec& s, Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < s.width && c.y < s.height; }
  bool map_blocked(const ScenarioSpec& s, Cell c) const {
    return s.map.blocked[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(s.width) + static_cast<std::size_t>(c.x)] != 0;
  }
  std::string lattice_range(const ScenarioSpec& s) const {
    return "allowed: x in [0, " + std::to_string(s.width - 1) + "], y in [0, " + std::to_string(s.height - 1) + "]";
  }
  Cell read_free_cell(const YAML::Node& n, const std::string& path, const ScenarioSpec& s);

  // robot.cc
  void read_robot(const YAML::Node& n, ScenarioSpec& s);
  /// A map-frame point (robot.start_m, goal_m) as the free cell it falls in.
  Cell read_free_point(const YAML::Node& n, const std::string& path, const ScenarioSpec& s, Vec2& point_m);

  // obstacles.cc
  void read_obstacles(const YAML::Node& n, ScenarioSpec& s);
  ObstacleSpec read_obstacle(const YAML::Node& n, const std::string& p, const ScenarioSpec& s);
  void read_shape(const YAML::Node& n, const std::string& p, ShapeSpec& sh);
  PoseSpec read_pose(const YAML::Node& n, const std::string& p, bool need_position);
  /// A cell body (a crawler): head first, each cell sharing a side with the previous, no repeats, all free.
  std::vector<Cell> read_chain(const YAML::Node& n, const std::string& p, const ScenarioSpec& s);
  /// Step k has time k * dt_s; `at_s` is the first step whose time is >= at_s.
  long step_at(double at_s, double dt_s) const;
  void read_schedule(const YAML::Node& n, const std::string& p, const ScenarioSpec& s, ObstacleSpec& o);

  // planner.cc
  /// A section read and checked by its schema: every key of it in the result, given or defaulted.
  ParamSection read_params(const SectionSchema& schema, const YAML::Node& n, const std::string& p);
  /// `planner:` (or, left out, the defaults: the catalogue's default algorithm, every section).
  void read_planner(const std::optional<YAML::Node>& n, PlannerSpec& pl);

  // output.cc
  void read_output(const YAML::Node& n, OutputSpec& o);

  // expect.cc
  void read_expect(const YAML::Node& n, ExpectSpec& e);

  Reader& r_;
  std::string base_dir_;
  PlannerCatalog planners_;  ///< the names planner.algorithm may take, and the planners' sections
};

}  // namespace dmiasim::load
