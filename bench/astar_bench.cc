// Exact A* on a 512x512 lattice with 20% random static obstacles (seeded), 8-connected, between
// random far-apart connected start/goal pairs. One repetition = one query; the median over the
// repetitions is the median query time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"

namespace dmiasim {
namespace {

constexpr int kSide = 512;
constexpr int kPairs = 31;

struct Problem {
  Lattice lattice;
  std::vector<std::pair<Cell, Cell>> pairs;
};

// 8-connected components under the no-corner-cutting rule (the same for every weight).
std::vector<int> components(const Lattice& lat) {
  std::vector<int> comp(static_cast<std::size_t>(lat.size()), -1);
  CostModel m;
  std::vector<int> stack;
  int next = 0;
  for (int i = 0; i < lat.size(); ++i) {
    if (lat.occupied(i) || comp[i] >= 0) continue;
    comp[i] = next;
    stack.push_back(i);
    while (!stack.empty()) {
      const Cell a = lat.cell(stack.back());
      stack.pop_back();
      for (int d = 0; d < 8; ++d) {
        const Cell b{a.x + kDirX[d], a.y + kDirY[d]};
        if (move_allowed(m, lat, a, b) && comp[lat.index(b)] < 0) {
          comp[lat.index(b)] = next;
          stack.push_back(lat.index(b));
        }
      }
    }
    ++next;
  }
  return comp;
}

const Problem& problem() {
  static const Problem p = [] {
    Problem out;
    out.lattice = Lattice(kSide, kSide, 1.0);
    Rng rng(1, "bench.astar.map");
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        if (rng.bernoulli(0.2)) out.lattice.set_static({x, y}, true);
      }
    }
    const std::vector<int> comp = components(out.lattice);
    Rng pick(1, "bench.astar.pairs");
    while (static_cast<int>(out.pairs.size()) < kPairs) {
      const Cell a{pick.uniform_int(0, kSide - 1), pick.uniform_int(0, kSide - 1)};
      const Cell b{pick.uniform_int(0, kSide - 1), pick.uniform_int(0, kSide - 1)};
      if (out.lattice.occupied(a) || out.lattice.occupied(b)) continue;
      if (comp[out.lattice.index(a)] != comp[out.lattice.index(b)]) continue;
      if (std::hypot(a.x - b.x, a.y - b.y) < 0.6 * kSide) continue;  // far apart
      out.pairs.push_back({a, b});
    }
    return out;
  }();
  return p;
}

void run_queries(benchmark::State& state, const CostModel& cost) {
  const Problem& p = problem();
  static AStarPlanner planner;  // buffers sized once, reused as in a simulation
  static int next = 0;
  PlanRequest req;
  req.lattice = &p.lattice;
  req.cost = &cost;
  long expansions = 0;
  double f = 0;
  for (auto _ : state) {
    const auto& [s, g] = p.pairs[static_cast<std::size_t>(next++ % kPairs)];
    req.start = s;
    req.goal = g;
    const PlanResult r = planner.solve(req);
    if (r.status != PlanStatus::Exact) state.SkipWithError("no path on a connected pair");
    expansions += r.iterations;
    f = r.cost.total;
    benchmark::DoNotOptimize(r.path.data());
  }
  state.counters["expansions"] = static_cast<double>(expansions) / static_cast<double>(state.iterations());
  state.counters["F"] = f;
}

// The paper's cost: unit moves, turn and clearance weighted 1.
void BM_AStar512_UnitAllWeights(benchmark::State& state) {
  CostModel cost;
  cost.metric = Metric::Unit;
  cost.weights = {1.0, 1.0, 1.0};
  run_queries(state, cost);
}

// Shortest octile distance only (the MovingAI setting).
void BM_AStar512_OctileDistanceOnly(benchmark::State& state) {
  CostModel cost;
  cost.metric = Metric::Octile;
  cost.weights = {1.0, 0.0, 0.0};
  run_queries(state, cost);
}

BENCHMARK(BM_AStar512_UnitAllWeights)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(kPairs)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_AStar512_OctileDistanceOnly)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(kPairs)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
