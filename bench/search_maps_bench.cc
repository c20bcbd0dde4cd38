// The exact planners on outside maps (../shared/data, or the folders in DMIASIM_MOVINGAI_DIR and
// DMIASIM_ROS_MAPS_DIR); each benchmark skips with a message when its data is absent.
//
// 1. MovingAI lak303d (194 x 194), its 300 .scen queries, octile distance only (w_turn =
//    w_clearance = 0): our AStarPlanner against a textbook A* written here for the benchmark
//    only (one std::priority_queue, an unpadded array of move counts filled per query, bounds
//    checks). Both measure a length as a + b * sqrt 2 from its a straight and b diagonal moves
//    (so that equal lengths compare equal whatever the order of the moves), order the open list
//    by (f, larger g first, lower state) and relax with a strict <, so they expand the same
//    states in the same order: the expansion counts must match and every path must be the same,
//    or the benchmark fails. One iteration = all 300 queries. The full cost
//    (F = distance + turns + clearance over (cell, direction) states) runs too, for reference;
//    it has no textbook twin (it searches 9 states per cell and a backward pass first). The
//    twin check runs with AStarPlanner's jump points off; a third benchmark runs them on (the
//    default) and checks every path's move counts against the textbook's.
// 2. nav2's warehouse ROS map (1006 x 1674 cells), full cost, the first plan from near the
//    bottom-left corner (20, 20) to near the top-right one (985, 1653): A* and D* Lite, each from
//    a fresh planner (a first plan pays for its buffers).
// 3. The peak memory of a whole `dmiasim run` on that map (no frames, astar and dstar-lite): the
//    scenario is written at run time into a temporary folder (it must name the shared map by an
//    absolute path), the binary is run as a child process and its maxrss read with wait4().
//    The binary: DMIASIM_BIN, else the build's own dmiasim.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <queue>
#include <string>
#include <vector>

#include "lattice/lattice.h"
#include "planner/astar/astar.h"
#include "planner/dstar_lite/dstar_lite.h"
#include "scenario/movingai.h"
#include "scenario/rosmap.h"

namespace dmiasim {
namespace {

namespace fs = std::filesystem;

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The shared data folder `name` (movingai, ros-maps): the environment variable if set, else
// ../shared/data/<name> beside the repository (set by the build).
fs::path data_dir(const char* env, const char* name) {
  if (const char* v = std::getenv(env); v && *v) return v;
  return fs::path(DMIASIM_SHARED_DATA_DIR) / name;
}

Lattice to_lattice_grid(const GridMap& g) {
  Lattice lat(g.width, g.height, 1.0);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (g.blocked[static_cast<std::size_t>(y) * g.width + x]) lat.set_static({x, y}, true);
    }
  }
  return lat;
}

// ---------------------------------------------------------------------------------------------
// The textbook reference: 8-connected octile A* without corner cutting, one binary heap
// (std::priority_queue), lazy deletion of stale entries, g and parent per cell.
class TextbookAStar {
 public:
  explicit TextbookAStar(const Lattice& lat)
      : w_(lat.width()),
        h_(lat.height()),
        blocked_(lat.occupancy()),
        counts_(static_cast<std::size_t>(w_) * h_),
        parent_(counts_.size()) {}

  long expansions = 0;

