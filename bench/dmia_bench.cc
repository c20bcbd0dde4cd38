// DMIA-PP (`dmia`, the paper's stochastic danger mutation), the dmia-repair hybrid and AIS-PP
// replanning after a local change on the same problems: a 256 x 256 lattice
// with ~15% random static obstacles (8-connected, unit metric, all weights 1), the optimal path as
// memory cell, then a 3 x 3 obstacle dropped on it at one of kChanges places along it (1/9 .. 8/9
// of its length; repetition k uses place k mod kChanges). One replan per repetition, so the
// median aggregate is the median replan (the target: DMIA-PP median <= 5 ms); Google
// Benchmark reports wall and CPU time. The *_512 pair compares the hybrid with D* Lite on the same
// kind of change at 512 x 512.
// Counters: F/F* of the feasible results (0 in a repetition whose replan was infeasible),
// infeasible results (no feasible antibody, no fallback), affinity evaluations, generations,
// global (exact) fallbacks, local searches, the radius used. A table at exit gives F/F* over the
// feasible replans only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"
#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"
#include "planner/clonal/dmia_repair.h"
#include "planner/dstar_lite/dstar_lite.h"

namespace dmiasim {
namespace {

struct Scene {
  Lattice lat;     // after the change
  Lattice before;  // before it (D* Lite's previous search ran on it)
  CostModel cost;
  Cell start{4, 4}, goal{251, 251};
  Cell block;      // the centre of the 3 x 3 block dropped on the optimal path
  Path memory;
  DangerInfo danger;
  double f_star = 0.0;
};

constexpr int kChanges = 8;

// The same scenes for every benchmark; map_seed picks the random obstacles, `place` (0..kChanges-1)
// where along the optimal path the 3 x 3 block lands.
Scene make_scene(std::uint64_t map_seed, int place, int side = 256) {
  for (;; ++map_seed) {
    Scene s;
    s.lat = Lattice(side, side, 1.0);
    s.goal = {side - 5, side - 5};
    Rng rng(map_seed, "bench.map");
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        const Cell c{x, y};
        if (c != s.start && c != s.goal && rng.bernoulli(0.15)) s.lat.set_static(c, true);
      }
    }
    const PlanResult before = plan_exact(s.lat, s.cost, s.start, s.goal);
    if (!has_path(before.status)) continue;
    s.memory = before.path;
    s.before = s.lat;
    const Cell mid = s.memory[s.memory.size() * static_cast<std::size_t>(place + 1) / (kChanges + 1)];
    s.block = mid;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) s.lat.set_static({mid.x + dx, mid.y + dy}, true);
    }
    s.danger.radius = DmiaParams{}.danger_radius;
    for (std::size_t k = 1; k < s.memory.size(); ++k) {
      if (s.lat.occupied(s.memory[k])) {
        s.danger.points.push_back(s.memory[k]);
        s.danger.path_indices.push_back(static_cast<int>(k));
      }
    }
    const PlanResult after = plan_exact(s.lat, s.cost, s.start, s.goal);
    if (!has_path(after.status)) continue;
    s.f_star = after.cost.total;
    return s;
  }
}

const Scene& scene(int place, int side = 256) {
  static std::map<int, std::vector<Scene>> by_side;
  std::vector<Scene>& scenes = by_side[side];
  if (scenes.empty()) {
    for (int k = 0; k < kChanges; ++k) scenes.push_back(make_scene(1, k, side));
  }
  return scenes[static_cast<std::size_t>(place % kChanges)];
}

// Per benchmark, over all its repetitions (one replan each): Google Benchmark aggregates counters
// per repetition, so an infeasible replan (no F/F*) would enter its F/F* mean as 0. This table,
// printed at exit, gives F/F* over the feasible replans only, beside the infeasible count.
struct Totals {
  std::vector<double> ratios, evaluations;
  int runs = 0, infeasible = 0, fallbacks = 0;
  long searches = 0;
};
struct TotalsTable {
  std::map<std::string, Totals> rows;
  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  ~TotalsTable() {
    std::printf("\nplanner        replans  infeasible  F/F* mean  F/F* median  evaluations median  fallbacks  searches\n");
    for (const auto& [name, t] : rows) {
      double mean = 0.0;
      for (const double r : t.ratios) mean += r / double(std::max<std::size_t>(1, t.ratios.size()));
      std::printf("%-14s %7d  %10d  %9.4f  %11.4f  %18.1f  %9d  %8ld\n", name.c_str(), t.runs, t.infeasible, mean,
                  median(t.ratios), median(t.evaluations), t.fallbacks, t.searches);
    }
  }
};
TotalsTable& totals() {
  static TotalsTable table;
  return table;
}

