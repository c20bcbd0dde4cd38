// D* Lite (Koenig & Likhachev 2002, the optimised version of their Fig. 4) on exactly A*'s search
// graph: states (cell, incoming direction), edge cost step_cost(), moves move_allowed(). It keeps
// its search between solve() calls and repairs only what a changed cell or a moved start touches.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/planner.h"

namespace dmiasim {

class DStarLitePlanner final : public Planner {
 public:
  std::string_view name() const override { return "dstar-lite"; }

  /// Ignores request.memory and request.danger. The search is kept while the goal, the lattice
  /// size and the cost model stay the same; changed cells come from the lattice's change history
  /// when it still reaches back to the previous call (Lattice::changes_since), else from diffing
  /// its occupancy against the planner's copy, and a moved start is handled
  /// with the k_m key modifier. Honours request.termination (iterations = vertex expansions of
  /// this call; the budget and Termination::interrupted(), i.e. SIGINT/SIGTERM, are polled every
  /// 1024 expansions): a hit gives Timeout and the next call resumes the interrupted search.
  PlanResult solve(const PlanRequest& request) override;

  /// Forgets the search: the next solve() starts from scratch.
  void reset() override;

  /// The cost of the edge from (from, in_dir) moving in direction dir, as this planner sees it
  /// on its copy of the lattice from the last solve() (infinity if the move is not allowed).
  /// For tests: it must agree with move_allowed() and step_cost() on that lattice.
  double edge_cost(Cell from, int in_dir, int dir) const;

  /// For tests: every solve() also extracts the path the slow way (argmin over all successors at
  /// every step) and throws std::logic_error if it differs from the fast one.
  void set_check_extraction(bool on) { check_extraction_ = on; }

  /// Queued states held in the far, unsorted part of the queue (diagnostics; see heap_set()).
  std::size_t far_queue_size() const { return cold_.size(); }

  /// Vertex expansions since the last reset (diagnostics).
  long total_expansions() const { return total_expansions_; }

 private:
  struct Key {
    double k1, k2;
  };
  struct Entry {
    Key key;
    std::uint32_t state;
  };

  void initialise(const Lattice& lat, const CostModel& m, Cell start, Cell goal);
  void sync_occupancy(const Lattice& lat);
  void move_start(Cell start);
  /// Returns false if the termination condition stopped it before the start was consistent.
  bool compute_shortest_path(const Termination& term, long& expansions);
  bool extract_path(Path& path) const;

  double compute_rhs(std::uint32_t s, std::uint8_t& dir) const;
  double best_successor(std::uint32_t s, std::uint8_t& dir) const;
  void refresh_rhs(std::uint32_t s);
  void recompute_cell(std::size_t p);
  double cost(int in_dir, int dir, std::size_t to) const;
  bool is_goal(std::uint32_t s) const;
  bool has_out_edges(std::uint32_t s) const;
  bool move_open(std::size_t from, int dir) const;
  Key key_of(std::uint32_t s) const;
  Key key_with(std::uint32_t s, double min_g_rhs) const;
  void update_vertex(std::uint32_t s);
  void set_rhs(std::uint32_t s, double rhs);
  Cell cell_of(std::size_t p) const;
  std::size_t padded(Cell c) const;
  std::size_t cell_index(std::uint32_t s) const;   // the padded cell of state s
  int dir_of(std::uint32_t s) const;               // its incoming direction (kNoDir when slots_ == 1)
  std::uint32_t state(std::size_t p, int d) const;  // the state of padded cell p entered by d

  // The queue: an indexed 4-ary min-heap on (k1, k2, state), the state breaking ties
  // deterministically, plus an unsorted far part (see heap_set() in the .cc).
  static bool less(const Entry& a, const Entry& b) {
    if (a.key.k1 != b.key.k1) return a.key.k1 < b.key.k1;
    if (a.key.k2 != b.key.k2) return a.key.k2 < b.key.k2;
    return a.state < b.state;
  }
  void heap_set(std::uint32_t s, Key k);
  void heap_remove(std::uint32_t s);
  void sift_up(std::size_t i);
  void sift_down(std::size_t i);
  void rekey_all(double at);
  void queue_remove(std::uint32_t s);
  void cold_erase(std::size_t i);
  void refill();

  bool initialised_ = false;
  CostModel model_;
  int width_ = 0, height_ = 0, pw_ = 0;  // lattice size; pw_ = padded row length
  Cell goal_, start_;
  std::size_t goal_p_ = 0;
  std::uint32_t start_state_ = 0;
  double km_ = 0.0;  // k_m: the sum of h(s_last, s_start) over the start's moves
  std::vector<std::uint8_t> occ_copy_;  // lattice occupancy at the last solve, row-major
  std::uint64_t seen_lineage_ = 0, seen_revision_ = 0;  // the lattice state occ_copy_ holds
  std::vector<std::uint8_t> grid_;      // padded cells: occupied / padding / near-obstacle bits
  struct Node {
    double g, rhs;  // side by side: the search reads both of a state together
  };
  std::vector<Node> node_;              // per state = padded cell * 9 + incoming dir (or the cell)
  std::vector<std::uint8_t> best_move_;  // per state: the move to its rhs-minimising successor
  std::vector<std::int32_t> heap_pos_;  // index in heap_, -1 when not queued, <= -2 in cold_
  std::vector<Entry> heap_;             // the hot part of the queue (see heap_set())
  std::vector<Entry> cold_;             // the far part: unsorted, every k1 above bound_
  double bound_ = 0.0;
  double bound_margin_ = 0.0;
  std::size_t hot_limit_ = 0;           // heap_ size that triggers a new split
  std::vector<std::uint32_t> mark_;     // per padded cell, dedupes the cells to update
  std::uint32_t mark_epoch_ = 0;
  double cost_[9][8][2] = {};           // step_cost by (in_dir, dir, entered cell near an obstacle)
  int offset_[8] = {};                  // padded index step per direction
  int dir_step_ = 1;                    // 1: 8-connected, 2: 4-connected
  int slots_ = 9;                       // states per cell: 9, or 1 when turns cost nothing
  long total_expansions_ = 0;
  bool check_extraction_ = false;
};

}  // namespace dmiasim