  /// The optimal octile length from s to t (inf when unreachable); the path in `path`.
  double solve(Cell s, Cell t, Path& path) {
    path.clear();
    std::fill(counts_.begin(), counts_.end(), Counts{-1, -1});
    std::priority_queue<Entry, std::vector<Entry>, Later> open;
    const std::uint32_t src = index(s), dst = index(t);
    counts_[src] = {0, 0};
    open.push({length(octile(s, t)), 0.0, src});
    while (!open.empty()) {
      const Entry e = open.top();
      open.pop();
      if (e.g > g(e.state)) continue;  // stale
      if (e.state == dst) {
        for (std::uint32_t c = dst; c != src; c = parent_[c]) path.push_back(cell(c));
        path.push_back(s);
        std::reverse(path.begin(), path.end());
        return e.g;
      }
      ++expansions;
      const Cell c = cell(e.state);
      for (int d = 0; d < 8; ++d) {
        const Cell n{c.x + kDirX[d], c.y + kDirY[d]};
        if (!free(n)) continue;
        if ((d & 1) && (!free({n.x, c.y}) || !free({c.x, n.y}))) continue;  // no corner cutting
        Counts nc = counts_[e.state];
        ((d & 1) ? nc.diagonal : nc.straight) += 1;
        const double ng = length(nc);
        const std::uint32_t ni = index(n);
        if (ng < g(ni)) {
          counts_[ni] = nc;
          parent_[ni] = e.state;
          const Counts h = octile(n, t);
          open.push({length({nc.straight + h.straight, nc.diagonal + h.diagonal}), ng, ni});
        }
      }
    }
    return kInf;
  }

 private:
  struct Entry {
    double f, g;
    std::uint32_t state;
  };
  // The same order as AStarPlanner's queue: f, then the larger g, then the lower state.
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.g != b.g) return a.g < b.g;
      return a.state > b.state;
    }
  };
  // A length as its numbers of straight and diagonal moves (-1: not reached).
  struct Counts {
    int straight, diagonal;
  };
  static double length(Counts c) { return c.straight + c.diagonal * kSqrt2; }
  double g(std::uint32_t i) const { return counts_[i].straight < 0 ? kInf : length(counts_[i]); }
  // The octile distance's moves: min(dx, dy) diagonal ones and |dx - dy| straight ones.
  static Counts octile(Cell a, Cell b) {
    const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
    return {std::abs(dx - dy), std::min(dx, dy)};
  }
  bool free(Cell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < w_ && c.y < h_ && blocked_[static_cast<std::size_t>(c.y) * w_ + c.x] == 0;
  }
  std::uint32_t index(Cell c) const { return static_cast<std::uint32_t>(c.y * w_ + c.x); }
  Cell cell(std::uint32_t i) const { return {static_cast<int>(i % w_), static_cast<int>(i / w_)}; }

  int w_, h_;
  std::vector<std::uint8_t> blocked_;
  std::vector<Counts> counts_;
  std::vector<std::uint32_t> parent_;
};

struct Lak303d {
  Lattice lattice;
  std::vector<std::pair<Cell, Cell>> queries;
  std::vector<double> optimal;
};

const Lak303d* lak303d() {
  static const std::optional<Lak303d> data = []() -> std::optional<Lak303d> {
    const fs::path dir = data_dir("DMIASIM_MOVINGAI_DIR", "movingai");
    const fs::path map = dir / "lak303d.map", scen = dir / "lak303d.subset300.map.scen";
    if (!fs::exists(map) || !fs::exists(scen)) return std::nullopt;
    const GridMap g = load_movingai_map(map.string());
    Lak303d out{to_lattice_grid(g), {}, {}};
    for (const ScenQuery& q : load_movingai_scen(scen.string()).queries) {
      out.queries.push_back({to_lattice(q.start_file, g.height), to_lattice(q.goal_file, g.height)});
      out.optimal.push_back(q.optimal_length);
    }
    return out;
  }();
  return data ? &*data : nullptr;
}

CostModel octile_model(double turn, double clearance) {
  CostModel m;
  m.metric = Metric::Octile;
  m.connectivity = Connectivity::Eight;
  m.weights = {1.0, turn, clearance};
  return m;
}