template <class PlannerT, class ParamsT>
void replan(benchmark::State& state, int side = 256) {
  static std::uint64_t seed = 0;  // a new seed and the next place per repetition
  const Scene& s = scene(static_cast<int>(seed % kChanges), side);
  PlanRequest req;
  req.lattice = &s.lat;
  req.cost = &s.cost;
  req.start = s.start;
  req.goal = s.goal;
  req.memory = &s.memory;
  req.danger = s.danger;
  double ratio_sum = 0.0, gens = 0.0, fallbacks = 0.0, radius = 0.0, evals = 0.0, searches = 0.0;
  long n = 0, feasible = 0, infeasible = 0;
  PlannerT planner(ParamsT{}, 1);
  for (auto _ : state) {
    state.PauseTiming();
    // A fresh stream per replan, and one untimed solve first: in a simulation the planner
    // persists, so its lattice-sized scratch buffers are already allocated at a replan.
    planner = PlannerT(ParamsT{}, ++seed);
    benchmark::DoNotOptimize(planner.solve(req).path.data());
    state.ResumeTiming();
    const PlanResult r = planner.solve(req);
    benchmark::DoNotOptimize(r.path.data());
    Totals& t = totals().rows[std::string(planner.name()) + (side == 256 ? "" : " " + std::to_string(side))];
    ++t.runs;
    t.evaluations.push_back(static_cast<double>(r.evaluations));
    t.fallbacks += r.global_fallback ? 1 : 0;
    t.searches += r.local_searches + r.exact_searches;
    if (r.status == PlanStatus::Infeasible) ++t.infeasible;
    if (has_path(r.status)) t.ratios.push_back(r.cost.total / s.f_star);
    if (has_path(r.status)) {
      ratio_sum += r.cost.total / s.f_star;
      ++feasible;
    } else if (r.status == PlanStatus::Infeasible) {
      ++infeasible;
    } else {
      state.SkipWithError("neither a path nor an infeasible antibody");
    }
    gens += r.generations;
    evals += static_cast<double>(r.evaluations);
    searches += static_cast<double>(r.local_searches + r.exact_searches);
    fallbacks += r.global_fallback ? 1 : 0;
    radius += r.radius_used;
    ++n;
  }
  state.counters["F/F*"] = feasible > 0 ? ratio_sum / double(feasible) : 0.0;
  state.counters["infeasible"] = static_cast<double>(infeasible);
  state.counters["evaluations"] = evals / double(n);
  state.counters["generations"] = gens / double(n);
  state.counters["fallbacks"] = fallbacks;
  state.counters["searches"] = searches / double(n);
  state.counters["R_used"] = radius / double(n);
}

void BM_DmiaReplan3x3(benchmark::State& state) { replan<DmiaPlanner, DmiaParams>(state); }
void BM_DmiaRepairReplan3x3(benchmark::State& state) { replan<DmiaRepairPlanner, DmiaParams>(state); }
void BM_AisReplan3x3(benchmark::State& state) { replan<AisPlanner, AisParams>(state); }
void BM_AStarExactReplan(benchmark::State& state) {
  const Scene& s = scene(kChanges / 2);
  for (auto _ : state) {
    const PlanResult r = plan_exact(s.lat, s.cost, s.start, s.goal);
    benchmark::DoNotOptimize(r.path.data());
  }
}

// The same local changes at 512 x 512: the hybrid's replan against D* Lite's repair of its own
// earlier search (the target: dmia-repair's median replan <= 2x D* Lite's). D* Lite plans on the
// lattice before the change (untimed), the 3 x 3 block is set on that same lattice (so D* Lite
// reads it from the change history, as in a simulation), and the replan after it is timed.
void BM_DmiaRepairReplan3x3_512(benchmark::State& state) { replan<DmiaRepairPlanner, DmiaParams>(state, 512); }
void BM_DStarLiteReplan3x3_512(benchmark::State& state) {
  static int next = 0;
  std::vector<double> ratios;
  for (auto _ : state) {
    state.PauseTiming();
    const Scene& s = scene(next++ % kChanges, 512);
    Lattice lat = s.before;
    DStarLitePlanner planner;
    PlanRequest req;
    req.lattice = &lat;
    req.cost = &s.cost;
    req.start = s.start;
    req.goal = s.goal;
    benchmark::DoNotOptimize(planner.solve(req).path.data());
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) lat.set_static({s.block.x + dx, s.block.y + dy}, true);
    }
    state.ResumeTiming();
    const PlanResult r = planner.solve(req);
    benchmark::DoNotOptimize(r.path.data());
    state.PauseTiming();
    if (!has_path(r.status)) state.SkipWithError("D* Lite found no path");
    Totals& t = totals().rows["dstar-lite 512"];
    ++t.runs;
    t.ratios.push_back(r.cost.total / s.f_star);
    state.ResumeTiming();
  }
}

// One replan per repetition, so the aggregates give the median replan time and mean F/F*.
BENCHMARK(BM_DmiaReplan3x3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(48)->ReportAggregatesOnly(true);
BENCHMARK(BM_DmiaRepairReplan3x3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(48)->ReportAggregatesOnly(true);
BENCHMARK(BM_AisReplan3x3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(48)->ReportAggregatesOnly(true);
BENCHMARK(BM_AStarExactReplan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DmiaRepairReplan3x3_512)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(24)->ReportAggregatesOnly(true);
BENCHMARK(BM_DStarLiteReplan3x3_512)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(24)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
