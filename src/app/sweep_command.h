// `dmiasim sweep SCENARIO.yaml --set KEY=V1,V2 ... --seeds 1-20 --jobs N --out DIR`: a parameter
// sweep over worker threads, resumable, shardable across machines (the engine is sweep/sweep.h).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace dmiasim {

struct SweepCommandOptions {
  std::string scenario;
  std::vector<std::string> sets;  ///< KEY.PATH=V1,V2,...
  std::string seeds;              ///< empty: the scenario's seed
  unsigned jobs = 0;              ///< 0: one per hardware thread
  std::string out_dir;
  std::string shard;              ///< K/N
  std::string frames;             ///< none | events | every (default none)
  bool keep_runs = false;
  bool check = false;
  bool fsync = false;
  bool quiet = false;
};

/// Runs the sweep; returns kExitOk, kExitCheckFailed, kExitBadInput or kExitInternal.
int run_sweep_command(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

/// Adds the `sweep` subcommand to `app`; when it is chosen, `action` is set to run it.
void add_sweep_command(CLI::App& app, std::function<int()>& action);

}  // namespace dmiasim
