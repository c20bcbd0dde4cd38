// `dmiasim report DIR... [--out PREFIX]`: merge sweep folders, one CSV row per run and a Markdown
// table of means with 95% confidence intervals per parameter combination (sweep/report.h).
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace dmiasim {

struct ReportCommandOptions {
  std::vector<std::string> dirs;
  std::string out_prefix;  ///< empty: <first DIR>/report
};

/// Writes PREFIX.csv and PREFIX.md and prints the table; returns kExitOk, kExitBadInput (a
/// folder without results.jsonl, or no finished runs at all) or kExitInternal (a file that
/// cannot be read or written).
int run_report_command(const ReportCommandOptions& options, std::ostream& out, std::ostream& err);

/// Adds the `report` subcommand to `app`; when it is chosen, `action` is set to run it.
void add_report_command(CLI::App& app, std::function<int()>& action);

}  // namespace dmiasim
