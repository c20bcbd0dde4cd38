// dmiasim-bfs: dmiasim's own `run` and `compare` subcommands with one more planner, "bfs",
// registered before the command line is parsed. Everything else (options, outputs, exit codes)
// is dmiasim's.
#include <CLI/CLI.hpp>

#include <functional>
#include <iostream>
#include <memory>

#include "app/compare_command.h"
#include "app/run_command.h"
#include "bfs_planner.h"
#include "core/error.h"
#include "planner/factory.h"

int main(int argc, char** argv) {
  // One instance per run: the factory gets the scenario's planner section and the run's seed.
  dmiasim::register_planner("bfs", [](const dmiasim::PlannerSpec&, std::uint64_t) {
    return std::make_unique<BfsPlanner>();
  });

  CLI::App app{"dmiasim with the example planner 'bfs' registered"};
  app.require_subcommand(1);
  std::function<int()> action;
  dmiasim::add_run_command(app, action);      // dmiasim-bfs run SCENARIO --planner bfs ...
  dmiasim::add_compare_command(app, action);  // dmiasim-bfs compare SCENARIO --planners dmia,bfs ...
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? dmiasim::kExitOk : dmiasim::kExitBadInput;
  }
  return action ? action() : dmiasim::kExitBadInput;
}
