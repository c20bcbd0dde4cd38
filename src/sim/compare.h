// The comparison engine behind `dmiasim compare`: the same scenario, closed loop, for every seed
// and every planner, aggregated into the paper's Table 1 shape plus exactness (F/F*), wall time,
// outcomes and paired statistics between planners on the same seeds.
//
// - Obstacle motion is the same for every planner of a seed: the world's random stream depends
//   only on the seed (Rng(seed, "obstacles")), and no paper obstacle reacts to the robot.
// - F/F*: at each planning event an observer runs plan_exact() on the lattice the planner saw
//   (the perceived one when robot.sensor_range_m > 0, else the true one) from the event's start
//   to the goal; F is the cost the planner's own result reports on that lattice.
// - Equal budgets (paper, Algorithms comparison: "we terminated the AIS-based algorithms when the
//   time it cost is the same with DMIA-PP"): dmia runs first for each seed, and what it used is a
//   ceiling for ais on the same seed:
//   - --equal-evaluations=per-event (the primary axis): ais's event i may use the affinity
//     evaluations dmia used at event i (beyond dmia's count: dmia's median, rounded);
//   - --equal-evaluations=per-run: ais's whole run may use the evaluations dmia used over its
//     whole run, as a pool; each event may use all that is left, and what it used is taken off;
//   - --equal-time: ais's event i gets dmia's wall time at event i (beyond: dmia's median).
//   No event gets less than a floor (evaluation_floor(), kTimeFloorMs): one generation's worth, so a
//   dmia event that scored nothing (Step 2: no danger) or an empty pool does not leave ais with
//   nothing to do. Floored events are counted (and, per run, the evaluations spent beyond the pool).
//   ais keeps its own stopping rule: g* (planner.ais.stall_generations), the generation cap and
//   its widening rule (planner.ais.widen), as dmia keeps planner.dmia's; the budget only caps it.
// - Counted per planner: affinity evaluations, fallbacks (an exact search answered a clonal
//   planner's event), infeasible events (the planner returned its best infeasible antibody),
//   run outcomes (read generically from the simulation: reached, timeout, no_path, ...), wait
//   steps, and steps held for lack of a drivable path.
// - SIGINT/SIGTERM (interrupt_requested(), core/interrupt.h): the running simulation stops at its
//   next step; that run is dropped, no run starts after it, and the finished ones are aggregated
//   (CompareResult::partial).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cost/cost.h"
#include "planner/factory.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "sweep/paired_stats.h"
#include "sweep/stats.h"

namespace dmiasim {

/// Parses "1-20", "1,3,5", "7" or mixes ("1-3,9"); throws InputError (key `--seeds`) otherwise.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// Parses "dmia,ais,astar": known names (planner_names()), no repeats; throws InputError.
std::vector<std::string> parse_planner_list(const std::string& text);

/// Under --equal-time no event of ais gets less than this wall time, ms.
inline constexpr double kTimeFloorMs = 1.0;

/// Wraps a planner and sets request.termination.budget_ms per call: budgets_ms[i] at the i-th
/// solve() since construction or reset(), fallback_ms beyond them, never below floor_ms.
class BudgetedPlanner final : public Planner {
 public:
  BudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<double> budgets_ms, double fallback_ms,
                  double floor_ms = 0.0);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The budget the next solve() will get, ms.
  double next_budget_ms() const;
  /// Per solve() since construction or reset(): whether the floor raised its budget.
  const std::vector<bool>& floored() const { return floored_; }

 private:
  std::unique_ptr<Planner> inner_;
  std::vector<double> budgets_ms_;
  double fallback_ms_;
  double floor_ms_;
  std::size_t calls_ = 0;
  std::vector<bool> floored_;
};

/// What one solve() of an EvaluationBudgetedPlanner was given and used.
struct EvaluationCall {
  long budget = 0;        ///< termination.max_evaluations it got (the floor included)
  bool floored = false;   ///< the floor raised it (the per-event budget or the pool left was lower)
  long used = 0;          ///< PlanResult::evaluations
  long pool_before = 0;   ///< per-run pool: what was left before the call (0 per event)
  long overdraft = 0;     ///< per-run pool: evaluations used beyond what was left (on floored calls)
};