// All 300 queries with AStarPlanner; the path of each kept for the check against the textbook.
// jump_points: whether the octile distance-only search expands jump points only (the default) or
// every cell (the textbook's twin).
void run_ours(benchmark::State& state, const CostModel& cost, std::vector<Path>* paths, long& expansions,
              bool jump_points = false) {
  const Lak303d& d = *lak303d();
  static AStarPlanner every_cell, jumping;  // buffers kept across queries, as in a simulation
  every_cell.set_jump_points(false);
  AStarPlanner& planner = jump_points ? jumping : every_cell;
  PlanRequest req;
  req.lattice = &d.lattice;
  req.cost = &cost;
  expansions = 0;
  for (std::size_t i = 0; i < d.queries.size(); ++i) {
    req.start = d.queries[i].first;
    req.goal = d.queries[i].second;
    PlanResult r = planner.solve(req);
    if (r.status != PlanStatus::Exact) state.SkipWithError("A*: a lak303d query has no path");
    expansions += r.iterations;
    if (paths) (*paths)[i] = std::move(r.path);
  }
}

std::vector<Path>& textbook_paths() {
  static std::vector<Path> p;
  return p;
}
long& textbook_expansions() {
  static long e = -1;
  return e;
}

void BM_Lak303d_Textbook_OctileDistanceOnly(benchmark::State& state) {
  const Lak303d* d = lak303d();
  if (!d) {
    state.SkipWithError("lak303d.map / .scen not found (set DMIASIM_MOVINGAI_DIR)");
    return;
  }
  static TextbookAStar ref(d->lattice);
  std::vector<Path>& paths = textbook_paths();
  paths.assign(d->queries.size(), {});
  for (auto _ : state) {
    ref.expansions = 0;
    for (std::size_t i = 0; i < d->queries.size(); ++i) {
      const double len = ref.solve(d->queries[i].first, d->queries[i].second, paths[i]);
      if (std::abs(len - d->optimal[i]) > 1e-4 * std::max(1.0, d->optimal[i])) {
        state.SkipWithError("textbook A*: a length differs from the .scen optimum");
      }
    }
  }
  textbook_expansions() = ref.expansions;
  state.counters["expansions"] = static_cast<double>(ref.expansions);
  state.counters["queries"] = static_cast<double>(d->queries.size());
}

// Our A* on the lak303d queries, octile distance only, over every cell or by jump points; the
// paths are left in `paths` and the expansions are reported. False when the queries are absent.
bool run_lak303d_octile(benchmark::State& state, bool jump_points, std::vector<Path>& paths) {
  const Lak303d* d = lak303d();
  if (!d) {
    state.SkipWithError("lak303d.map / .scen not found (set DMIASIM_MOVINGAI_DIR)");
    return false;
  }
  const CostModel cost = octile_model(0.0, 0.0);
  paths.assign(d->queries.size(), Path{});
  long expansions = 0;
  for (auto _ : state) run_ours(state, cost, &paths, expansions, jump_points);
  state.counters["expansions"] = static_cast<double>(expansions);
  return true;
}

void BM_Lak303d_AStar_OctileDistanceOnly(benchmark::State& state) {
  std::vector<Path> paths;
  if (!run_lak303d_octile(state, false, paths)) return;
  // The textbook runs first (registration order): the same expansions and the same paths.
  if (textbook_expansions() >= 0) {
    if (static_cast<long>(state.counters["expansions"]) != textbook_expansions()) {
      state.SkipWithError("expansions differ from the textbook A*");
    }
    if (paths != textbook_paths()) state.SkipWithError("a path differs from the textbook A*");
  }
}

// The same queries by jump points (AStarPlanner's default for this cost model): other paths
// among the equal-length ones and far fewer expansions, so the check against the textbook is
// that every path has the textbook path's numbers of straight and diagonal moves.
void BM_Lak303d_AStar_OctileDistanceOnly_JumpPoints(benchmark::State& state) {
  std::vector<Path> paths;
  if (!run_lak303d_octile(state, true, paths)) return;
  auto counts = [](const Path& p) {
    std::pair<long, long> c{0, 0};
    for (std::size_t i = 1; i < p.size(); ++i) ++(p[i].x != p[i - 1].x && p[i].y != p[i - 1].y ? c.second : c.first);
    return c;
  };
  if (textbook_expansions() >= 0) {
    for (std::size_t i = 0; i < paths.size(); ++i) {
      if (counts(paths[i]) != counts(textbook_paths()[i])) state.SkipWithError("a length differs from the textbook A*'s");
    }
  }
}

