#include "app/compare_command.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "core/interrupt.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/outputs.h"
#include "study/compare_report.h"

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
    co.jobs = o.jobs;
    co.equal_evaluations = o.equal_evaluations;
    if (o.evaluation_axis == "per-event") {
      co.evaluation_axis = EvaluationAxis::PerEvent;
    } else if (o.evaluation_axis == "per-run") {
      co.evaluation_axis = EvaluationAxis::PerRun;
    } else {
      throw InputError({}, "--equal-evaluations", "unknown axis '" + o.evaluation_axis + "'",
                       "use --equal-evaluations (per event), --equal-evaluations=per-event or --equal-evaluations=per-run");
    }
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
    // The output folder is checked, made and written to before hours of runs: a destination
    // that is refused (an existing file or folder) is bad input, one that cannot be created or
    // written is an I/O error; either way no run starts.
    const std::string name = load_scenario_file_with_planners(co.scenario, co.sets).name;
    const std::string wanted = o.out_dir.empty() ? default_compare_dir(name) : o.out_dir;
    try {
      (void)checked_output_dir(wanted, o.force, "compare.json");
    } catch (const OutputError& e) {
      err << "dmiasim compare: " << e.what() << "\n";
      return kExitBadInput;
    }
    std::unique_ptr<CompareOutput> output;
    try {
      output = std::make_unique<CompareOutput>(wanted, o.force);
    } catch (const OutputError& e) {
      err << "dmiasim compare: " << e.what() << "; nothing was run\n";
      return kExitInternal;
    }
    const std::string dir = output->dir();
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
    // From here SIGINT/SIGTERM stop the running simulation at its next step; the finished runs
    // are written, marked partial.
    install_interrupt_handlers();
    const CompareResult res = run_compare(co);
    output->publish(res);
    out << compare_table(res) << "output in " << display_name(dir) << "\n";
    out.flush();
    if (res.partial && interrupt_requested()) {
      const int sig = interrupt_signal();
      err << "\ndmiasim compare: interrupted by " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ": "
          << res.runs.size() << " of " << res.planned_runs << " runs finished and written to " << display_name(dir)
          << " marked partial (compare.json \"partial\": true); the run in progress was dropped\n";
      return interrupt_exit_code();
    }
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
                "Cap ais, at each event, by the wall time dmia used at the same event of the same seed (never "
                "below 1 ms); ais keeps its own g* and widening (paper, Table 1)");
  cmd->add_option("--equal-evaluations", opts->evaluation_axis,
                  "Cap ais by the affinity evaluations dmia used on the same seed (the primary fairness axis): "
                  "per-event (the default when no value is given): event i gets dmia's count at event i; per-run: "
                  "the run gets dmia's total as a pool, each event what is left. Never below one generation "
                  "(planner.ais.clones + 1); ais keeps its own g* and widening")
      ->expected(0, 1)
      ->default_str("per-event")
      ->each([opts](const std::string&) { opts->equal_evaluations = true; });
  cmd->add_option("--out", opts->out_dir, "Output folder (default out/compare-<scenario name>)");
  cmd->add_flag("--force", opts->force, "Replace the output folder if it exists");
  cmd->add_option("--set", opts->sets, "Override any scenario key for every run: KEY.PATH=VALUE (repeatable)");
  cmd->add_option("-j,--jobs", opts->jobs,
                  "Seeds side by side on this many threads, 1 to 1024 (default 1); compare.json is the same apart "
                  "from wall times (the *_ms keys)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress on stderr");
  cmd->callback([opts, &action] { action = [opts] { return run_compare_command(*opts, std::cout, std::cerr); }; });
}

}  // namespace dmiasim
