// The operators DMIA-PP and AIS-PP share: the danger area (Definition 3), mutation by cutting a
// segment and reconnecting its ends (Definition 4 when confined to the danger area), crossover,
// and the clone counts of eq. 4.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cell.h"
#include "core/rng.h"
#include "planner/clonal/antibody.h"
#include "planner/clonal/walk.h"

namespace dmiasim {

class Lattice;

/// Definition 3: the cells (x, y) with x0-R < x < x0+R and y0-R < y < y0+R around any danger
/// point (x0, y0), kept as a stamped lattice mask.
class DangerArea {
 public:
  void build(const Lattice& lat, std::span<const Cell> points, int radius);
  bool contains(Cell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_ &&
           stamp_[static_cast<std::size_t>(c.y) * width_ + c.x] == epoch_;
  }
  /// contains() for a cell of the lattice the area was built on, by its lattice index.
  bool contains_index(int index) const { return stamp_[static_cast<std::size_t>(index)] == epoch_; }
  int radius() const { return radius_; }
  const std::vector<Cell>& points() const { return points_; }
  /// The mask's raw form: lattice index i lies in the area when stamps()[i] == epoch().
  const std::uint32_t* stamps() const { return stamp_.data(); }
  std::uint32_t epoch() const { return epoch_; }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
  int width_ = 0, height_ = 0, radius_ = 0;
  std::vector<Cell> points_;
};

/// Where a mutation may act.
enum class MutationScope {
  DangerArea,  ///< DMIA-PP (Definition 4): anchored at a danger point, new cells inside the area
  WholePath,   ///< AIS-PP: anchored anywhere along the path, no area
  /// DMIA-PP's first plan (Step 1 sets s = 1 for the whole inappropriate P_0^M): every cell of
  /// each antibody is in danger, so the area follows the antibody. j is an occupied cell of the
  /// antibody when it has any (Definition 4's p_j = 1), else any of its cells; no area to keep.
  WholeAntibody,
};

/// The choices of the stochastic danger mutation (scenario keys `confine` and `stretch`).
struct StochasticRule {
  /// DangerArea scope only: every replaced and every new cell must lie in the area (the ablation),
  /// instead of the cut alone (Definition 4 read as where the mutation appears; the default).
  bool confine_to_area = false;
  /// Join the cut points through the via cell by obstacle-avoiding walks (walk.h), rejoining the
  /// old path at the first kept cell met; false: by lattice lines that may cross obstacles.
  bool walk = true;
  /// DMIA-PP: a mutated clone that still enters occupied cells is mutated again, once per danger
  /// point it has left (Step 4's danger mutation at every point where the antibody is 1), each
  /// mutation one evaluation; false: one mutation per clone (AIS-PP, the area ablation).
  bool per_danger_point = false;
};

/// The mutation and crossover operators with their scratch buffers (reused across calls: no heap
/// churn per generation once warm).
class Operators {
 public:
  /// The paper's danger mutation (Definition 4), no search in it: draw a danger index j
  /// (DangerArea: an occupied cell of the antibody inside the area, or once it has none any of
  /// its cells inside the area; WholePath: any index of the path), cut points a in [j-R, j-1]
  /// and b in [j+1, j+R], a random free via cell v in the square |x - x_j| < R, |y - y_j| < R,
  /// (with walks, half the time v = path[a]: a direct stretch), and replace path(a, b) by a new
  /// stretch path[a] -> v -> path[b]:
  /// - rule.walk: obstacle-avoiding walks (walk.h). A cut point inside an obstacle moves along
  ///   the path to the nearest free cell (a walk cannot start or end inside one), and the second
  ///   walk ends at the first kept cell after the cut that it meets. The stretch is feasible.
  /// - else: the lattice lines (straight_line()), which may cross obstacles (eq. 3 penalty).
  /// rule.confine_to_area (DangerArea): v, every replaced and every new cell lie in the area, so
  /// cells outside it never change; otherwise only j and the cut are the danger area's, and the
  /// stretch may leave the area. Loops with the kept part are removed. Scores the antibody
  /// (incrementally when no loop was cut) and counts one evaluation; hash is left stale. False
  /// if nothing changed (no evaluation counted).
  bool mutate_stochastic(Antibody& ab, MutationScope scope, int radius, const DangerArea& area,
                         ScoreContext& sc, Rng& rng, const StochasticRule& rule);

