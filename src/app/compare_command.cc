#include "app/compare_command.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/compare.h"
#include "sim/outputs.h"

namespace dmiasim {

int run_compare_command(const CompareCommandOptions& o, std::ostream& out, std::ostream& err) {
  CompareOptions co;
  try {
    co.scenario = o.scenario;
    if (o.planners.empty()) {
      co.planners = planner_names();
    } else {
      co.planners = parse_planner_list(o.planners);
    }
    co.seeds = parse_seeds(o.seeds);
    co.equal_time = o.equal_time;
    co.equal_evaluations = o.equal_evaluations;
    for (const std::string& kv : o.sets) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw InputError({}, "--set", "'" + kv + "' is not KEY.PATH=VALUE", "e.g. --set planner.dmia.danger_radius=2");
      }
      co.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
  } catch (const InputError& e) {
    err << "dmiasim compare: " << e.what() << "\n";
    return kExitBadInput;
  }

  try {
    // The output folder is checked before hours of runs, and again when it is written.
    const std::string name = load_scenario_file(co.scenario, co.sets).name;
    std::string dir;
    try {
      dir = checked_output_dir(o.out_dir.empty() ? default_compare_dir(name) : o.out_dir, o.force, "compare.json");
    } catch (const OutputError& e) {
      err << "dmiasim compare: " << e.what() << "\n";
      return kExitBadInput;
    }
    if (!o.quiet) {
      // On a terminal one line redrawn in place; in a log or a pipe one line per finished run.
      const bool tty = &err == &std::cerr && ::isatty(STDERR_FILENO) != 0;
      co.progress = [&err, tty](std::size_t done, std::size_t total) {
        if (tty) {
          err << "\rdmiasim compare: run " << done << "/" << total << (done == total ? "\n" : "") << std::flush;
        } else {
          err << "dmiasim compare: run " << done << "/" << total << "\n" << std::flush;
        }
      };
    }
    const CompareResult res = run_compare(co);
    write_compare(res, dir, o.force);
    out << compare_table(res) << "output in " << display_name(dir) << "\n";
    out.flush();
    // A run that a planner's exception (or the physics) ended is no result: the tables are
    // written (they count it as not reached), but the command fails and says which runs.
    int failed = 0;
    for (const CompareRun& r : res.runs) {
      if (r.outcome != "planner_error" && r.outcome != "error") continue;
      ++failed;
      err << "dmiasim compare: " << r.planner << ", seed " << r.seed << ": " << r.outcome << ": " << r.error << "\n";
    }
    if (failed > 0) {
      err << "dmiasim compare: " << failed << " of " << res.runs.size() << (res.runs.size() == 1 ? " run" : " runs")
          << " ended with an error; the tables in " << display_name(dir) << " count them as not reached\n";
      return kExitInternal;
    }
    return kExitOk;
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& e) {
    err << "dmiasim compare: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    err << "dmiasim compare: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

void add_compare_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<CompareCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Run several planners over several seeds on one scenario and tabulate them (paper Table 1)");
  cmd->add_option("scenario", opts->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("--planners", opts->planners, "Comma-separated planners (default: every built planner)");
  cmd->add_option("--seeds", opts->seeds, "Seeds: 1-20, 1,3,5 or 7 (default 1-20)");
  cmd->add_flag("--equal-time", opts->equal_time,
                "Give ais, at each event, the wall time dmia used at the same event of the same seed; "
                "ais's stall rule is switched off so it uses the whole budget (paper, Table 1)");
  cmd->add_flag("--equal-evaluations", opts->equal_evaluations,
                "Give ais, at each event, the affinity evaluations dmia used at the same event of the same seed "
                "(termination.max_evaluations; stall rule and generation cap off): the primary fairness axis");
  cmd->add_option("--out", opts->out_dir, "Output folder (default out/compare-<scenario name>)");
  cmd->add_flag("--force", opts->force, "Replace the output folder if it exists");
  cmd->add_option("--set", opts->sets, "Override any scenario key for every run: KEY.PATH=VALUE (repeatable)");
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress on stderr");
  cmd->callback([opts, &action] { action = [opts] { return run_compare_command(*opts, std::cout, std::cerr); }; });
}

}  // namespace dmiasim
