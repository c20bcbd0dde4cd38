// An antibody of the clonal planners: a path (paper eq. 1) and its affinity (eq. 3), plus the
// path helpers both planners need (the initial straight line, loop removal, per-move scoring).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cell.h"
#include "cost/cost.h"

namespace dmiasim {

class Lattice;

/// A candidate path and its score. Lower affinity is better (the paper's "largest affinity").
struct Antibody {
  Path path;
  double f = 0.0;          ///< eq. 3 terms (distance + turns + clearance), as evaluate() sums them
  int violations = 0;      ///< occupied cells entered + illegal moves (jump, corner cut, ...)
  double affinity = 0.0;   ///< f + infeasible_penalty * violations
  std::uint64_t hash = 0;  ///< of the cells, for removing duplicates (Step 4)
  bool feasible() const { return violations == 0; }
};

/// What scoring needs: the lattice, the cost model, the eq. 3 penalty, and a per-solve cache of
/// the clearance term B (clearance_of is 8 lookups; a path cell is scored many times).
class ScoreContext {
 public:
  void reset(const Lattice& lat, const CostModel& cost, double infeasible_penalty);

  const Lattice& lattice() const { return *lat_; }
  const CostModel& cost() const { return *cost_; }
  double penalty() const { return penalty_; }
  /// clearance_of(lat, c) for an in-lattice cell, cached: 1 next to an occupied cell, else the
  /// inflation band's cost / 252 (0 without a band).
  double clearance(Cell c);

  /// Score of the move into path[k] (1 <= k < path.size()), mirroring evaluate(): its length,
  /// a turn against the move before it, the clearance term of path[k]; and its violations.
  struct MoveScore {
    double f = 0.0;
    int violations = 0;
  };
  MoveScore move(std::span<const Cell> path, int k);
  /// Sum of move() over k in [lo, hi] (clamped to the path).
  MoveScore moves(std::span<const Cell> path, int lo, int hi);
  /// Scores the whole antibody (f, violations, affinity, hash); counts one evaluation.
  void score(Antibody& ab);
  /// An antibody scored incrementally (over its changed moves only) counts one evaluation too.
  void count_incremental() { ++evaluations_; }
  /// Affinity evaluations since reset(): the axis of compare --equal-evaluations.
  long evaluations() const { return evaluations_; }

 private:
  const Lattice* lat_ = nullptr;
  const CostModel* cost_ = nullptr;
  double penalty_ = 0.0;
  std::vector<std::uint32_t> near_stamp_;
  std::vector<std::uint8_t> near_;  // kNearCode next to an occupied cell, else the band cost
  std::uint32_t epoch_ = 0;
  long evaluations_ = 0;
};

/// FNV-1a over the cells of a path.
std::uint64_t path_hash(std::span<const Cell> path);

/// The "inappropriate" initial memory cell (Fig. 2): a Bresenham line of cells from a to b,
/// contiguous under `conn` (4-connected: a diagonal step becomes an x step then a y step),
/// no repeats; it may cross obstacles.
Path straight_line(Cell a, Cell b, Connectivity conn);

/// Removes loops in place: whenever a cell repeats, the cells between its two visits are cut, so
/// the path stays contiguous and has no repeats. `seen` is scratch indexed by lattice cell.
void remove_loops(Path& path, int lattice_width, int lattice_height, std::vector<int>& seen);

}  // namespace dmiasim
