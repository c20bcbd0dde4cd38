// DMIA-PP replan after a local change, against AIS-PP on the same problem: a 256 x 256 lattice
// with ~15% random static obstacles, the optimal path as memory cell, then a 3 x 3 obstacle
// dropped on its middle (the target: DMIA-PP median replan <= 5 ms).
// Counters: F/F* of the result, generations, global fallbacks, the radius finally used.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"
#include "planner/clonal/ais.h"
#include "planner/clonal/dmia.h"

namespace dmiasim {
namespace {

struct Scene {
  Lattice lat;
  CostModel cost;
  Cell start{4, 4}, goal{251, 251};
  Path memory;
  DangerInfo danger;
  double f_star = 0.0;
};

// The same scene for every benchmark; map_seed picks the random obstacles.
Scene make_scene(std::uint64_t map_seed) {
  for (;; ++map_seed) {
    Scene s;
    s.lat = Lattice(256, 256, 1.0);
    Rng rng(map_seed, "bench.map");
    for (int y = 0; y < 256; ++y) {
      for (int x = 0; x < 256; ++x) {
        const Cell c{x, y};
        if (c != s.start && c != s.goal && rng.bernoulli(0.15)) s.lat.set_static(c, true);
      }
    }
    const PlanResult before = plan_exact(s.lat, s.cost, s.start, s.goal);
    if (!has_path(before.status)) continue;
    s.memory = before.path;
    const Cell mid = s.memory[s.memory.size() / 2];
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

const Scene& scene() {
  static const Scene s = make_scene(1);
  return s;
}

template <class PlannerT, class ParamsT>
void replan(benchmark::State& state) {
  const Scene& s = scene();
  PlanRequest req;
  req.lattice = &s.lat;
  req.cost = &s.cost;
  req.start = s.start;
  req.goal = s.goal;
  req.memory = &s.memory;
  req.danger = s.danger;
  static std::uint64_t seed = 0;  // a new seed per repetition
  double ratio_sum = 0.0, gens = 0.0, fallbacks = 0.0, radius = 0.0;
  long n = 0;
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
    if (!has_path(r.status)) state.SkipWithError("no path");
    ratio_sum += r.cost.total / s.f_star;
    gens += r.generations;
    fallbacks += r.global_fallback ? 1 : 0;
    radius += r.radius_used;
    ++n;
  }
  state.counters["F/F*"] = ratio_sum / double(n);
  state.counters["generations"] = gens / double(n);
  state.counters["fallbacks"] = fallbacks;
  state.counters["R_used"] = radius / double(n);
}

void BM_DmiaReplan3x3(benchmark::State& state) { replan<DmiaPlanner, DmiaParams>(state); }
void BM_AisReplan3x3(benchmark::State& state) { replan<AisPlanner, AisParams>(state); }
void BM_AStarExactReplan(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) {
    const PlanResult r = plan_exact(s.lat, s.cost, s.start, s.goal);
    benchmark::DoNotOptimize(r.path.data());
  }
}

// One replan per repetition, so the aggregates give the median replan time and mean F/F*.
BENCHMARK(BM_DmiaReplan3x3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(41)->ReportAggregatesOnly(true);
BENCHMARK(BM_AisReplan3x3)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(21)->ReportAggregatesOnly(true);
BENCHMARK(BM_AStarExactReplan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
