// The clonal selection loop of DMIA-PP and AIS-PP (paper Steps 3-7) and the solve() they share:
// the memory cell, the danger area, widening R when nothing feasible was found, and the global
// fallback (only where asked). The planners differ in MutationScope, the operator and the
// widening/fallback options (ClonalMode).
#pragma once

#include <vector>

#include "core/rng.h"
#include "planner/clonal/antibody.h"
#include "planner/clonal/operators.h"
#include "planner/clonal/params.h"
#include "planner/planner.h"

namespace dmiasim {

/// Why the last run of Steps 3-7 of a solve() ended (PlanResult::stop names it).
enum class ClonalStop {
  None,            ///< no run (first plan by exact search, Step 2's s = 0, bad request)
  Stall,           ///< Step 5: the best unchanged for g* generations
  GenerationCap,   ///< max_generations of one run
  IterationCap,    ///< request.termination.max_iterations generations over the solve
  EvaluationCap,   ///< request.termination.max_evaluations
  Budget,          ///< wall time
  Signal,          ///< SIGINT / SIGTERM
  Idle,            ///< kIdleGenerations generations in a row in which no clone changed
};
const char* to_name(ClonalStop s);

/// When a run of Step 5 must stop besides g* (shared by all widening rounds of one solve()).
struct ClonalLimits {
  const Stopwatch* clock = nullptr;
  const ScoreContext* score = nullptr;     ///< counts the affinity evaluations
  const Termination* termination = nullptr;  ///< polled for SIGINT/SIGTERM (null: never)
  double budget_ms = 0.0;      ///< +inf: none
  long max_generations = 0;    ///< over the whole solve() (request.termination.max_iterations)
  long max_evaluations = 0;    ///< over the whole solve() (request.termination.max_evaluations)
  long generations_done = 0;   ///< so far in this solve()
  /// The generation after which the best antibody was first feasible (0: P^M itself was), -1: not yet.
  long first_feasible_generation = -1;
  bool interrupted = false;    ///< a signal was seen (sticky)
  /// Whether `k` more antibodies may be scored (checked before each clone and each crossover).
  bool can_evaluate(long k) const { return score->evaluations() + k <= max_evaluations; }
  /// Polled once per generation (Step 5) and between the rounds of a solve().
  bool exhausted() {
    if (!interrupted && termination != nullptr && termination->interrupted()) interrupted = true;
    return interrupted || generations_done >= max_generations || score->evaluations() >= max_evaluations ||
           clock->elapsed_ms() >= budget_ms;
  }
  /// Which limit exhausted() saw (call after it returned true).
  ClonalStop stop_reason() const {
    if (interrupted) return ClonalStop::Signal;
    if (generations_done >= max_generations) return ClonalStop::IterationCap;
    if (score->evaluations() >= max_evaluations) return ClonalStop::EvaluationCap;
    return ClonalStop::Budget;
  }
};

/// Steps 3-7 with their buffers (reused across generations and calls).
class ClonalSearch {
 public:
  struct Outcome {
    Antibody best;
    int generations = 0;
    ClonalStop stop = ClonalStop::None;
  };
  /// From memory cell `memory` (scored), runs generations until Step 5 stops; appends the best
  /// affinity after each generation to `best_per_generation`.
  /// While no antibody is feasible, `infeasible_stall` (if > 0) generations without progress
  /// end the run instead of g*.
  Outcome run(const Antibody& memory, const ClonalParams& params, MutationScope scope, int radius,
              const DangerArea& area, ScoreContext& sc, Rng& rng, ClonalLimits& limits,
              std::vector<double>& best_per_generation, int infeasible_stall = 0);

  /// Step 4 on one clone: one mutation by `op`, retried up to kMutationTries times when the draw
  /// happens to leave the antibody unchanged (or is rejected). False if it stayed unchanged.
  bool mutate_clone(Antibody& ab, MutationOperator op, MutationScope scope, int radius, const DangerArea& area,
                    ScoreContext& sc, Rng& rng);

  /// Operators::splice_area() on `ab` (the hybrid's seed; one evaluation, one search).
  bool splice_area(Antibody& ab, int radius, const DangerArea& area, ScoreContext& sc, Rng& rng) {
    return ops_.splice_area(ab, radius, area, sc, rng);
  }

  /// Local A* searches the repair operator has run (cumulative; 0 with the stochastic one).
  long searches_run() const { return ops_.searches_run(); }
  /// Moves of the stochastic operator's walks (cumulative).
  long walk_steps() const { return ops_.walk_steps(); }
  /// The stochastic operator's choices for the next runs.
  void set_rule(const StochasticRule& rule) { rule_ = rule; }
  /// The operators' walker (the random initial path walks with it too).
  ObstacleWalk& walker() { return ops_.walker(); }

  static constexpr int kMutationTries = 3;
  /// Generations in a row in which no clone changed that end a run (Step 5 cannot be met by an
  /// unchanging population before g* or a budget much larger than this).
  static constexpr int kIdleGenerations = 50;

