#include "app/scen_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <ostream>

#include "core/error.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"
#include "planner/planner.h"
#include "scenario/movingai.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

constexpr double kRelTolerance = 1e-4;  // the stored lengths carry 8 decimals

// The map a query names: relative to the .scen's folder, else its base name in that folder.
std::string resolve_map(const std::string& scen_path, const ScenQuery& q) {
  const fs::path dir = fs::path(scen_path).parent_path();
  const fs::path named = dir / q.map_name;
  if (fs::is_regular_file(named)) return named.string();
  const fs::path base = dir / fs::path(q.map_name).filename();
  if (fs::is_regular_file(base)) return base.string();
  throw InputError(SourceLoc{scen_path, q.line, 0}, "",
                   "map file '" + q.map_name + "' not found (looked for " + named.string() + " and " +
                       base.string() + ")",
                   "pass the map with --map FILE.map");
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.8f", v);
  return buf;
}

std::string cell_str(Cell c) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d,%d)", c.x, c.y);
  return buf;
}

struct LoadedMap {
  GridMap grid;
  Lattice lattice;
};

}  // namespace

int run_scen_command(const std::string& scen_path, const std::string& map_override, std::ostream& out,
                     std::ostream& err) {
  const Stopwatch clock;
  const std::string scen_name = fs::path(scen_path).filename().string();
  try {
    const ScenFile scen = load_movingai_scen(scen_path);
    std::map<std::string, LoadedMap> maps;  // by resolved path: most files name one map
    CostModel cost;
    cost.connectivity = Connectivity::Eight;
    cost.metric = Metric::Octile;
    cost.weights = {1.0, 0.0, 0.0};
    AStarPlanner planner;
    int mismatches = 0;
    for (const ScenQuery& q : scen.queries) {
      const std::string map_path = map_override.empty() ? resolve_map(scen_path, q) : map_override;
      auto it = maps.find(map_path);
      if (it == maps.end()) {
        LoadedMap m;
        m.grid = load_movingai_map(map_path);
        m.lattice = Lattice(m.grid.width, m.grid.height, 1.0);
        for (int i = 0; i < m.grid.width * m.grid.height; ++i) {
          if (m.grid.blocked[i]) m.lattice.set_static(m.lattice.cell(i), true);
        }
        it = maps.emplace(map_path, std::move(m)).first;
      }
      const LoadedMap& m = it->second;
      if (q.map_width != m.grid.width || q.map_height != m.grid.height) {
        throw InputError(SourceLoc{scen_path, q.line, 0}, "",
                         "the query is for a " + std::to_string(q.map_width) + "x" + std::to_string(q.map_height) +
                             " map but " + map_path + " is " + std::to_string(m.grid.width) + "x" +
                             std::to_string(m.grid.height),
                         "check the map name or --map");
      }
      PlanRequest req;
      req.lattice = &m.lattice;
      req.cost = &cost;
      req.start = to_lattice(q.start_file, m.grid.height);
      req.goal = to_lattice(q.goal_file, m.grid.height);
      const PlanResult r = planner.solve(req);
      const std::string where = scen_name + ":" + std::to_string(q.line) + ": start " + cell_str(q.start_file) +
                                " goal " + cell_str(q.goal_file) + ": expected " + fmt(q.optimal_length);
      if (r.status != PlanStatus::Exact) {
        ++mismatches;
        out << where << ", got " << to_string(r.status) << "\n";
        continue;
      }
      const double got = r.cost.total;
      if (std::abs(got - q.optimal_length) > kRelTolerance * std::max(1.0, std::abs(q.optimal_length))) {
        ++mismatches;
        out << where << ", got " << fmt(got) << "\n";
      }
    }
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.2f", clock.elapsed_ms() / 1000.0);
    out << scen_name << ": " << scen.queries.size() << " queries, " << mismatches << " mismatches, " << secs
        << " s\n";
    return mismatches == 0 ? kExitOk : kExitCheckFailed;
  } catch (const InputError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace dmiasim