/// Wraps a planner and sets request.termination.max_evaluations per call, never below `floor`:
/// - per event: budgets[i] at the i-th solve() since construction or reset(), fallback beyond;
/// - per run (with_pool): each solve() may use all that is left of `pool`; what it used is then
///   taken off (the pool never goes below 0; use beyond it, on a floored call, is an overdraft).
class EvaluationBudgetedPlanner final : public Planner {
 public:
  EvaluationBudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<long> budgets, long fallback, long floor = 0);
  static std::unique_ptr<EvaluationBudgetedPlanner> with_pool(std::unique_ptr<Planner> inner, long pool, long floor);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The evaluation cap the next solve() will get.
  long next_budget() const;
  /// Per-run pool: what is left of it (0 per event).
  long pool_left() const { return pool_left_; }
  const std::vector<EvaluationCall>& calls() const { return calls_log_; }

 private:
  /// The budget before the floor.
  long raw_budget() const;
  std::unique_ptr<Planner> inner_;
  std::vector<long> budgets_;
  long fallback_;
  long floor_;
  bool per_run_ = false;
  long pool_ = 0, pool_left_ = 0;
  std::size_t calls_ = 0;
  std::vector<EvaluationCall> calls_log_;
};

/// Under --equal-evaluations no event of ais gets fewer evaluations than this: one generation's
/// worth for its parameters, the memory cell P^M scored once plus one per clone of Step 3 (N + 1).
long evaluation_floor(const ClonalParams& ais);

enum class EvaluationAxis {
  PerEvent,  ///< ais's event i: dmia's evaluations at event i
  PerRun,    ///< ais's run: dmia's evaluations over the run, as a pool
};
std::string_view to_string(EvaluationAxis a);

struct CompareOptions {
  std::string scenario;                ///< the scenario file
  std::vector<std::string> planners;   ///< in the order rows are printed
  std::vector<std::uint64_t> seeds;
  bool equal_time = false;             ///< needs dmia and ais among the planners
  bool equal_evaluations = false;      ///< likewise; not together with equal_time
  EvaluationAxis evaluation_axis = EvaluationAxis::PerEvent;  ///< with equal_evaluations
  Overrides sets;                      ///< applied to every run (before seed and planner)
  /// Called after every run with (done, total); may be empty. With jobs > 1 it is called from
  /// the worker threads, one call at a time.
  std::function<void(std::size_t, std::size_t)> progress;
  /// Threads running seeds side by side (each seed's runs in order on one thread); the result is
  /// the same as with 1, apart from wall times.
  int jobs = 1;
};

/// One planning event as the comparison sees it.
struct CompareEvent {
  long step = 0;
  std::string trigger;     ///< initial | danger | blocked
  std::string status;      ///< the planner's PlanStatus
  double wall_ms = 0.0;
  double budget_ms = 0.0;  ///< equal-time ais only; +inf otherwise
  long evaluations = 0;    ///< affinity evaluations the planner reported
  std::optional<long> evaluation_budget;  ///< equal-evaluations ais only
  bool budget_floored = false;  ///< equal budgets, ais: the floor raised this event's budget
  std::optional<long> pool_before;  ///< per-run pool: what was left of it before this event
  bool has_path = false;   ///< the planner returned a path
  bool infeasible = false; ///< status infeasible: the best antibody crossed an obstacle
  CostBreakdown cost;      ///< of the returned path on the lattice the planner saw (has_path)
  double f = 0.0;          ///< cost.total
  std::optional<double> f_star;  ///< the exact optimum there (none: no path exists)
  bool global_fallback = false;  ///< dmia/ais: the path came from the last-resort exact search
  int generations = 0;   ///< clonal planners: generations run
  int radius_used = 0;   ///< clonal planners: the danger radius R finally used (after any widening)
  /// F / F*, when both exist and F* > 0.
  std::optional<double> ratio() const;
};

/// One closed-loop run (a planner on a seed).
struct CompareRun {
  std::string planner;
  std::uint64_t seed = 0;
  std::string outcome;
  /// Outcome planner_error: what the planner threw; outcome error: why the physics stopped.
  std::string error;
  long steps = 0;
  CostBreakdown executed;  ///< F of the executed trajectory (state().executed)
  long collisions = 0;           ///< the total (robot + obstacle)
  long collisions_robot = 0;     ///< the robot drove into an obstacle or the map
  long collisions_obstacle = 0;  ///< an obstacle ran into the robot
  long wait_steps = 0;           ///< steps in which the robot did not move (any reason)
  long held_steps = 0;           ///< of those, steps held for lack of a drivable path (no path or infeasible plan)
  long replans = 0;
  long danger_signals = 0;
  std::vector<CompareEvent> events;
  /// Per step (0 = after the initial plan): a hash of every obstacle's lattice cells.
  std::vector<std::uint64_t> obstacle_trace;
  long moved_steps = 0;  ///< steps 1.. in which at least one obstacle changed its cells
  std::optional<long> evaluation_pool;  ///< per-run pool (dmia's total on the seed), ais only
  long pool_overdraft = 0;              ///< evaluations spent beyond the pool (floored events)
  bool reached() const { return outcome == "reached"; }
};