  /// The hybrid's repair mutation (dmia-repair): pick anchor indices j <= j2 (DangerArea: occupied
  /// cells of the antibody if it has any, as in Definition 4, else any of its cells inside the
  /// area; WholePath: one index, j2 = j; j2 - j <= 2R), pick a in [j-R, j-1] and b in [j2+1, j2+R],
  /// cut path(a, b) out and reconnect path[a] to path[b] by reconnect() (a local A*). DangerArea:
  /// [a, b] is shrunk so every replaced cell lies in the area, and every new cell does too. Updates
  /// f / violations / affinity incrementally and counts one evaluation (hash is left stale).
  /// False if nothing changed.
  bool mutate_repair(Antibody& ab, MutationScope scope, int radius, const DangerArea& area, ScoreContext& sc,
                     Rng& rng);

  /// The hybrid's deterministic seed (dmia-repair only; not a paper operator): cut the antibody
  /// from just before its first cell inside the area to just after its last one and reconnect
  /// the two kept ends by the direct least-affinity local A* (reconnect() without a via cell)
  /// through the area cells of the box around them (+- radius). The best detour that keeps
  /// everything outside [first, last] as it is; cells between them that lie outside the area
  /// are dropped. Scores incrementally, counts one evaluation and one search; refreshes the hash.
  /// False if the antibody has no cell in the area or the route found is the same.
  bool splice_area(Antibody& ab, int radius, const DangerArea& area, ScoreContext& sc, Rng& rng);

  /// Draws of a free via cell before mutate_stochastic() gives up.
  static constexpr int kViaDraws = 8;

  /// Local A* searches run so far (cache hits excluded); only mutate_repair() runs any.
  long searches_run() const { return searches_run_; }
  /// Moves taken by the stochastic operator's walks so far (cumulative).
  long walk_steps() const { return walker_.steps_taken(); }
  /// The walker, shared with the random initial path.
  ObstacleWalk& walker() { return walker_; }

  /// The randomised reconnection: a least-affinity route from path[a] to path[b] through the
  /// allowed cells of the box around `anchor` and `anchor2` (+- radius), either direct or through a random via cell
  /// (probability 1/2). Allowed: inside the lattice and the box, inside the area for DangerArea,
  /// and not a kept cell of the path (index <= a or > b), so no loop with the kept part can form;
  /// loops between the two legs are removed. Occupied cells and corner cuts may be used, at the
  /// eq. 3 penalty each, only when nothing free connects. Writes path[a..b]'s replacement
  /// (both ends included) to `segment`.
  /// (`allow_via` false: always direct, no draw.)
  bool reconnect(std::span<const Cell> path, int a, int b, Cell anchor, Cell anchor2, int radius,
                 MutationScope scope,
                 const DangerArea& area, ScoreContext& sc, Rng& rng, Path& segment, bool allow_via = true);

  /// Crossover: at a cell both antibodies visit (inside the area for DangerArea; confined to the
  /// area, also with as many outside cells before it in both, so no outside cell changes) after
  /// which they differ, swap their tails; loops that form are removed. Rescores both (two
  /// evaluations). False if no such cell (nothing scored).
  bool crossover(Antibody& x, Antibody& y, MutationScope scope, const DangerArea& area, ScoreContext& sc,
                 Rng& rng, bool confine_to_area);

  /// Forgets the remembered local searches; call whenever the lattice, cost or area may differ.
  void begin_run();

