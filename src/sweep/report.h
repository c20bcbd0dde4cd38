// `dmiasim report`: the results.jsonl of several sweep folders merged (one record per run id),
// grouped by parameter combination, as a per-run CSV and a Markdown table of means with 95%
// confidence intervals (study/stats.h). The files are read line by line and each run is kept as a
// compact record (its id, parameters, seed and the numbers the tables show), so memory grows with
// the number of runs, not with the size of the lines (the effective scenario each line carries is
// skipped while parsing).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/paired_stats.h"
#include "study/stats.h"

namespace dmiasim {

/// The numbers of a run the CSV and the table show, in CSV column order.
enum class RunField : std::size_t {
  F, distance, turns, clearance, cells, steps, replans, danger_signals, collisions, events, median_plan_ms,
  p95_plan_ms, total_plan_ms, fallbacks, infeasible_events, evaluations, evaluations_median_per_event,
  collisions_robot, collisions_obstacle, wait_steps, count
};
inline constexpr std::size_t kRunFieldCount = static_cast<std::size_t>(RunField::count);

/// One run as the report keeps it (a few hundred bytes, whatever the line's size).
struct RunRecord {
  std::string run_id;
  std::uint32_t combination = 0;  ///< index into MergedResults::combinations
  std::uint64_t seed = 0;
  std::string planner, outcome;
  std::array<double, kRunFieldCount> values{};
  std::uint32_t file = 0;      ///< index into MergedResults::files
  std::uint64_t offset = 0;    ///< byte offset of its line in that file
  std::uint64_t line_no = 0;   ///< 1-based
  bool reached() const { return outcome == "reached"; }
  double at(RunField f) const { return values[static_cast<std::size_t>(f)]; }
};

/// A result line's run, or why it is not one (the key path that is missing or of the wrong type).
/// The line's params must be an object, its seed a non-negative integer, its summary an object
/// with a string outcome and numbers for the executed path, steps, replans, danger signals,
/// collisions, events and planning times; the newer counters (fallbacks, infeasible events,
/// evaluations, collision kinds, wait steps) may be absent (older results: 0) but not of another type.
struct ParsedRun {
  std::optional<RunRecord> record;
  nlohmann::json params;  ///< the line's params (when it is a run)
  std::string problem;    ///< why it is not (when record is empty)
};
ParsedRun parse_run(const nlohmann::json& line);

struct MergedResults {
  std::vector<RunRecord> records;          ///< one per run id, first seen wins, in input order
  std::vector<nlohmann::json> combinations;  ///< distinct params objects, in order of first sight
  std::vector<std::string> files;          ///< the results files read
  std::size_t duplicates = 0;              ///< identical lines dropped because their run id was seen
  std::size_t malformed = 0;               ///< complete lines skipped because they are not a run
  std::vector<std::string> warnings;       ///< torn last lines, skipped lines (the first few of each file)
};

/// Merges in-memory lines (tests, and the Python-free tools): each is checked like a file line;
/// a line that is not a run is counted in `malformed` and named in `warnings` as "<memory>:N".
MergedResults merge_records(const std::vector<nlohmann::json>& lines);

/// Reads DIR/results.jsonl of every folder (or the file itself when a path names a file), line by
/// line. A run id seen again with the same content (apart from planner_wall_ms, which differs
/// between reruns of the same run) counts once; with other content it is an InputError naming
/// both lines. Throws SweepIoError when a file is missing or cannot be read.
MergedResults merge_results(const std::vector<std::string>& dirs);

/// One parameter combination. Path numbers (F, distance, turns, clearance) are over the runs
/// that reached the goal (a run that did not has a partial path); the rest over all runs.
struct ReportRow {
  nlohmann::json params;  ///< {key: value}
  std::string planner;    ///< summary.planner of the group's first run (for the hybrid note)
  std::size_t runs = 0, reached = 0;
  MeanCi f, distance, turns, clearance;  ///< reached runs
  MeanCi success;     ///< 1 reached, 0 not, over all runs
  BinomialCi success_ci;  ///< the same as reached / runs with its Wilson interval (the table shows this)
  MeanCi replans, collisions;
  MeanCi danger_replans;  ///< danger-triggered replans per run
  MeanCi fallbacks;       ///< events per run answered by an exact fallback search
  MeanCi infeasible;      ///< events per run answered with status infeasible
  MeanCi evaluations;     ///< affinity evaluations per run
  MeanCi collisions_robot, collisions_obstacle;  ///< the two kinds (summary collisions.robot / .obstacle)
  MeanCi wait_steps;                             ///< summary waits.steps
  MeanCi median_ms;   ///< of each run's median planning-event wall time
  /// Each seed's executed F (none when that run did not reach the goal), for the paired tests.
  std::map<std::uint64_t, std::optional<double>> f_by_seed;
};

/// Two rows compared on their common seeds: rows of different planners whose other parameters
/// agree wherever both have them (a key only one has is one the other planner does not read).
struct PairedRow {
  std::size_t a = 0, b = 0;  ///< indexes into the rows, a < b
  PairedComparison comparison;
};

/// Every such pair with at least one common seed, in row order.
std::vector<PairedRow> paired_rows(const std::vector<ReportRow>& rows);

/// Every parameter key of the combinations, sorted.
std::vector<std::string> param_keys(const MergedResults& merged);

/// Groups the records by their params; rows sorted key by key, numbers numerically.
std::vector<ReportRow> group_results(const MergedResults& merged);

/// One CSV line per run (sorted like the rows, then by seed), with a header.
void write_report_csv(const MergedResults& merged, std::ostream& out);
std::string report_csv(const MergedResults& merged);

/// The Markdown table of the rows (with a line saying what the columns are).
std::string report_markdown(const std::vector<ReportRow>& rows, const std::vector<std::string>& keys);

}  // namespace dmiasim
