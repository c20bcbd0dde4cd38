// The clonal selection loop of DMIA-PP and AIS-PP (paper Steps 3-7) and the solve() they share:
// the memory cell, the danger area, widening R when nothing feasible was found, and the global
// fallback. The two planners differ only in MutationScope (and their parameter defaults).
#pragma once

#include <vector>

#include "core/rng.h"
#include "planner/clonal/antibody.h"
#include "planner/clonal/operators.h"
#include "planner/planner.h"
#include "scenario/spec.h"

namespace dmiasim {

/// When a run of Step 5 must stop besides g* (shared by all widening rounds of one solve()).
struct ClonalLimits {
  const Stopwatch* clock = nullptr;
  double budget_ms = 0.0;      ///< +inf: none
  long max_generations = 0;    ///< over the whole solve() (request.termination.max_iterations)
  long generations_done = 0;   ///< so far in this solve()
  bool exhausted() const {
    return generations_done >= max_generations || clock->elapsed_ms() >= budget_ms;
  }
};

/// Steps 3-7 with their buffers (reused across generations and calls).
class ClonalSearch {
 public:
  struct Outcome {
    Antibody best;
    int generations = 0;
  };
  /// From memory cell `memory` (scored), runs generations until Step 5 stops; appends the best
  /// affinity after each generation to `best_per_generation`.
  /// While no antibody is feasible, `infeasible_stall` (if > 0) generations without progress
  /// end the run instead of g*.
  Outcome run(const Antibody& memory, const ClonalParams& params, MutationScope scope, int radius,
              const DangerArea& area, ScoreContext& sc, Rng& rng, ClonalLimits& limits,
              std::vector<double>& best_per_generation, int infeasible_stall = 0);

  /// Step 4 on one clone: one mutation (Operators::mutate), retried up to kMutationTries times
  /// when the draw happens to reconnect the segment unchanged. False if it stayed unchanged.
  bool mutate_clone(Antibody& ab, MutationScope scope, int radius, const DangerArea& area, ScoreContext& sc,
                    Rng& rng);

  static constexpr int kMutationTries = 3;

 private:
  Operators ops_;
  std::vector<Antibody> clones_, parents_, next_parents_;
  std::vector<int> order_, counts_;
  std::vector<double> fitness_;
};

/// How the shared solve() runs for one planner.
struct ClonalMode {
  MutationScope scope = MutationScope::DangerArea;
  int radius = 4;       ///< R (DMIA: the danger radius; AIS: the reach of a mutation)
  int max_radius = 64;  ///< widening stops here, then the exact search
  /// DMIA (Step 2): with no danger point and a feasible memory cell, s = 0 and the memory cell is
  /// returned as it is. AIS has no danger signal and always optimises.
  bool idle_without_danger = true;
  /// DMIA: generations without progress after which a run with no feasible antibody gives up,
  /// so R is widened soon (every mutation is aimed at the danger, so more rarely helps). 0 = g*
  /// (AIS: a mutation anywhere hits the danger only now and then, so it gets the full g*).
  int infeasible_stall = 3;
  /// DMIA: once a feasible best has converged at R, run again at 2R (up to max_radius) from it
  /// while the wider round still lowers F; the area stays centred on the danger points.
  bool widen_while_improving = true;
  /// Generations without progress that end a wider round (the first round keeps g*).
  int widen_stall = 2;
  /// Widening goes on only while it can pay: the best still costs more than the memory cell's own
  /// F (its terms, ignoring the danger) by this fraction of F, and the last wider round lowered F
  /// by at least this fraction.
  double widen_gain = 0.01;
  /// DMIA, first plan (no memory cell): every cell of the straight line P_0^M is a danger point
  /// (Step 1 sets s = 1 for the whole "inappropriate" path), not only its occupied cells.
  bool whole_initial_line_in_danger = true;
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

/// Whether a feasible path from start to goal exists (BFS over move_allowed).
bool reachable(const Lattice& lat, const CostModel& cost, Cell start, Cell goal, ClonalWorkspace& ws);

/// The solve() of both clonal planners.
PlanResult solve_clonal(const PlanRequest& request, const ClonalParams& params, const ClonalMode& mode,
                        Rng& rng, ClonalWorkspace& ws);

}  // namespace dmiasim
