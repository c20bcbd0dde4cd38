#include "app/report_command.h"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "core/error.h"
#include "sweep/report.h"
#include "sweep/results.h"

namespace dmiasim {
namespace {
namespace fs = std::filesystem;

bool write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  return !ec;
}

}  // namespace

int run_report_command(const ReportCommandOptions& o, std::ostream& out, std::ostream& err) {
  if (o.dirs.empty()) {
    err << "dmiasim report: give at least one sweep folder\n";
    return kExitBadInput;
  }
  // A folder without results is a wrong argument (exit 2), not an I/O failure.
  for (const std::string& d : o.dirs) {
    std::error_code ec;
    const fs::path p = fs::is_directory(d, ec) ? fs::path(d) / "results.jsonl" : fs::path(d);
    if (!fs::is_regular_file(p, ec)) {
      err << "dmiasim report: " << p.string() << ": no results file; give sweep folders (dmiasim sweep --out DIR) "
          << "or results.jsonl files\n";
      return kExitBadInput;
    }
  }
  MergedResults merged;
  try {
    merged = merge_results(o.dirs);
  } catch (const SweepIoError& e) {
    err << "dmiasim report: " << e.what() << "\n";
    return kExitInternal;
  } catch (const InputError& e) {  // runs of different scenarios under one run id
    err << "dmiasim report: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const std::string& w : merged.warnings) err << "dmiasim report: " << w << "\n";
  if (merged.records.empty()) {
    err << "dmiasim report: no finished runs in " << o.dirs.front() << (o.dirs.size() > 1 ? " and the others" : "") << "\n";
    return kExitBadInput;
  }
  const std::vector<ReportRow> rows = group_results(merged.records);
  const std::string markdown = report_markdown(rows, param_keys(merged.records));
  const std::string prefix = o.out_prefix.empty() ? (fs::path(o.dirs.front()) / "report").string() : o.out_prefix;
  std::error_code ec;
  const fs::path parent = fs::path(prefix).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (!write_text(prefix + ".csv", report_csv(merged.records)) || !write_text(prefix + ".md", markdown)) {
    err << "dmiasim report: cannot write " << prefix << ".csv / .md\n";
    return kExitInternal;
  }
  out << markdown;
  out << "\n" << merged.records.size() << (merged.records.size() == 1 ? " run in " : " runs in ") << rows.size()
      << (rows.size() == 1 ? " combination" : " combinations");
  if (merged.duplicates > 0) {
    out << " (" << merged.duplicates << (merged.duplicates == 1 ? " duplicate run id dropped)" : " duplicate run ids dropped)");
  }
  out << "; wrote " << prefix << ".csv and " << prefix << ".md\n";
  return kExitOk;
}

void add_report_command(CLI::App& app, std::function<int()>& action) {
  auto opts = std::make_shared<ReportCommandOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Merge sweep folders into a per-run CSV and a Markdown table of means with 95% CIs");
  cmd->add_option("dirs", opts->dirs, "Sweep folders (or results.jsonl files); run ids seen twice count once")->required();
  cmd->add_option("--out", opts->out_prefix, "Write PREFIX.csv and PREFIX.md (default <first DIR>/report)");
  cmd->footer("Exit codes: 0 ok, 2 a folder without results.jsonl or no finished runs, 3 a read or write error.");
  cmd->callback([opts, &action] { action = [opts] { return run_report_command(*opts, std::cout, std::cerr); }; });
}

}  // namespace dmiasim
