#include "app/scen_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "lattice/lattice.h"
#include "planner/factory.h"
#include "planner/planner.h"
#include "scenario/gppc.h"
#include "scenario/movingai.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

constexpr double kRelTolerance = 1e-4;  // the stored lengths carry 8 or more decimals

// A named file that exists but is no regular file (a FIFO would block the reader, a device be
// read until memory runs out, a folder fail later) is refused by name, not reported missing.
void refuse_if_not_regular(const fs::path& p, const SourceLoc& at, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return;
  throw InputError(at, "", what + " " + p.string() + " is not a regular file (a FIFO, a device or a folder)",
                   "give the path of a file");
}

// The map a query names: relative to the .scen's folder, else its base name in that folder.
std::string resolve_map(const std::string& scen_path, const ScenQuery& q) {
  const fs::path dir = fs::path(scen_path).parent_path();
  const fs::path named = dir / q.map_name;
  if (fs::is_regular_file(named)) return named.string();
  const fs::path base = dir / fs::path(q.map_name).filename();
  if (fs::is_regular_file(base)) return base.string();
  refuse_if_not_regular(named, SourceLoc{scen_path, q.line, 0}, "map file");
  refuse_if_not_regular(base, SourceLoc{scen_path, q.line, 0}, "map file");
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

std::string seconds(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", ms / 1000.0);
  return buf;
}

struct LoadedMap {
  GridMap grid;
  Lattice lattice;
};

// One planner under test and its tally.
struct Runner {
  std::unique_ptr<Planner> planner;
  long queries = 0;
  int mismatches = 0;
  double wall_ms = 0.0;
  long expansions = 0;
  bool incremental = false;  // the registry's: it keeps its search across queries (D* Lite)
  long kept = 0;             // incremental: queries whose goal was the previous query's (its search survives)
  bool have_goal = false;
  Cell last_goal;
};

/// The planners `dmiasim scen` checks against the stored optima: the registry's exact ones, in its order.
std::vector<PlannerInfo> exact_planners() {
  std::vector<PlannerInfo> out;
  for (const std::string& name : planner_names()) {
    if (std::optional<PlannerInfo> info = planner_info(name); info && info->exact) out.push_back(std::move(*info));
  }
  return out;
}

/// The exact planner a version-1 file runs by default (the first), and the choice of all of them.
std::string default_exact_planner() {
  const std::vector<PlannerInfo> exact = exact_planners();
  return exact.empty() ? std::string("both") : exact.front().name;
}

std::vector<Runner> make_runners(const std::string& which, const std::string& scen_path) {
  std::vector<Runner> rs;
  std::vector<std::string> allowed;
  for (const PlannerInfo& info : exact_planners()) {
    allowed.push_back(info.name);
    if (which != info.name && which != "both") continue;
    Runner& r = rs.emplace_back();
    r.planner = info.make(PlannerSpec{}, 0);
    r.incremental = info.incremental;
  }
  if (rs.empty()) {
    std::string list;
    for (const std::string& a : allowed) list += a + ", ";
    throw InputError(SourceLoc{}, "--planner", "unknown planner '" + which + "' for " + scen_path,
                     "allowed: " + list + "both");
  }
  return rs;
}

// Solves one query with `r` and tallies it; expected < 0 means the file says there is no path.
void run_query(Runner& r, const PlanRequest& req, double expected, const std::string& where, bool name_planner,
               std::ostream& out) {
  if (r.incremental) {
    if (r.have_goal && r.last_goal == req.goal) ++r.kept;
    r.have_goal = true;
    r.last_goal = req.goal;
  }
  const Stopwatch clock;
  const PlanResult res = r.planner->solve(req);
  r.wall_ms += clock.elapsed_ms();
  r.expansions += res.iterations;
  ++r.queries;
  const std::string suffix = name_planner ? " (" + std::string(r.planner->name()) + ")" : "";
  const bool found = res.status == PlanStatus::Exact;
  const bool no_path = res.status == PlanStatus::NoPath || res.status == PlanStatus::InvalidStart ||
                       res.status == PlanStatus::InvalidGoal;
  if (expected < 0.0) {
    if (!no_path) {
      ++r.mismatches;
      out << where << ", got " << (found ? fmt(res.cost.total) : std::string(to_string(res.status))) << suffix << "\n";
    }
    return;
  }
  if (!found) {
    ++r.mismatches;
    out << where << ", got " << to_string(res.status) << suffix << "\n";
    return;
  }
  const double got = res.cost.total;
  if (std::abs(got - expected) > kRelTolerance * std::max(1.0, std::abs(expected))) {
    ++r.mismatches;
    out << where << ", got " << fmt(got) << suffix << "\n";
  }
}

// Every runner on one query. With two planners (astar and dstar-lite) the second runs on its own
// thread: they only read the lattice, each keeps its own tally, and their lines are printed in
// runner order, so the output is the same as running them one after the other.
void run_all(std::vector<Runner>& rs, const PlanRequest& req, double expected, const std::string& where,
             bool name_planner, std::ostream& out) {
  if (rs.size() != 2) {
    for (Runner& r : rs) run_query(r, req, expected, where, name_planner, out);
    return;
  }
  std::ostringstream second;
  std::exception_ptr failed;
  std::thread t([&] {
    try {
      run_query(rs[1], req, expected, where, name_planner, second);
    } catch (...) {
      failed = std::current_exception();
    }
  });
  try {
    run_query(rs[0], req, expected, where, name_planner, out);
  } catch (...) {
    t.join();
    throw;
  }
  t.join();
  if (failed) std::rethrow_exception(failed);
  out << second.str();
}

void print_totals(const std::string& scen_name, const std::vector<Runner>& rs, bool name_planner, double total_ms,
                  std::ostream& out) {
  // An incremental planner's expansions are shown against the first runner's when that one searches
  // from scratch per query (A*'s).
  const long astar_expansions = !rs.front().incremental ? rs.front().expansions : -1;
  for (const Runner& r : rs) {
    out << scen_name << ": " << r.queries << " queries, " << r.mismatches << " mismatches, "
        << seconds(name_planner ? r.wall_ms : total_ms) << " s";
    if (name_planner) {
      out << " with " << r.planner->name() << ", " << r.expansions << " expansions";
      if (r.incremental) {
        if (astar_expansions > 0) {
          char pct[32];
          std::snprintf(pct, sizeof pct, "%.1f", 100.0 * static_cast<double>(r.expansions) / static_cast<double>(astar_expansions));
          out << " (" << pct << "% of A*'s)";
        }
        out << ", search kept on " << r.kept << " of " << r.queries << " queries (same goal as the previous)";
      }
    }
    out << "\n";
  }
}

CostModel scen_cost() {
  CostModel cost;
  cost.connectivity = Connectivity::Eight;
  cost.metric = Metric::Octile;
  cost.weights = {1.0, 0.0, 0.0};
  return cost;
}

int run_version1(const std::string& scen_path, const std::string& map_override, const std::string& which,
                 std::ostream& out) {
  const Stopwatch clock;
  const std::string scen_name = fs::path(scen_path).filename().string();
  const ScenFile scen = load_movingai_scen(scen_path);
  std::map<std::string, LoadedMap> maps;  // by resolved path: most files name one map
  const CostModel cost = scen_cost();
  std::vector<Runner> runners = make_runners(which, scen_path);
  const bool name_planner = which != default_exact_planner();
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
    const std::string where = scen_name + ":" + std::to_string(q.line) + ": start " + cell_str(q.start_file) +
                              " goal " + cell_str(q.goal_file) + ": expected " + fmt(q.optimal_length);
    run_all(runners, req, q.optimal_length, where, name_planner, out);
  }
  print_totals(scen_name, runners, name_planner, clock.elapsed_ms(), out);
  const bool ok = std::all_of(runners.begin(), runners.end(), [](const Runner& r) { return r.mismatches == 0; });
  return ok ? kExitOk : kExitCheckFailed;
}

