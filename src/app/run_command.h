// `dmiasim run SCENARIO.yaml ...`: load, compile, simulate, write the outputs, check expectations.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CLI {
class App;
class Validator;
}

namespace dmiasim {

struct RunOptions {
  std::string scenario;
  std::string out_dir;  ///< empty: out/<scenario name>
  bool force = false;
  std::string planner;  ///< empty: the scenario's
  std::optional<std::uint64_t> seed;
  std::optional<long> max_steps;
  std::string frames;  ///< empty: the scenario's output.frames
  std::optional<long> frame_width_px;   ///< --frame-width: output.frame_width_px (and pixels_per_cell 0)
  std::optional<long> pixels_per_cell;  ///< --pixels-per-cell: output.pixels_per_cell
  bool dump_lattice = false;
  bool check = false;
  bool quiet = false;
  std::vector<std::string> sets;  ///< extra key.path=value overrides
};

/// Runs one scenario; returns the process exit code (kExitOk, kExitCheckFailed, kExitBadInput,
/// kExitInternal). Messages go to stdout (results) and stderr (errors).
int run_scenario(const RunOptions& options);

/// A CLI11 check for integer options: digits only (no sign, no spaces), so "-1" is refused
/// instead of wrapping to 2^64 - 1 in an unsigned option. Used by every subcommand.
CLI::Validator whole_number_validator();

/// Adds the `run` subcommand to `app`; when it is chosen, `action` is set to run it.
void add_run_command(CLI::App& app, std::function<int()>& action);

}  // namespace dmiasim
