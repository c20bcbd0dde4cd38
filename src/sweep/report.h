// `dmiasim report`: the results.jsonl of several sweep folders merged (one record per run id),
// grouped by parameter combination, as a per-run CSV and a Markdown table of means with 95%
// confidence intervals (sweep/stats.h).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/stats.h"

namespace dmiasim {

struct MergedResults {
  std::vector<nlohmann::json> records;  ///< one per run id, first seen wins, in input order
  std::size_t duplicates = 0;           ///< records dropped because their run id was seen
  std::vector<std::string> warnings;    ///< torn last lines, unreadable lines
};

/// Reads DIR/results.jsonl of every folder (or the file itself when a path names a file).
/// Throws SweepIoError when one has no results file.
MergedResults merge_results(const std::vector<std::string>& dirs);

/// One parameter combination. Path numbers (F, distance, turns, clearance) are over the runs
/// that reached the goal (a run that did not has a partial path); the rest over all runs.
struct ReportRow {
  nlohmann::json params;  ///< {key: value}
  std::string planner;    ///< summary.planner of the group's first run (for the hybrid note)
  std::size_t runs = 0, reached = 0;
  MeanCi f, distance, turns, clearance;  ///< reached runs
  MeanCi success;     ///< 1 reached, 0 not, over all runs
  MeanCi replans, collisions;
  MeanCi danger_replans;  ///< danger-triggered replans per run
  MeanCi fallbacks;       ///< events per run answered by an exact fallback search
  MeanCi infeasible;      ///< events per run answered with status infeasible
  MeanCi evaluations;     ///< affinity evaluations per run
  MeanCi median_ms;   ///< of each run's median planning-event wall time
};

/// Every parameter key in the records, sorted.
std::vector<std::string> param_keys(const std::vector<nlohmann::json>& records);

/// Groups the records by their params; rows sorted key by key, numbers numerically.
std::vector<ReportRow> group_results(const std::vector<nlohmann::json>& records);

/// One CSV line per run (sorted like the rows, then by seed), with a header.
std::string report_csv(const std::vector<nlohmann::json>& records);

/// The Markdown table of the rows (with a line saying what the columns are).
std::string report_markdown(const std::vector<ReportRow>& rows, const std::vector<std::string>& keys);

}  // namespace dmiasim