// The patch file named in the header: relative to the .scen's folder, else its base name there.
std::string resolve_patch(const std::string& scen_path, const GppcScen& scen) {
  const fs::path dir = fs::path(scen_path).parent_path();
  const fs::path named = fs::path(scen.patch_file).is_absolute() ? fs::path(scen.patch_file) : dir / scen.patch_file;
  if (fs::is_regular_file(named)) return named.string();
  const fs::path base = dir / fs::path(scen.patch_file).filename();
  if (fs::is_regular_file(base)) return base.string();
  refuse_if_not_regular(named, SourceLoc{scen_path, 5, 7}, "patch file");
  refuse_if_not_regular(base, SourceLoc{scen_path, 5, 7}, "patch file");
  throw InputError(SourceLoc{scen_path, 5, 7}, "", "patch file '" + scen.patch_file + "' not found (looked for " +
                                                       named.string() + ")",
                   "put the .patch file next to the .scen");
}

// GPPC dynamic track: replay the commands in order on one lattice that starts all passable.
int run_version2(const std::string& scen_path, const std::string& text, const std::string& which,
                 std::ostream& out) {
  const Stopwatch clock;
  const std::string scen_name = fs::path(scen_path).filename().string();
  const GppcScen scen = parse_gppc_scen(text, scen_path);
  const std::vector<GppcPatch> patches = load_gppc_patches(resolve_patch(scen_path, scen));
  check_gppc_commands(scen, patches, scen_path);
  const CostModel cost = scen_cost();
  std::vector<Runner> runners = make_runners(which, scen_path);
  Lattice lat(scen.width, scen.height, 1.0);
  long patch_count = 0;
  for (const GppcCommand& c : scen.commands) {
    if (c.kind == GppcCommand::Kind::Patch) {
      apply_patch(lat, patches[static_cast<std::size_t>(c.patch_id)], c.at_file);
      ++patch_count;
      continue;
    }
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &cost;
    req.start = to_lattice(c.start_file, scen.height);
    req.goal = to_lattice(c.goal_file, scen.height);
    const std::string where = scen_name + ":" + std::to_string(c.line) + ": start " + cell_str(c.start_file) +
                              " goal " + cell_str(c.goal_file) + ": expected " +
                              (c.cost < 0.0 ? std::string("no path") : fmt(c.cost));
    run_all(runners, req, c.cost, where, true, out);
  }
  out << scen_name << ": " << patch_count << " patches replayed on a " << scen.width << "x" << scen.height
      << " map, " << seconds(clock.elapsed_ms()) << " s in all\n";
  print_totals(scen_name, runners, true, clock.elapsed_ms(), out);
  const bool ok = std::all_of(runners.begin(), runners.end(), [](const Runner& r) { return r.mismatches == 0; });
  return ok ? kExitOk : kExitCheckFailed;
}

}  // namespace

int run_scen_command(const std::string& scen_path, const std::string& map_override, const std::string& planner,
                     std::ostream& out, std::ostream& err) {
  try {
    std::string text;
    {
      std::error_code ec;
      const auto bytes = fs::file_size(scen_path, ec);
      // Oversized, unreadable or not regular files (/dev/zero, a FIFO) go to the version-1
      // reader, which reports them without reading them.
      if (!ec && fs::is_regular_file(scen_path, ec) && bytes <= (64u << 20)) {
        std::ifstream in(scen_path, std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        text = ss.str();
      }
    }
    if (is_gppc_version2(text)) return run_version2(scen_path, text, planner.empty() ? "both" : planner, out);
    return run_version1(scen_path, map_override, planner.empty() ? default_exact_planner() : planner, out);
  } catch (const InputError& e) {
    err << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

int run_scen_command(const std::string& scen_path, const std::string& map_override, std::ostream& out,
                     std::ostream& err) {
  return run_scen_command(scen_path, map_override, "", out, err);
}

}  // namespace dmiasim