 private:
  struct Entry {
    double f, g;
    std::uint32_t state;
  };
  // The local search's open list: pops entries in exactly the order one binary heap over all of
  // them would (least f, then larger g, then lower state: a strict total order, since a state is
  // never queued twice with the same g), but cuts f into bands (a unit move's distance term) and
  // orders the band being drained only: sorted once when it is reached, with a heap beside it.
  // Bands not yet reached are unsorted lists in a ring; entries further out than the ring reaches
  // (eq. 3 penalties) wait in a list of their own until the ring comes near them.
  class OpenList {
   public:
    void start(double per_band, const Entry& first);
    void push(const Entry& e);
    // The next entry, skipping those `stale` says are (a band's stale entries are dropped before
    // its sort); false when none is left.
    template <class Stale>
    bool pop(Entry& out, Stale stale);

   private:
    // x leaves after y: lower f first, then the deeper entry, then the lower state.
    struct Later {
      bool operator()(const Entry& x, const Entry& y) const {
        if (x.f != y.f) return x.f > y.f;
        if (x.g != y.g) return x.g < y.g;
        return x.state > y.state;
      }
    };
    static constexpr std::int64_t kRing = 64;  // bands ahead of the current one, a power of 2
    std::int64_t band_of(double f) const;
    template <class Stale>
    bool advance(Stale stale);
    double per_band_ = 1.0;
    std::int64_t cur_ = 0;  // the band being drained
    // Band cur_ (and anything rounded below it): a stack sorted with the least on top, and a heap.
    std::vector<Entry> stack_, heap_;
    std::vector<std::vector<Entry>> ring_;  // band b in (cur_, cur_ + kRing) at slot b % kRing
    std::vector<Entry> far_;                // bands at or past cur_ + kRing
    std::int64_t far_min_ = 0;              // the least band in far_
    std::size_t in_ring_ = 0;
    std::int64_t top_ = 0;  // no ring entry lies past this band
  };
  // One (cell, incoming direction) state of the local search: its cost so far, its parent state
  // and the search that last wrote it, side by side (one cache line holds four states).
  struct Node {
    double g;
    std::int32_t parent;
    std::uint32_t stamp;
  };
  // The weights of the local search's moves, read once per search.
  struct SearchCosts {
    bool eight = true;
    double distance = 1.0, turn = 0.0, clearance = 0.0, penalty = 0.0, diag_extra = 0.0;
    double move[8] = {};  // the distance term of a move in each direction
    // The move p -> q in direction d (as step_cost, turns aside) with the eq. 3 penalty for what
    // makes it infeasible: entering an occupied cell (code bit 2), cutting a corner.
    double enter(const std::uint8_t* code, const double* clear, int p, int q, int d, int pw) const {
      double cost = move[d] + clearance * clear[q] + ((code[q] & 2) ? penalty : 0.0);
      if ((d & 1) && ((code[p + kDirX[d]] | code[p + kDirY[d] * pw]) & 2)) cost += penalty;
      return cost;
    }
  };
  // Per box cell: the least g with which any of its (cell, direction) states was expanded in
  // the search stamped `stamp` (the dominance test of search_states_in()).
  struct CellLeast {
    double g = 0.0;
    std::uint32_t stamp = 0;
  };
  std::vector<CellLeast> least_expanded_;
  SearchCosts search_costs(const ScoreContext& sc) const;
  // The exact least cost from each box cell to `target` over cells (turns left out), by a
  // backward A* towards `start` that goes on past the start until its key exceeds the cost of
  // the start's own route there (route_cost(): a bound on the search's answer); the cells it
  // settled are the only ones a cheaper route can pass. That cost, or infinity if the start is
  // not reached.
  // The clearance term of each cell it settles is read then (clear_; code bit 4 once known).
  double cell_costs_to(int start, int d0, int target, int out_dir, bool turn_states, const SearchCosts& k,
                       ScoreContext& sc);
  // The full cost (turns included when turn_states) of the route cell_costs_to() found from `start`.
  double route_cost(int start, int d0, int out_dir, bool turn_states, const SearchCosts& k) const;
  // The local A* with turn states (9 per cell) or cells only, its heuristic cell_costs_to()'s
  // exact cost over cells (plus one turn when the target is not straight ahead), never entering
  // a cell that pass did not settle nor queueing a state whose f exceeds its bound; the optimum
  // either way. The index of the target state reached, or -1.
  std::int64_t search_states(int p0, int d0, int target, int out_dir, bool turn_states, ScoreContext& sc);
  template <bool kEight, bool kTurns>
  std::int64_t search_states_in(int p0, int d0, int target, int out_dir, ScoreContext& sc);
  // Violations (occupied cells entered, corner cuts) along the route search_states() found.
  int route_violations(std::int64_t end_state, int pw) const;
  // Local A* over (cell, incoming direction) in the current box, remembered per run (cache_);
  // appends from..to to `out`
  // (without `from` if `skip_first`). out_dir: the fixed move after `to` (-1: none).
  bool search(Cell from, int in_dir, Cell to, int out_dir, ScoreContext& sc, Path& out, bool skip_first);
  bool search_uncached(Cell from, int in_dir, Cell to, int out_dir, ScoreContext& sc, Path& out);
  // Whether segment_ is path[a..b] as it is (the mutation would change nothing).
  bool segment_unchanged(const Path& p, int a, int b) const;
  // spliced_ = path[0, a) + segment_ + path(b, end).
  void build_spliced(const Path& p, int a, int b);
  // `ab` (whose path is the p that build_spliced() read) takes spliced_; f, violations and
  // affinity are updated from the moves that changed; counts one incremental evaluation.
  void take_spliced(Antibody& ab, int a, int b, ScoreContext& sc);
  // Whether padded cell `to` is reachable from `from` over free enterable cells (a flood fill).
  bool free_route(int from, int to, bool eight, int pw);