/// Table 1 for one phase: the first plans, the replans, or the executed trajectories.
struct PhaseStats {
  int n = 0;  ///< paths averaged: first plans with a path (one per run at most), replans with a path, reached runs
  int of = 0;  ///< what n is out of: runs (first plans, executed) or replan events
  std::optional<double> distance, turns, clearance, f;
  MeanCi f_ci;  ///< mean F with its 95% interval
  int ratio_events = 0;
  std::optional<double> ratio_mean, ratio_median;  ///< F/F* (first plans, replans; none for executed)
};

/// One Table 1 row. Means over the runs that reached the goal (distance .. F) or over all runs.
struct CompareRow {
  std::string planner;
  int runs = 0;
  int reached = 0;
  std::optional<double> distance, turns, clearance, f;  ///< mean over reached runs
  MeanCi f_ci;              ///< mean executed F over reached runs with its 95% interval (Student t)
  double success = 0.0;     ///< reached / runs
  BinomialCi success_ci;    ///< Wilson 95% interval of the success rate
  /// Runs by outcome ("reached", "timeout", "no_path", "infeasible", ...), as the simulation names them.
  std::map<std::string, int> outcomes;
  double collisions = 0.0;  ///< mean over all runs
  double collisions_robot = 0.0, collisions_obstacle = 0.0;  ///< the two kinds, mean over all runs
  double wait_steps = 0.0;  ///< mean over all runs
  double held_steps = 0.0;  ///< mean over all runs: steps held for lack of a drivable path
  double replans = 0.0;     ///< mean over all runs
  double danger_replans = 0.0;  ///< mean danger-triggered replans over all runs
  int events = 0;
  double median_ms = 0.0, p95_ms = 0.0;  ///< over all events of all runs
  int ratio_events = 0;                  ///< events with an F/F*
  int events_without_path = 0;           ///< events where the planner returned no path but one existed
  int global_fallbacks = 0;              ///< events answered by the clonal planners' exact fallback
  int infeasible_events = 0;             ///< events answered with status infeasible
  int floored_events = 0;                ///< equal budgets: events whose budget the floor raised
  long pool_overdraft = 0;               ///< per-run pools: evaluations beyond the pools (floored events)
  long evaluations = 0;                  ///< affinity evaluations over all events of all runs
  double evaluations_median = 0.0;       ///< per event
  std::optional<double> ratio_mean, ratio_median;
  PhaseStats first, replan, executed;    ///< Table 1 by phase
};

/// Two planners on the seeds where both have a finished run: a is the earlier in --planners.
struct ComparePair {
  std::string a, b;
  std::vector<std::uint64_t> seeds;  ///< the paired seeds, in run order
  PairedComparison stats;            ///< executed F, d = F(a) - F(b); rules in sweep/paired_stats.h
};

struct CompareResult {
  std::string scenario_name;
  std::string scenario_file;
  CompareOptions options;
  std::vector<CompareRun> runs;  ///< seed-major, then the planner order used
  std::vector<CompareRow> rows;  ///< in options.planners order
  std::vector<ComparePair> pairs;  ///< every pair of options.planners, in that order
  long evaluation_floor = 0;      ///< equal evaluations: the floor used (evaluation_floor(ais params))
  bool partial = false;           ///< stopped by a signal: only the finished runs are in
  std::size_t planned_runs = 0;   ///< runs the comparison would have made
};

/// The paired statistics of every pair of `planners` over `runs` (seeds with both runs).
std::vector<ComparePair> pair_runs(const std::vector<std::string>& planners, const std::vector<CompareRun>& runs);

/// Runs everything. Throws InputError for a bad scenario, override, planner list or seed list.
CompareResult run_compare(const CompareOptions& options);

/// Aggregates runs of one planner.
CompareRow aggregate(const std::string& planner, const std::vector<CompareRun>& runs);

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
