// Loads a scenario, simulates it with the planner it names and scores the executed path with the
// cost model: the public API of the installed package, used from outside the source tree.
#include <cstdio>
#include <exception>

#include "core/error.h"
#include "cost/cost.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"
#include "study/stats.h"
#include "sweep/grid.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCENARIO.yaml\n");
    return 2;
  }
  try {
    const dmiasim::Model model = dmiasim::compile(dmiasim::load_scenario_file(argv[1]));
    dmiasim::Simulation sim(model, dmiasim::make_scenario_planner(model));
    sim.run();
    const auto& s = sim.state();
    // F of the last plan (the executed cells are streamed, not kept; their F is s.executed).
    const dmiasim::CostBreakdown f = dmiasim::evaluate(model.spec.cost, s.lattice, s.memory);
    const dmiasim::MeanCi ci = dmiasim::mean_ci95({f.total, s.executed.total});
    const auto runs = dmiasim::expand({dmiasim::parse_axis("planner.algorithm=dmia,ais")}, {1, 2, 3});
    std::printf("outcome %s steps %ld cells %zu F %.3f (sim %.3f, mean %.3f), a sweep of %zu runs\n",
                std::string(dmiasim::to_string(s.outcome)).c_str(), s.step, static_cast<std::size_t>(s.cells_entered), f.total,
                s.executed.total, ci.mean, runs.size());
    return s.outcome == dmiasim::Outcome::Reached ? 0 : 1;
  } catch (const dmiasim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  }
}
