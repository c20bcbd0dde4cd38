// `dmiasim compare SCENARIO.yaml --planners ... --seeds ...`: every planner on every seed,
// closed loop, aggregated into the paper's Table 1 (the engine is study/compare.h).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace dmiasim {

struct CompareCommandOptions {
  std::string scenario;
  std::string planners;  ///< empty: every planner in planner_names()
  std::string seeds = "1-20";
  bool equal_time = false;
  bool equal_evaluations = false;
  std::string evaluation_axis = "per-event";  ///< with equal_evaluations: per-event | per-run
  std::string out_dir;  ///< empty: out/compare-<scenario name>
  bool force = false;
  bool quiet = false;   ///< no progress on stderr
  int jobs = 1;         ///< seeds side by side on this many threads
  std::vector<std::string> sets;  ///< key.path=value overrides for every run
};

/// Runs the comparison and writes its files; returns kExitOk, kExitBadInput, kExitInternal, or
/// 128 + the signal after SIGINT/SIGTERM (the finished runs written, marked partial).
int run_compare_command(const CompareCommandOptions& options, std::ostream& out, std::ostream& err);

/// Adds the `compare` subcommand to `app`; when it is chosen, `action` is set to run it.
void add_compare_command(CLI::App& app, std::function<int()>& action);

}  // namespace dmiasim