// Reference only: the full cost F over (cell, direction) states, weights 1.
void BM_Lak303d_AStar_FullCost(benchmark::State& state) {
  if (!lak303d()) {
    state.SkipWithError("lak303d.map / .scen not found (set DMIASIM_MOVINGAI_DIR)");
    return;
  }
  const CostModel cost = octile_model(1.0, 1.0);
  long expansions = 0;
  for (auto _ : state) run_ours(state, cost, nullptr, expansions);
  state.counters["expansions"] = static_cast<double>(expansions);
}

BENCHMARK(BM_Lak303d_Textbook_OctileDistanceOnly)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Lak303d_AStar_OctileDistanceOnly)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Lak303d_AStar_OctileDistanceOnly_JumpPoints)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Lak303d_AStar_FullCost)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// ---------------------------------------------------------------------------------------------
// The warehouse map.
const Cell kWarehouseStart{20, 20};
const Cell kWarehouseGoal{985, 1653};

fs::path warehouse_yaml() { return data_dir("DMIASIM_ROS_MAPS_DIR", "ros-maps") / "warehouse.yaml"; }

const Lattice* warehouse() {
  static const std::optional<Lattice> lat = []() -> std::optional<Lattice> {
    const fs::path y = warehouse_yaml();
    if (!fs::exists(y)) return std::nullopt;
    return to_lattice_grid(load_ros_map(y.string(), y.string()));
  }();
  return lat ? &*lat : nullptr;
}

// full: F with w_turn = w_clearance = 1; else distance only (octile, w_turn = w_clearance = 0),
// the query nav2's NavFn answers (bench/peers.py runs it beside this one).
// every_cell: A* with its jump points off (the distance-only search over every cell).
template <class P, bool full = true, bool every_cell = false>
void first_plan(benchmark::State& state) {
  const Lattice* lat = warehouse();
  if (!lat) {
    state.SkipWithError("warehouse.yaml not found (set DMIASIM_ROS_MAPS_DIR)");
    return;
  }
  const CostModel cost = full ? octile_model(1.0, 1.0) : octile_model(0.0, 0.0);
  PlanRequest req;
  req.lattice = lat;
  req.cost = &cost;
  req.start = kWarehouseStart;
  req.goal = kWarehouseGoal;
  PlanResult r;
  for (auto _ : state) {
    P planner;  // a first plan: fresh buffers
    if constexpr (every_cell) planner.set_jump_points(false);
    r = planner.solve(req);
    benchmark::DoNotOptimize(r.path.data());
  }
  if (r.status != PlanStatus::Exact) state.SkipWithError("no exact plan on warehouse");
  state.counters["expansions"] = static_cast<double>(r.iterations);
  state.counters["F"] = r.cost.total;
}

void BM_Warehouse_FirstPlan_AStar(benchmark::State& state) { first_plan<AStarPlanner>(state); }
void BM_Warehouse_FirstPlan_DStarLite(benchmark::State& state) { first_plan<DStarLitePlanner>(state); }
BENCHMARK(BM_Warehouse_FirstPlan_AStar)->Unit(benchmark::kMillisecond)->Iterations(3)->MeasureProcessCPUTime();
BENCHMARK(BM_Warehouse_FirstPlan_DStarLite)->Unit(benchmark::kMillisecond)->Iterations(3)->MeasureProcessCPUTime();
void BM_Warehouse_FirstPlan_AStar_DistanceOnly(benchmark::State& state) { first_plan<AStarPlanner, false>(state); }
BENCHMARK(BM_Warehouse_FirstPlan_AStar_DistanceOnly)->Unit(benchmark::kMillisecond)->Iterations(5)->MeasureProcessCPUTime();
// The same search over every cell (jump points off), as before them.
void BM_Warehouse_FirstPlan_AStar_DistanceOnly_EveryCell(benchmark::State& state) {
  first_plan<AStarPlanner, false, true>(state);
}
BENCHMARK(BM_Warehouse_FirstPlan_AStar_DistanceOnly_EveryCell)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->MeasureProcessCPUTime();

