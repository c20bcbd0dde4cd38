// A randomised obstacle-avoiding walk on the lattice: the stretch that the stochastic danger
// mutation puts between its cut points, and the random initial memory cell. It is a reactive
// rule in the Bug family (head for the target along a lattice path of one turn, its diagonal and
// straight runs in a random order; at an obstacle, follow its boundary with the hand drawn at
// random until a cell closer to the target than the point where the obstacle was met lets a new
// such path be taken). One trajectory, no branching, no cost ordering: not a search.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cell.h"
#include "core/rng.h"
#include "cost/cost.h"

namespace dmiasim {

class Lattice;

class ObstacleWalk {
 public:
  /// Walks from `from` toward `to` by move_allowed() moves, appending the cells after `from`
  /// (up to the last cell reached) to `out`. Stops when it enters `to`, or, when `join` marks
  /// cells (mark_join()), when it enters a marked cell: `joined` is then that cell's mark.
  /// True when it stopped on `to` or a marked cell; false after `max_steps` moves, or when the
  /// boundary it follows brings it back to where it met the obstacle (the target is not
  /// reachable on this side), with `out` holding the cells walked so far.
  bool walk(const Lattice& lat, const CostModel& cost, Cell from, Cell to, Rng& rng, long max_steps, Path& out,
            int* joined = nullptr);

  /// Marks `c` as a cell the next walks may stop on, with `mark` (>= 0) reported in `joined`.
  void mark_join(const Lattice& lat, Cell c, int mark);
  /// Forgets every mark (O(1)).
  void clear_joins(const Lattice& lat);

  /// Moves taken by all walks so far (cumulative): the operator's work, reported with the event.
  long steps_taken() const { return steps_taken_; }

  /// The step cap a walk on `lat` gets: enough to go around every obstacle boundary twice on
  /// ordinary maps (8 x (width + height)).
  static long default_cap(const Lattice& lat);

 private:
  int join_mark(const Lattice& lat, Cell c) const;

  std::vector<std::uint32_t> join_stamp_;
  std::vector<int> join_mark_;
  std::uint32_t join_epoch_ = 1;
  Path line_;
  long steps_taken_ = 0;
};

}  // namespace dmiasim