  // The current box, and per cell of it (with a one-cell ring) what a move into it meets.
  int bx0_ = 0, by0_ = 0, bw_ = 0, bh_ = 0;
  std::vector<std::uint8_t> codes_;
  std::vector<double> clear_;  // the clearance term B of the box cells settled so far, parallel to codes_
  std::vector<Node> nodes_;
  std::vector<double> h_;  // cell_costs_to(): per box cell, exact where h_stamp_ == h_epoch_ + 1
  std::vector<std::uint32_t> h_stamp_;
  std::uint32_t h_epoch_ = 0;
  std::vector<int> toward_;  // cell_costs_to(): the next cell of each cell's route to the target
  OpenList cell_open_;       // cell_costs_to()'s: f = key, g = cost to the target, state = cell
  // Relative slack on the bound, far above the rounding of a sum of a few thousand moves.
  static constexpr double kBoundSlack = 1e-9;
  std::uint32_t epoch_ = 0;
  OpenList open_;
  std::vector<std::uint32_t> flood_stamp_;
  std::uint32_t flood_epoch_ = 0;
  std::vector<int> flood_;
  // Local searches are deterministic given (box, blocked cells, ends, directions): converged
  // populations ask the same ones again and again, so results are remembered within a run.
  struct CacheEntry {
    std::uint64_t key = 0;
    std::uint32_t epoch = 0;
    bool found = false;
    Path cells;
  };
  static constexpr std::size_t kCacheSize = 1024;  // direct-mapped, a power of 2
  std::vector<CacheEntry> cache_;
  std::uint32_t cache_epoch_ = 0;
  std::uint64_t box_key_ = 0;
  Path segment_, spliced_, leg_;
  std::vector<int> seen_;          // remove_loops scratch
  std::vector<int> in_area_;       // mutate_repair: the path indices inside the area
  std::vector<std::uint32_t> pos_stamp_;
  std::vector<int> pos_;           // crossover: position of a cell in the other parent
  std::vector<int> outside_before_;  // crossover: cells outside the area before each index
  std::uint32_t pos_epoch_ = 0;
  long searches_run_ = 0;
  ObstacleWalk walker_;
};

/// eq. 4: N_i = Q * fitness_i / sum(fitness), rounded by largest remainder so the counts sum to
/// exactly `total` (equal shares if every fitness is 0).
void clone_counts(std::span<const double> fitness, int total, std::vector<int>& counts);

}  // namespace dmiasim
