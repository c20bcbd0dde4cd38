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

#include "cost/cost.h"
#include "planner/clonal/params.h"
#include "planner/factory.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "study/budget.h"
#include "study/paired_stats.h"
#include "study/stats.h"

namespace dmiasim {

/// Parses "1-20", "1,3,5", "7" or mixes ("1-3,9"); throws InputError (key `--seeds`) otherwise.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

/// Parses "dmia,ais,astar": known names (planner_names()), no repeats; throws InputError.
std::vector<std::string> parse_planner_list(const std::string& text);

/// Under --equal-time no event of ais gets less than this wall time, ms.
inline constexpr double kTimeFloorMs = 1.0;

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
  PairedComparison stats;            ///< executed F, d = F(a) - F(b); rules in study/paired_stats.h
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

}  // namespace dmiasim
