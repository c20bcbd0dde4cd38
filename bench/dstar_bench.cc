// D* Lite incremental replanning against A* from scratch, on a 512x512 lattice (20% random static
// obstacles, seeded; or open), 8-connected, all weights 1. Each iteration is one step of a run:
// the robot walks 2 cells along its current path, the 3x3 block dropped two replans ago is lifted,
// a new 3x3 block lands on the path 8 cells ahead of the robot, and both planners replan on the
// same lattice. The reported time is D* Lite's replan (wall); the counters give both medians, in
// wall time and in thread CPU time (steadier when the machine is shared).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <deque>
#include <vector>

#include "core/rng.h"
#include "lattice/lattice.h"
#include "planner/astar/astar.h"
#include "planner/dstar_lite/dstar_lite.h"

namespace dmiasim {
namespace {

constexpr int kSide = 512;
constexpr int kStepsPerReplan = 2;  // cells the robot moves between replans
constexpr int kBlockAhead = 8;      // path index (from the robot) of the new block's centre
constexpr int kLiveBlocks = 2;      // blocks present at once; the oldest is lifted
const Cell kStart{8, 8};
const Cell kGoal{kSide - 9, kSide - 9};

Lattice make_lattice(bool random_obstacles) {
  Lattice lat(kSide, kSide, 1.0);
  if (random_obstacles) {
    Rng rng(42, "bench.dstar.map");
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        if (rng.bernoulli(0.2)) lat.set_static({x, y}, true);
      }
    }
  }
  for (Cell c : {kStart, kGoal}) {  // keep start and goal in the open
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) lat.set_static({c.x + dx, c.y + dy}, false);
    }
  }
  return lat;
}

// This thread's CPU time in ms: on a shared, loaded machine it leaves out the time spent descheduled.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

PlanRequest request(const Lattice& lat, const CostModel& m, Cell start) {
  return {.lattice = &lat, .cost = &m, .start = start, .goal = kGoal};
}

void BM_LocalChangeReplan(benchmark::State& state) {
  const bool random_obstacles = state.range(0) != 0;
  const Lattice initial = make_lattice(random_obstacles);
  CostModel m;  // 8-connected, unit metric, all weights 1
  m.connectivity = Connectivity::Eight;
  m.weights = {1.0, 1.0, 1.0};

  Lattice lat = initial;
  DStarLitePlanner dstar;
  AStarPlanner astar;
  Cell robot = kStart;
  PlanResult current = dstar.solve(request(lat, m, robot));
  std::deque<std::vector<Cell>> blocks;  // cells each live block made occupied
  std::vector<double> dstar_ms, astar_ms, dstar_cpu_ms, astar_cpu_ms;  // wall and thread-CPU times
  double dstar_expansions = 0, astar_expansions = 0;
  long restarts = 0;

  for (auto _ : state) {
    // The run: when the robot is about to arrive (or is stuck), start a fresh run (untimed).
    if (!has_path(current.status) || current.path.size() < static_cast<std::size_t>(kBlockAhead + kStepsPerReplan + 4)) {
      lat = initial;
      blocks.clear();
      robot = kStart;
      dstar.reset();
      current = dstar.solve(request(lat, m, robot));
      ++restarts;
    }
    robot = current.path[kStepsPerReplan];
    const std::size_t ahead = static_cast<std::size_t>(kStepsPerReplan + kBlockAhead);
    const Cell centre = current.path[ahead];
    if (static_cast<int>(blocks.size()) >= kLiveBlocks) {
      for (Cell c : blocks.front()) lat.set_static(c, false);
      blocks.pop_front();
    }
    std::vector<Cell> placed;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell c{centre.x + dx, centre.y + dy};
        if (!lat.inside(c) || lat.occupied(c) || c == robot || c == kGoal) continue;
        lat.set_static(c, true);
        placed.push_back(c);
      }
    }
    blocks.push_back(std::move(placed));

    const Stopwatch d_clock;
    const double d_cpu0 = thread_cpu_ms();
    PlanResult d = dstar.solve(request(lat, m, robot));
    const double d_cpu = thread_cpu_ms() - d_cpu0;
    const double d_ms = d_clock.elapsed_ms();
    const Stopwatch a_clock;
    const double a_cpu0 = thread_cpu_ms();
    const PlanResult a = astar.solve(request(lat, m, robot));
    const double a_cpu = thread_cpu_ms() - a_cpu0;
    const double a_ms = a_clock.elapsed_ms();
    benchmark::DoNotOptimize(a.cost.total);

    if (d.status != a.status || (has_path(d.status) && std::abs(d.cost.total - a.cost.total) > 1e-9)) {
      state.SkipWithError("D* Lite and A* disagree");
      break;
    }
    state.SetIterationTime(d_ms * 1e-3);
    dstar_ms.push_back(d_ms);
    astar_ms.push_back(a_ms);
    dstar_cpu_ms.push_back(d_cpu);
    astar_cpu_ms.push_back(a_cpu);
    dstar_expansions += static_cast<double>(d.iterations);
    astar_expansions += static_cast<double>(a.iterations);
    current = std::move(d);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, dstar_ms.size()));
  const double dm = median(dstar_ms), am = median(astar_ms);
  const double dc = median(dstar_cpu_ms), ac = median(astar_cpu_ms);
  state.counters["dstar_median_ms"] = dm;
  state.counters["astar_median_ms"] = am;
  state.counters["speedup"] = dm > 0 ? am / dm : 0.0;
  state.counters["dstar_cpu_median_ms"] = dc;
  state.counters["astar_cpu_median_ms"] = ac;
  state.counters["cpu_speedup"] = dc > 0 ? ac / dc : 0.0;
  state.counters["dstar_expansions"] = dstar_expansions / n;
  state.counters["astar_expansions"] = astar_expansions / n;
  state.counters["runs"] = static_cast<double>(restarts + 1);
}

BENCHMARK(BM_LocalChangeReplan)
    ->ArgName("random20")
    ->Arg(1)
    ->Arg(0)
    ->Iterations(120)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dmiasim

BENCHMARK_MAIN();
