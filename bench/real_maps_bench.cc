// nav2's depot and warehouse maps with a robot of nav2's size (radius 0.25 m): the cost of the
// configuration space (the static dilation when the lattice is built) and whole runs of the
// scenarios/examples/*-aisles.yaml scenarios (boxes and a crawler in the aisles, frames off) with
// the exact planners. The maps come from DMIASIM_ROS_MAPS_DIR, else ../shared/data/ros-maps
// beside the repository; each benchmark skips with a message when its map is absent.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "lattice/lattice.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "scenario/rosmap.h"
#include "sim/simulation.h"

namespace {

using namespace dmiasim;
namespace fs = std::filesystem;

const char* const kMaps[] = {"depot", "warehouse"};
const char* const kPlanners[] = {"astar", "dstar-lite", "dmia-repair"};

fs::path map_yaml(const char* name) {
  const char* env = std::getenv("DMIASIM_ROS_MAPS_DIR");
  const fs::path dir = env != nullptr && *env ? fs::path(env) : fs::path(DMIASIM_SOURCE_DIR) / ".." / "shared" / "data" / "ros-maps";
  return dir / (std::string(name) + ".yaml");
}

// Building the planning lattice of a map: its static cells, then the 0.25 m footprint.
void BM_FootprintLattice(benchmark::State& st) {
  const fs::path yaml = map_yaml(kMaps[st.range(0)]);
  if (!fs::exists(yaml)) {
    st.SkipWithError((yaml.string() + " not found (set DMIASIM_ROS_MAPS_DIR)").c_str());
    return;
  }
  RosMapYaml info;
  const GridMap g = load_ros_map(yaml.string(), yaml.string(), &info);
  std::size_t occupied = 0;
  for (auto _ : st) {
    Lattice lat(g.width, g.height, info.resolution_m);
    for (int i = 0; i < lat.size(); ++i)
      if (g.blocked[static_cast<std::size_t>(i)] != 0) lat.set_static(lat.cell(i), true);
    lat.set_footprint(0.25);
    occupied = static_cast<std::size_t>(std::count(lat.occupancy().begin(), lat.occupancy().end(), 1));
    benchmark::DoNotOptimize(occupied);
  }
  st.SetLabel(kMaps[st.range(0)]);
  st.counters["cells"] = static_cast<double>(g.width) * g.height;
  st.counters["occupied_cells"] = static_cast<double>(occupied);
}
BENCHMARK(BM_FootprintLattice)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

// A whole run of <map>-aisles.yaml (frames off), from the loaded model to the last step.
void BM_RealMapRun(benchmark::State& st) {
  const char* map = kMaps[st.range(0)];
  const char* planner = kPlanners[st.range(1)];
  const fs::path yaml = map_yaml(map);
  if (!fs::exists(yaml)) {
    st.SkipWithError((yaml.string() + " not found (set DMIASIM_ROS_MAPS_DIR)").c_str());
    return;
  }
  const fs::path scenario = fs::path(DMIASIM_SOURCE_DIR) / "scenarios" / "examples" / (std::string(map) + "-aisles.yaml");
  const Model model = compile(load_scenario_file(
      scenario.string(), {{"map.ros", fs::absolute(yaml).string()}, {"planner.algorithm", planner}, {"output.frames", "none"}}));
  long steps = 0, replans = 0, collisions = 0;
  bool reached = true;
  for (auto _ : st) {
    Simulation sim(model, make_scenario_planner(model));
    sim.keep_events(false);
    sim.run();
    steps = sim.state().step;
    replans = sim.state().replans;
    collisions = sim.state().collisions_total;
    reached = reached && sim.state().outcome == Outcome::Reached;
  }
  if (!reached) st.SkipWithError("the run did not reach the goal");
  st.SetLabel(std::string(map) + " " + planner);
  st.counters["steps"] = static_cast<double>(steps);
  st.counters["replans"] = static_cast<double>(replans);
  st.counters["collisions"] = static_cast<double>(collisions);
  st.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealMapRun)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
