// The simulation loop without planning and without frames: a 64 x 64 lattice, 10 kinematic
// movers that never touch the robot's path (so only the initial plan runs). Reports steps/s.
#include <benchmark/benchmark.h>

#include <memory>

#include "model/model.h"
#include "sim/scenes.h"
#include "sim/simulation.h"

namespace {

using namespace dmiasim;

void BM_SimStep(benchmark::State& st) {
  MoversSceneDef d;
  d.width = 64;
  d.height = 64;
  d.movers = static_cast<int>(st.range(0));
  d.robot_speed_mps = 0.01;  // crawls: the run never ends inside the benchmark
  d.max_steps = 1L << 40;
  const Model model = compile(movers_scene(d));
  auto sim = std::make_unique<Simulation>(model, make_scenario_planner(model));
  sim->start();
  for (auto _ : st) {
    if (!sim->step()) {
      st.PauseTiming();
      sim = std::make_unique<Simulation>(model, make_scenario_planner(model));
      sim->start();
      st.ResumeTiming();
    }
  }
  if (sim->state().replans != 0) st.SkipWithError("a mover triggered a replan");
  st.SetItemsProcessed(st.iterations());
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimStep)->Arg(10)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
