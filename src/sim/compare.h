// The comparison engine behind `dmiasim compare`: the same scenario, closed loop, for every seed
// and every planner, aggregated into the paper's Table 1 shape plus exactness (F/F*) and wall time.
//
// - Obstacle motion is the same for every planner of a seed: the world's random stream depends
//   only on the seed (Rng(seed, "obstacles")), and no paper obstacle reacts to the robot.
// - F/F*: at each planning event an observer runs plan_exact() on the lattice the planner saw
//   (the perceived one when robot.sensor_range_m > 0, else the true one) from the event's start
//   to the goal; F is the cost the planner's own result reports on that lattice.
// - Equal time (paper, Algorithms comparison: "we terminated the AIS-based algorithms when the
//   time it cost is the same with DMIA-PP"): dmia runs first for each seed; ais then gets, at
//   event i, the wall time DMIA used at event i (beyond DMIA's count: DMIA's median), through
//   BudgetedPlanner, with its stall rule g* and generation cap lifted so the budget decides.
// - Equal evaluations (the primary axis, issue 10): the same pairing, but ais gets at event i
//   the affinity evaluations dmia used at event i (beyond: dmia's median), through
//   EvaluationBudgetedPlanner and Termination::max_evaluations. Unlike time it is exact and
//   does not depend on the machine.
// - Counted per planner: affinity evaluations, fallbacks (an exact search answered a clonal
//   planner's event) and infeasible events (the planner returned its best infeasible antibody).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cost/cost.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "sweep/planner_notes.h"
#include "sweep/stats.h"

namespace dmiasim {

/// Parses "1-20", "1,3,5", "7" or mixes ("1-3,9"); throws InputError (key `--seeds`) otherwise.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// Parses "dmia,ais,astar": known names (planner_names()), no repeats; throws InputError.
std::vector<std::string> parse_planner_list(const std::string& text);

/// Wraps a planner and sets request.termination.budget_ms per call: budgets_ms[i] at the i-th
/// solve() since construction or reset(), fallback_ms beyond them.
class BudgetedPlanner final : public Planner {
 public:
  BudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<double> budgets_ms, double fallback_ms);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The budget the next solve() will get, ms.
  double next_budget_ms() const;

 private:
  std::unique_ptr<Planner> inner_;
  std::vector<double> budgets_ms_;
  double fallback_ms_;
  std::size_t calls_ = 0;
};

/// Wraps a planner and sets request.termination.max_evaluations per call: budgets[i] at the i-th
/// solve() since construction or reset(), fallback beyond them.
class EvaluationBudgetedPlanner final : public Planner {
 public:
  EvaluationBudgetedPlanner(std::unique_ptr<Planner> inner, std::vector<long> budgets, long fallback);
  std::string_view name() const override { return inner_->name(); }
  PlanResult solve(const PlanRequest& request) override;
  void reset() override;
  /// The evaluation cap the next solve() will get.
  long next_budget() const;

 private:
  std::unique_ptr<Planner> inner_;
  std::vector<long> budgets_;
  long fallback_;
  std::size_t calls_ = 0;
};

struct CompareOptions {
  std::string scenario;                ///< the scenario file
  std::vector<std::string> planners;   ///< in the order rows are printed
  std::vector<std::uint64_t> seeds;
  bool equal_time = false;             ///< needs dmia and ais among the planners
  bool equal_evaluations = false;      ///< likewise; not together with equal_time
  Overrides sets;                      ///< applied to every run (before seed and planner)
  /// Called after every run with (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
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
  bool has_path = false;   ///< the planner returned a path
  bool infeasible = false; ///< status infeasible: the best antibody crossed an obstacle
  CostBreakdown cost;      ///< of the returned path on the lattice the planner saw (has_path)
  double f = 0.0;          ///< cost.total
  std::optional<double> f_star;  ///< the exact optimum there (none: no path exists)
  bool global_fallback = false;  ///< dmia/ais: the path came from the last-resort exact search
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
  long wait_steps = 0;           ///< steps in which the robot did not move
  long replans = 0;
  long danger_signals = 0;
  std::vector<CompareEvent> events;
  /// Per step (0 = after the initial plan): a hash of every obstacle's lattice cells.
  std::vector<std::uint64_t> obstacle_trace;
  long moved_steps = 0;  ///< steps 1.. in which at least one obstacle changed its cells
};

/// Table 1 for one phase: the first plans, the replans, or the executed trajectories.
struct PhaseStats {
  int n = 0;  ///< paths averaged (first plans or replans with a path; reached runs)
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
  double collisions = 0.0;  ///< mean over all runs
  double collisions_robot = 0.0, collisions_obstacle = 0.0;  ///< the two kinds, mean over all runs
  double wait_steps = 0.0;  ///< mean over all runs
  double replans = 0.0;     ///< mean over all runs
  double danger_replans = 0.0;  ///< mean danger-triggered replans over all runs
  int events = 0;
  double median_ms = 0.0, p95_ms = 0.0;  ///< over all events of all runs
  int ratio_events = 0;                  ///< events with an F/F*
  int events_without_path = 0;           ///< events where the planner returned no path but one existed
  int global_fallbacks = 0;              ///< events answered by the clonal planners' exact fallback
  int infeasible_events = 0;             ///< events answered with status infeasible
  long evaluations = 0;                  ///< affinity evaluations over all events of all runs
  double evaluations_median = 0.0;       ///< per event
  std::optional<double> ratio_mean, ratio_median;
  PhaseStats first, replan, executed;    ///< Table 1 by phase
};

struct CompareResult {
  std::string scenario_name;
  std::string scenario_file;
  CompareOptions options;
  std::vector<CompareRun> runs;  ///< seed-major, then the planner order used
  std::vector<CompareRow> rows;  ///< in options.planners order
};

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

/// Writes compare.json, compare.csv, compare-phases.csv and compare.md into dir via dir.tmp-<pid> and a rename.
/// Refuses an existing dir unless force. Throws OutputError (from sim/outputs.h).
void write_compare(const CompareResult& result, const std::string& dir, bool force);

}  // namespace dmiasim
