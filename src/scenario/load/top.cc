// The top level of a scenario (name, seed, dt_s, max_steps, lattice size) and the entry points
// load_scenario_text / load_scenario_file.
#include "scenario/load/internal.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dmiasim {

using namespace load;  // the loader's private helpers (scenario/load/internal.h)

namespace load {

ScenarioSpec Loader::load(const YAML::Node& root) {
  if (root.IsNull() || !root.IsDefined()) {
    r_.fail_at({r_.file(), 0, 0}, "", "the scenario is empty", "write at least lattice (or map) and robot");
  }
  Fields top(r_, root, "", kTopKeys);
  ScenarioSpec s;
  s.name = fs::path(r_.file()).stem().string();
  if (auto n = top.get("name")) s.name = read_string(r_, *n, "name");
  if (auto n = top.get("description")) s.description = read_string(r_, *n, "description");
  if (auto n = top.get("seed")) s.seed = read_u64(r_, *n, "seed");
  if (auto n = top.get("dt_s")) s.dt_s = read_number(r_, *n, "dt_s", kDtRange);
  if (auto n = top.get("max_steps")) s.max_steps = static_cast<long>(read_int(r_, *n, "max_steps", 1, kMaxSteps));
  if (auto n = top.get("cost")) read_cost(*n, s.cost);

  std::optional<Fields> lattice;
  if (auto n = top.get("lattice")) {
    lattice.emplace(r_, *n, "lattice", std::vector<std::string>{"width", "height", "cell_m"});
    if (auto c = lattice->get("cell_m")) s.cell_m = read_number(r_, *c, "lattice.cell_m", kCellRange);
  }
  if (auto n = top.get("map")) read_map(*n, s, lattice && lattice->has("cell_m"));
  read_size(top, lattice, s);
  if (s.map.blocked.empty()) s.map.blocked.assign(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height), 0);

  read_robot(top.need("robot", "{start: [x, y], goal: [x, y]}"), s);
  if (auto n = top.get("obstacles")) read_obstacles(*n, s);
  read_planner(top.get("planner"), s.planner);  // also when left out: the defaults
  if (auto n = top.get("output")) read_output(*n, s.output);
  if (auto n = top.get("expect")) read_expect(*n, s.expect);
  check_derived(top, lattice, s);
  return s;
}

void Loader::check_derived(const Fields& top, const std::optional<Fields>& lattice, const ScenarioSpec& s) {
  // The lattice in metres: every position and the rasteriser's cell arithmetic stay in float range.
  const double extent_m = static_cast<double>(std::max(s.width, s.height)) * s.cell_m;
  if (extent_m > kMaxLengthM) {
    YAML::Node at = top.node();
    std::string path = "lattice.cell_m";
    if (lattice && lattice->has("cell_m")) {
      at = *lattice->get("cell_m");
    } else if (top.has("map")) {
      at = *top.get("map");
      path = "map";  // cell_m came from a ROS map's resolution
    } else if (lattice) {
      at = lattice->node();
    }
    r_.fail(at, path,
            "the lattice is " + std::to_string(s.width) + " x " + std::to_string(s.height) + " cells of " +
                fmt_double(s.cell_m) + " m, " + fmt_double(extent_m) + " m across",
            "allowed: at most " + fmt_double(kMaxLengthM) + " m across (max(width, height) * cell_m); use a smaller cell_m");
  }
  // F over any run: at most max(cells, max_steps) moves, each costing at most w_distance times the
  // lattice diagonal (a jump) plus one turn and one clearance charge. This bound stays well inside
  // double range, so no F, sum of F or mean of F is ever inf.
  const double cells = static_cast<double>(s.width) * static_cast<double>(s.height);
  const double moves = std::max(cells, static_cast<double>(s.max_steps));
  const double diagonal = std::hypot(static_cast<double>(s.width), static_cast<double>(s.height));
  const CostWeights& w = s.cost.weights;
  const double f_bound = moves * (w.distance * diagonal + w.turn + w.clearance);
  if (!(f_bound <= kMaxF)) {
    r_.fail(top.has("cost") ? *top.get("cost") : top.node(), "cost",
            "F of a run can reach " + fmt_double(f_bound) + " (" + fmt_double(moves) +
                " moves x (w_distance * " + fmt_double(diagonal) + " + w_turn + w_clearance))",
            "allowed: at most " + fmt_double(kMaxF) + "; lower the weights");
  }
}


void Loader::check_cells(const YAML::Node& at, const std::string& path, long long w, long long h) {
  if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide || w * h > kMaxCells) {
    r_.fail(at, path, std::to_string(w) + " x " + std::to_string(h) + " cells is too large",
            "allowed: at most 16777216 cells (e.g. 4096 x 4096)");
  }
}

// -- lattice size -------------------------------------------------------------------------
void Loader::read_size(const Fields& top, const std::optional<Fields>& lattice, ScenarioSpec& s) {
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

Cell Loader::read_free_cell(const YAML::Node& n, const std::string& path, const ScenarioSpec& s) {
  const Cell c = read_cell(r_, n, path);
  if (!inside(s, c)) {
    r_.fail(n, path, "cell " + cell_text(c) + " is outside the " + std::to_string(s.width) + " x " +
                         std::to_string(s.height) + " lattice",
            lattice_range(s));
  }
  if (map_blocked(s, c)) r_.fail(n, path, "cell " + cell_text(c) + " is blocked in the map", "choose a free ('.') cell");
  return c;
}

}  // namespace load

// -------------------------------------------------------------------------------------------------

ScenarioSpec load_scenario_text(std::string_view yaml, const std::string& file_name, const std::string& base_dir,
                                const Overrides& overrides, const PlannerCatalog& planners) {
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
  // An empty file is reported as such, overrides or not (a --set or --frames cannot make it a
  // scenario).
  if (!root.IsDefined() || root.IsNull()) {
    reader.fail_at({file_name, 0, 0}, "", "the scenario is empty", "write at least lattice (or map) and robot");
  }
  if (!overrides.empty()) {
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
  Loader loader(reader, base_dir, planners);
  ScenarioSpec spec = loader.load(root);
  spec.source_file = file_name;
  spec.source_text = std::string(yaml);
  return spec;
}

ScenarioSpec load_scenario_file(const std::string& path, const Overrides& overrides, const PlannerCatalog& planners) {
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
  return load_scenario_text(buf.str(), path, base_dir, overrides, planners);
}

}  // namespace dmiasim
