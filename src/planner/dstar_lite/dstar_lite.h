// D* Lite (Koenig & Likhachev 2002, the optimised version of their Fig. 4) on exactly A*'s search
// graph: states (cell, incoming direction), edge cost step_cost(), moves move_allowed(). It keeps
// its search between solve() calls and repairs only what a changed cell or a moved start touches.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "planner/dstar_lite/key_queue.h"
#include "planner/planner.h"

namespace dmiasim {

class DStarLitePlanner final : public Planner {
 public:
  std::string_view name() const override { return "dstar-lite"; }

  /// Ignores request.memory and request.danger. A search from scratch first builds its potential
  /// (a Dijkstra over the cells, not counted in iterations; it polls the interrupt and the wall
  /// budget every 1024 cells and, stopped, leaves the search on the octile h). The search is kept while the goal, the lattice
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

  /// Queue entries its low part held when the last search began, keys that came below its last
  /// minimum (diagnostics; see key_queue.h): the changes and the moved start of a replan queue
  /// them; the search merges them into the radix heap before it expands anything.
  std::size_t low_queue_size() const { return low_at_start_; }

  /// Whether the keys use the static-map potential (see the .cc): false once a cell that was
  /// static when the search began has become free, until the search is started afresh.
  bool uses_potential() const { return use_potential_; }

  /// For tests and benchmarks: false keys every later search on the octile h alone (as a
  /// search that lost its potential does), to compare repairs with a fresh search that uses the
  /// same h. Takes effect at the next search from scratch. On by default.
  void set_potential(bool on) { potential_wanted_ = on; }

  /// Vertex expansions since the last reset (diagnostics).
  long total_expansions() const { return total_expansions_; }

  /// Searches started from scratch since construction (a new problem, or the restart rule of
  /// solve()); every one is D* Lite's own search, its expansions counted in iterations.
  long fresh_searches() const { return fresh_searches_; }

 private:
  using Key = QueueKey;

  void initialise(const Lattice& lat, const CostModel& m, Cell start, Cell goal, const Termination& term);
  void sync_occupancy(const Lattice& lat);
  bool same_band(const Lattice& lat) const;
  void move_start(Cell start);
  /// Returns false if the termination condition stopped it before the start was consistent.
  bool compute_shortest_path(const Termination& term, long& expansions);
  bool extract_path(Path& path) const;
  /// The path when the best moves run in a circle (moves that cost nothing): see the .cc.
  bool extract_by_ties(Path& path) const;
  void expand_direction_state(std::uint32_t u, std::size_t q);
  void prefetch_expansion(std::uint32_t s) const;

  double compute_rhs(std::uint32_t s, std::uint8_t& dir) const;
  double best_successor(std::uint32_t s, std::uint8_t& dir) const;
  void refresh_rhs(std::uint32_t s);
  void recompute_cell(std::size_t p);
  double cost(int in_dir, int dir, std::size_t to) const;
  bool is_goal(std::uint32_t s) const;
  bool has_out_edges(std::uint32_t s) const;
  bool move_open(std::size_t from, int dir) const;
  unsigned open_moves(std::size_t from) const;
  /// The heuristic h(a, b) from the start a to padded cell b (see the .cc, "The heuristic").
  double h_to(Cell a, std::size_t b) const;
  /// False (and no potential) when an interrupt or the wall budget stopped it.
  bool build_potential(const Lattice& lat, Cell from, const Termination& term);
  Key key_of(std::uint32_t s) const;
  Key key_with(std::uint32_t s, double min_g_rhs) const;
  void update_vertex(std::uint32_t s);
  void set_rhs(std::uint32_t s, double rhs);
  Cell cell_of(std::size_t p) const;
  std::size_t padded(Cell c) const;
  std::size_t cell_index(std::uint32_t s) const;   // the padded cell of state s
  int dir_of(std::uint32_t s) const;               // its incoming direction (kNoDir when slots_ == 1 or the start's)
  std::uint32_t state(std::size_t p, int d) const;  // the state of padded cell p entered by d (kNoDir: the start's)

  void rekey_all();

