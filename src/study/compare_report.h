// The files and tables of a comparison (study/compare.h): compare.json, compare.csv,
// compare-phases.csv, compare-pairs.csv, compare.md, the table on stdout, and the output folder
// that receives them.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "study/compare.h"

namespace dmiasim {

/// compare.json: {"scenario", "settings", "rows": {planner: row}, "runs": [...]}. The only fields
/// that vary between identical invocations are the wall-time ones (`*_ms`).
nlohmann::json compare_json(const CompareResult& result);
/// compare.csv: a header and one line per planner.
std::string compare_csv(const CompareResult& result);
/// compare-phases.csv: Table 1 per planner and phase (first, replans, executed).
std::string compare_phases_csv(const CompareResult& result);
/// compare.md: the settings and the table in Markdown.
std::string compare_markdown(const CompareResult& result);
/// The fixed-width table printed on stdout.
std::string compare_table(const CompareResult& result);

/// "out/compare-<scenario name>".
std::string default_compare_dir(const std::string& scenario_name);

/// compare-pairs.csv: one line per pair of planners.
std::string compare_pairs_csv(const CompareResult& result);

/// The output folder of a comparison, made ready before the first run: the destination is
/// checked (checked_output_dir's rules) and the temporary folder beside it is created and
/// written to, so a destination that cannot be created or written fails before hours of runs.
/// Destroying it without publish() removes the temporary folder.
class CompareOutput {
 public:
  /// Throws OutputError (with the system's reason) when the folder cannot be made or written.
  CompareOutput(const std::string& dir, bool force);
  ~CompareOutput();
  CompareOutput(const CompareOutput&) = delete;
  CompareOutput& operator=(const CompareOutput&) = delete;
  const std::string& dir() const { return dir_; }
  /// Writes compare.json, compare.csv, compare-phases.csv, compare-pairs.csv and compare.md and
  /// renames the folder in place. Throws OutputError.
  void publish(const CompareResult& result);

 private:
  std::string dir_, tmp_;
  bool force_;
  bool published_ = false;
};

/// CompareOutput(dir, force).publish(result) in one call.
void write_compare(const CompareResult& result, const std::string& dir, bool force);

}  // namespace dmiasim