fs::path dmiasim_binary() {
  if (const char* v = std::getenv("DMIASIM_BIN"); v && *v) return v;
  return DMIASIM_BIN_DEFAULT;
}

// One whole `dmiasim run` of the warehouse scenario as a child process: its peak resident set
// (maxrss) per lattice cell, and its CPU time as the benchmark's (manual) time. `weights`: the
// cost section's weight keys (empty: the defaults, the full cost F).
void BM_Warehouse_RunPeakMemory(benchmark::State& state, const char* planner, const char* weights) {
  const fs::path yaml = warehouse_yaml();
  const fs::path bin = dmiasim_binary();
  if (!fs::exists(yaml)) {
    state.SkipWithError("warehouse.yaml not found (set DMIASIM_ROS_MAPS_DIR)");
    return;
  }
  if (!fs::exists(bin)) {
    state.SkipWithError("dmiasim binary not found (set DMIASIM_BIN)");
    return;
  }
  char tmpl[] = "/tmp/dmiasim-warehouse-XXXXXX";
  if (!mkdtemp(tmpl)) {
    state.SkipWithError("cannot create a temporary folder");
    return;
  }
  const fs::path dir = tmpl;
  {
    std::ofstream f(dir / "warehouse.yaml");
    f << "name: warehouse-first-plan\nseed: 1\ndt_s: 0.1\nmax_steps: 20\n"
         "cost: {connectivity: 8, metric: octile"
      << weights
      << "}\n"
         "map: {ros: "
      << fs::absolute(yaml).string() << "}\n"
      << "robot: {start: [" << kWarehouseStart.x << ", " << kWarehouseStart.y << "], goal: [" << kWarehouseGoal.x
      << ", " << kWarehouseGoal.y << "]}\nplanner: {algorithm: " << planner << "}\noutput: {frames: none}\n";
  }
  long max_rss_kb = 0;
  int status = 0;
  for (auto _ : state) {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string scen = (dir / "warehouse.yaml").string(), out = (dir / "out").string();
      execl(bin.c_str(), bin.c_str(), "run", scen.c_str(), "--out", out.c_str(), "--force", "-q",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    rusage ru{};
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid) {
      state.SkipWithError("cannot run dmiasim");
      break;
    }
    max_rss_kb = std::max(max_rss_kb, ru.ru_maxrss);
    state.SetIterationTime(static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec));
    if (!WIFEXITED(status) || (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 1)) {
      state.SkipWithError("dmiasim run failed");
      break;
    }
  }
  fs::remove_all(dir);
  const Lattice* lat = warehouse();
  const double cells = lat ? static_cast<double>(lat->size()) : 1.0;
  state.counters["peak_rss_MiB"] = static_cast<double>(max_rss_kb) / 1024.0;
  state.counters["bytes_per_cell"] = static_cast<double>(max_rss_kb) * 1024.0 / cells;
}
BENCHMARK_CAPTURE(BM_Warehouse_RunPeakMemory, astar, "astar", "")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseManualTime();
// Distance only (w_turn = w_clearance = 0): the turn-free search over cells.
BENCHMARK_CAPTURE(BM_Warehouse_RunPeakMemory, astar_distance_only, "astar", ", w_turn: 0, w_clearance: 0")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseManualTime();
BENCHMARK_CAPTURE(BM_Warehouse_RunPeakMemory, dstar_lite, "dstar-lite", "")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseManualTime();

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