  bool initialised_ = false;
  CostModel model_;
  int width_ = 0, height_ = 0, pw_ = 0;  // lattice size; pw_ = padded row length
  Cell goal_, start_;
  std::size_t goal_p_ = 0;
  std::size_t start_p_ = 0;        // the padded cell of start_
  std::uint32_t start_state_ = 0;  // with directions, always the last state (see the .cc, "Layout")
  double km_ = 0.0;  // k_m: the sum of h(s_last, s_start) over the start's moves
  std::vector<std::uint8_t> occ_copy_;  // lattice occupancy at the last solve, row-major
  std::uint64_t seen_lineage_ = 0, seen_revision_ = 0;  // the lattice state occ_copy_ holds
  std::vector<std::uint8_t> grid_;      // padded cells: occupied / padding / near-obstacle bits
  /// The per-state arrays come from calloc: a first plan pays (in time and in resident memory)
  /// only for the pages its search touches. So each record is stored so that all-zero bytes
  /// mean its initial value (g = rhs = inf, no move). Record 0 starts on a 64-byte boundary.
  template <class T>
  class ZeroedArray {
   public:
    ZeroedArray() = default;
    ZeroedArray(const ZeroedArray&) = delete;
    ZeroedArray& operator=(const ZeroedArray&) = delete;
    ~ZeroedArray() { std::free(block_); }
    /// n records, every one initial (all bytes zero).
    void reset(std::size_t n);
    T& operator[](std::size_t i) { return data_[i]; }
    const T& operator[](std::size_t i) const { return data_[i]; }
    std::size_t size() const { return size_; }

   private:
    void* block_ = nullptr;  // what calloc gave
    T* data_ = nullptr;
    std::size_t size_ = 0;
  };
  /// A cost stored as its bits XOR those of +inf: zero bytes read as inf.
  struct Cost {
    std::uint64_t raw;
    operator double() const;
    Cost& operator=(double v);
    friend bool operator<(Cost a, Cost b) { return double(a) < double(b); }
  };
  /// A move stored XOR 0xFF: zero bytes read as no move (0xFF).
  struct Move {
    std::uint8_t raw;
    operator std::uint8_t() const { return static_cast<std::uint8_t>(raw ^ 0xFF); }
    Move& operator=(std::uint8_t v) {
      raw = static_cast<std::uint8_t>(v ^ 0xFF);
      return *this;
    }
  };
  struct Node {
    Cost g, rhs;  // side by side: the search reads both of a state together
  };
  ZeroedArray<Node> node_;              // per state = padded cell * 8 + incoming dir, the start's last (or the cell)
  ZeroedArray<Move> best_move_;         // per state: the move to its rhs-minimising successor
  /// A queue entry is live iff its state is inconsistent and the entry's k2 is its min(g, rhs):
  /// every change of that minimum queues a new entry, so each inconsistent state has a live one;
  /// an older live one (same k2, from before k_m grew) has a k1 no higher than the current key.
  struct LiveEntry {
    const Node* node = nullptr;
    template <class E>
    bool operator()(const E& e) const {
      const double g = node[e.state].g, rhs = node[e.state].rhs;
      return g != rhs && e.k2 == (g < rhs ? g : rhs);
    }
  };
  using Queue = KeyQueue<LiveEntry>;
  Queue queue_;                         // the open list U
  ZeroedArray<std::uint32_t> mark_;     // per padded cell, dedupes the cells to update
  std::uint32_t mark_epoch_ = 0;
  double cost_[9][8][2] = {};           // step_cost by (in_dir, dir, entered cell near an obstacle)
  double cost_by_dir_[8][2][9] = {};    // the same by (dir, near, in_dir): one move's costs side by side
  /// nav2's inflation band (clearance on): per padded cell its cost 0..252, empty without one;
  /// a cell not next to an obstacle adds band_charge_[cost] to column 0 of cost_.
  std::vector<std::uint8_t> band_;
  std::vector<std::uint8_t> band_source_;  // the lattice's band the search was built with
  double band_charge_[256] = {};
  int offset_[8] = {};                  // padded index step per direction
  int dir_step_ = 1;                    // 1: 8-connected, 2: 4-connected
  int slots_ = 8;                       // states per cell: 8 (and the start's apart), or 1 when turns cost nothing
  long total_expansions_ = 0;
  long fresh_searches_ = 0;
  std::size_t low_at_start_ = 0;
  /// Doubles in memory of their own that asks for transparent huge pages: every page of it is
  /// written (the potential covers the map), so 2 MiB pages cost no extra memory and save the
  /// page faults of 4 KiB ones (thousands per first plan on a big map).
  class HugePageDoubles {
   public:
    HugePageDoubles() = default;
    HugePageDoubles(const HugePageDoubles&) = delete;
    HugePageDoubles& operator=(const HugePageDoubles&) = delete;
    ~HugePageDoubles();
    void assign(std::size_t n, double value);
    void clear();
    double& operator[](std::size_t i) { return data_[i]; }
    double operator[](std::size_t i) const { return data_[i]; }

   private:
    void* map_ = nullptr;
    std::size_t map_bytes_ = 0;
    double* data_ = nullptr;
  };
  HugePageDoubles potential_;  // per padded cell: turn-free cost from the first start on the static map
  bool use_potential_ = false;
  bool potential_wanted_ = true;
  bool rekey_pending_ = false;     // the heuristic changed: every key is recomputed first
  bool check_extraction_ = false;
};

}  // namespace dmiasim
