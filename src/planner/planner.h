// The one planner interface (after OMPL's Planner::solve): every planner (astar, dstar-lite,
// dmia, ais) takes the same request, stops on the same termination condition, and answers with
// a status, a path and its cost from the shared cost model.
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cell.h"
#include "cost/cost.h"

namespace dmiasim {

class Lattice;

enum class PlanStatus {
  Exact,        ///< the optimum of F (exact planners)
  Approximate,  ///< a feasible path, not proven optimal (randomised planners)
  /// A randomised planner found no collision-free path in its budget: `path` is its best
  /// (penalised) antibody, shown but never driven; the robot holds its cell and asks again.
  Infeasible,
  NoPath,       ///< no feasible path exists from start to goal
  Timeout,      ///< the termination condition hit before any feasible path was found
  InvalidStart,
  InvalidGoal,
};
std::string_view to_string(PlanStatus s);
inline bool has_path(PlanStatus s) { return s == PlanStatus::Exact || s == PlanStatus::Approximate; }

/// When a planner must stop: a wall-time budget, an iteration (generation) cap, an affinity
/// evaluation cap, or SIGINT/SIGTERM (core/interrupt.h), which every planner polls in its loop.
struct Termination {
  double budget_ms = std::numeric_limits<double>::infinity();  ///< wall time, ms
  long max_iterations = std::numeric_limits<long>::max();       ///< expansions or generations
  /// Clonal planners: affinity evaluations (antibodies scored) per event; compare
  /// --equal-evaluations sets it. Search planners ignore it.
  long max_evaluations = std::numeric_limits<long>::max();
  /// True once a signal asked the program to stop: a planner polls this (cheaply, e.g. every
  /// few thousand expansions or once per generation) and returns Timeout at once.
  bool interrupted() const;
};

/// Definition 3: the danger points (path cells found occupied) and the danger radius R in cells.
struct DangerInfo {
  std::vector<Cell> points;
  /// Index in the memory cell of each danger point (Definition 4's j), same order as points.
  std::vector<int> path_indices;
  int radius = 0;
};

struct PlanRequest {
  const Lattice* lattice = nullptr;  ///< current occupancy (never null)
  const CostModel* cost = nullptr;   ///< never null
  Cell start;                        ///< the robot's cell (may be occupied: it is the robot's)
  Cell goal;
  /// The current memory cell P^M from the start cell to the goal (empty at the first plan).
  const Path* memory = nullptr;
  /// `memory` is the last event's best answer that was not feasible (status Infeasible): it was
  /// never driven, and the robot held its cell. Clonal planners start from it (Step 5: the best
  /// antibody "will become a new memory cell") unless their `memory: reset` ablation says not to.
  bool memory_infeasible = false;
  DangerInfo danger{};
  Termination termination{};
  /// Step index of the simulation (for logging); -1 outside a simulation.
  long step = -1;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  Path path;            ///< start..goal when has_path(status)
  CostBreakdown cost;   ///< evaluate() of path on the request's lattice
  long iterations = 0;  ///< node expansions (search) or generations (clonal)
  int generations = 0;  ///< clonal planners: generations run (0 for search planners)
  int radius_used = 0;  ///< clonal planners: the danger radius finally used (after widening)
  /// Affinity evaluations: antibodies scored (a full or incremental scoring counts one); the
  /// axis of compare --equal-evaluations. Search planners leave it 0.
  long evaluations = 0;
  /// The path came from an exact search that a clonal planner called as a fallback (only where
  /// the scenario asks for one: `fallback: exact`). Counted in every table.
  bool global_fallback = false;
  /// Searches a clonal planner ran for this event: local A* reconnections of the repair operator
  /// (cache hits not counted) and global exact searches (the fallback). The stochastic operator
  /// of `dmia` and `ais` runs none; the BFS reachability check is counted apart (below).
  long local_searches = 0;
  long exact_searches = 0;
  /// Clonal planners: moves taken by the stochastic operator's obstacle-avoiding walks (the
  /// operator's own work; no search), and breadth-first reachability checks run when nothing
  /// feasible was found (each floods the lattice once; it answers no_path or not, finds no path).
  long walk_steps = 0;
  long reachability_checks = 0;
  /// Clonal planners: the generation after which the best antibody was first feasible (0: the
  /// memory cell P^M itself was), -1 if none was (Fig. 2: "After one generation of evolution, a
  /// feasible path appeared"). Search planners leave it -1.
  int first_feasible_generation = -1;
  /// Status Infeasible: the returned antibody's violations (occupied cells entered and illegal
  /// moves, the count its eq. 3 penalty multiplies); 0 otherwise.
  int violations = 0;
  /// Clonal planners: why the last run of Steps 3-7 ended ("stall" for g*, "generation_cap",
  /// "iteration_cap", "evaluation_cap", "budget", "signal", "idle": no clone could change any
  /// more); "none" when no run happened. Search planners leave it "none".
  std::string stop = "none";
  std::vector<double> best_f_per_generation;  ///< clonal planners: best F after each generation
  double wall_ms = 0.0;                  ///< filled in by the caller
};

/// The answers every planner gives alike before it searches (OMPL's INVALID_START and
/// INVALID_GOAL): a start outside the lattice (InvalidStart), a goal outside it or occupied
/// (InvalidGoal), and start == goal (the one-cell path, status Exact: F = 0, nothing is cheaper).
/// nullopt: the request is one to search. Every built-in planner calls it first.
std::optional<PlanResult> answer_trivial_request(const PlanRequest& request);

class Planner {
 public:
  virtual ~Planner() = default;
  /// The planner's name as the scenario and CLI spell it.
  virtual std::string_view name() const = 0;
  virtual PlanResult solve(const PlanRequest& request) = 0;
  /// Forget incremental state (a new problem). Default: nothing to forget.
  virtual void reset() {}
};

/// A monotonic stopwatch in milliseconds.
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace dmiasim