 private:
  Operators ops_;
  StochasticRule rule_;
  std::vector<Antibody> clones_, parents_, next_parents_;
  std::vector<int> order_, counts_;
  std::vector<double> fitness_;
};

/// How the shared solve() runs for one planner. The mutation operator is ClonalParams::mutation.
struct ClonalMode {
  MutationScope scope = MutationScope::DangerArea;
  int radius = 4;       ///< R when the request gives none (DMIA: danger radius; AIS: the same R)
  int max_radius = 64;  ///< widening (if any) stops here
  /// The stochastic mutation's confinement and stretch (planner.dmia.confine, .stretch).
  StochasticRule stochastic;
  /// Whether and when R grows within one event (the paper fixes R: None).
  RadiusWidening widen = RadiusWidening::None;
  /// No feasible antibody at the end: the best antibody as Infeasible, or the exact search.
  ClonalFallback fallback = ClonalFallback::None;
  /// DMIA (Step 2): with no danger point and a feasible memory cell, s = 0 and the memory cell is
  /// returned as it is. AIS has no danger signal and always optimises.
  bool idle_without_danger = true;
  /// With feasibility widening only: generations without progress after which a run with no
  /// feasible antibody gives up, so R is widened soon. 0 = g*.
  int infeasible_stall = 3;
  /// Quality widening: generations without progress that end a wider round (the first keeps g*).
  int widen_stall = 2;
  /// Quality widening goes on only while it can pay: the best still costs more than the memory
  /// cell's own F (its terms, ignoring the danger) by this fraction of F, and the last wider round
  /// lowered F by at least this fraction.
  double widen_gain = 0.01;
  /// DMIA, first plan (no memory cell): Step 1 sets s = 1 for the whole "inappropriate" P_0^M.
  /// With the stochastic operator confined to the cut (the default), every cell of each antibody
  /// is then in danger (MutationScope::WholeAntibody: the area follows the antibody, occupied
  /// cells drawn first); confined to the area (the ablation) or with the repair operator, every
  /// cell of P_0^M is a danger point and the area is the band around it.
  bool whole_initial_line_in_danger = true;
  /// The hybrid's first plan (no memory cell): one global exact search instead of the clonal loop
  /// from the straight line (counted in PlanResult::exact_searches; not a fallback). The paper's
  /// planners start from the straight line (false).
  bool exact_first_plan = false;
  /// The hybrid's replans: before each run of Steps 3-7 (and each quality round), the memory
  /// cell is replaced by Operators::splice_area() of it when that is better (lower affinity).
  bool seed_area_splice = false;
  /// The hybrid's quality widening: each wider area (2R, 4R, ... up to max_radius, all of them;
  /// the hybrid sets max_radius to its splice_radius ceiling)
  /// is tried by its splice_area() seed alone (one local search, no clonal run; the clonal loop
  /// works in the area of the base R). No early stop: a replan's memory cell may be stale, so
  /// its own F bounds nothing. Otherwise a clonal run per wider area, stopping when one does not pay.
  bool widen_by_splices = false;
};

/// Everything a clonal planner keeps between calls.
struct ClonalWorkspace {
  ScoreContext score;
  DangerArea area;
  ClonalSearch search;
  std::vector<std::uint32_t> seen_stamp;  // reachability BFS
  std::uint32_t seen_epoch = 0;
  std::vector<int> queue;
  std::vector<int> loops;  // remove_loops scratch
};

/// The memory cell this solve starts from (from request.start to request.goal): request.memory
/// spliced, or the straight line of Fig. 2 when there is none. Splice: if the memory does not
/// start at the start cell, a straight line joins the start to the memory cell nearest to it
/// (Chebyshev distance; the later one on ties) and the memory continues from there; if it does
/// not end at the goal, a straight line joins its end to the goal; loops are then removed.
Path initial_memory(const PlanRequest& request, std::vector<int>& loop_scratch);

/// Fig. 2's "randomly set" P_0^M (`initial: random`): obstacle-avoiding walks start -> v -> goal
/// through a via cell v drawn uniformly from the free cells of the box around start and goal
/// (grown on every side by half their Chebyshev distance, at least `margin`), loops removed. A
/// walk that fails (a pocket, a cap) draws again, up to 8 times; then the walk start -> goal
/// alone; if that fails too, the straight line (infeasible: the penalty counts).
Path random_initial_path(const Lattice& lat, const CostModel& cost, Cell start, Cell goal, int margin, Rng& rng,
                         ObstacleWalk& walker, std::vector<int>& loop_scratch);

/// Whether a feasible path from start to goal exists (BFS over move_allowed).
bool reachable(const Lattice& lat, const CostModel& cost, Cell start, Cell goal, ClonalWorkspace& ws);

/// The solve() of the clonal planners. Stops on g*, max_generations, the budget, the request's
/// max_iterations (generations) and max_evaluations (checked before each antibody is scored), or
/// a signal (polled once per generation; status Timeout). No feasible antibody: NoPath if the BFS
/// finds start and goal disconnected, else the exact search if mode.fallback asks for it, else
/// the best antibody with status Infeasible.
PlanResult solve_clonal(const PlanRequest& request, const ClonalParams& params, const ClonalMode& mode,
                        Rng& rng, ClonalWorkspace& ws);

}  // namespace dmiasim
