#include "planner/dstar_lite/dstar_lite.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <new>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>

#include <sys/mman.h>

#include "lattice/lattice.h"
#include "planner/half_move_bands.h"

// The graph. A state is (cell, incoming direction d in 0..7), plus (start cell, kNoDir) for the
// robot, exactly as A* searches. The edge (c, d_in) -> (c + dir(d), d) exists when move_allowed()
// and costs step_cost(d_in, d, c + dir(d)); the turn term is why the direction must be in the state.
//
// The backward search. D* Lite computes g(s) = cost from s to the goal, searching from the goal
// towards the start. Every (goal, d) state is a goal: a path ends as soon as it enters the goal
// cell, whatever the direction. Rather than a virtual goal joined by zero-cost edges, all of them
// are goals with rhs = 0 (the same thing with the virtual node folded in). The predecessors of
// (c', d) all sit in the one cell c = c' - dir(d): (c, d_in) for every d_in, plus (c, kNoDir) when
// c is the start. Successors of (c, d_in) are (c + dir(d), d) for the allowed moves d.
//
// The start. Only the current start's kNoDir state is part of the graph. When the robot moves,
// k_m grows by h(old start, new start) (the key modifier of the paper), the old start state is
// dropped from the queue and the new one gets g = inf and a fresh rhs from its successors.
//
// Layout. A state's g and rhs are one 16-byte record; the 8 direction states of a cell are side
// by side, cell after cell (state p * 8 + d of padded cell p), the array on a 64-byte boundary,
// so the predecessors of a state, which all sit in one cell, are read from exactly two cache
// lines (a ninth slot per cell for kNoDir made it 144 bytes, three lines most of the time). The
// start's kNoDir state, the only one in the graph, is the record after all the cells'; when the
// robot moves, the same record becomes the new start's state. With one state per cell (free
// turns, below) the state is the cell.
//
// Occupied cells. No move enters one, so their states are unreachable; they are given no out
// edges (rhs = inf) and, when their cell becomes occupied, g = inf at once (no rhs reads it, see
// recompute_cell()), so they are never expanded; except the start state: the robot's own cell
// may be occupied and it may still leave it.
//
// Free turns. With w_turn = 0 no cost depends on the incoming direction, so the 8 direction
// states of a cell would carry the same g: the search then has one state per cell (slots_ = 1,
// as A* does), whose predecessors are the states of its open neighbours.
//
// Changes. A cell x changing occupancy changes: the moves into x; the diagonal moves that cut
// x's corner; and the clearance term of the moves into x's 8 neighbours. All those edges leave
// cells within Chebyshev distance 2 of x, so every state of that 5x5 block gets its rhs recomputed.
// The changed cells come from the lattice's own history of flips (Lattice::changes_since) when it
// reaches back to the previous call, else from diffing its occupancy against our copy.
//
// The heuristic. The keys need h(a, b) <= the cost of the cheapest path from cell a (the start) to
// cell b, and the triangle inequality h(a, c) <= h(a, b) + h(b, c) (so that old keys stay lower
// bounds after the start moves and k_m grows by h(old start, new start)). The distance-only
// octile h of cost/cost.h has both, but ignores the clearance term, most of F on a cluttered map.
// So the keys use H(a, b) = max(octile(a, b), pi(b) - pi(a)), pi being the turn-free cost from
// the first start s0 on the static map (a Dijkstra over cells when the search begins):
//  - pi is a feasible potential of the static map's cell graph: pi(b) <= pi(a) + c(a -> b) for
//    every move that map allows out of a reached cell a. The live lattice only adds occupied
//    cells to it (moving bodies), which removes moves and adds clearance charges, so every
//    move it allows costs at least as much, turns only add: pi(b) - pi(a) <= the cheapest
//    path's cost from a to b, on the live graph too. Where pi(a) is infinite (a was never
//    reached: statically occupied, or cut off) the term is dropped (-inf); where only pi(b) is,
//    b cannot be reached from a at all and H = inf is exact.
//  - pi(c) - pi(a) = (pi(b) - pi(a)) + (pi(c) - pi(b)), and max() of two functions with the
//    triangle inequality has it too; so does the rule for the infinite cases (checked case by
//    case: an infinite left side needs pi(a) finite and pi(c) infinite, and then one of the
//    two terms on the right is infinite as well).
//  - Consistency for the backward search, H(s, x) <= c(x -> y) + H(s, y), is the same
//    inequality.
// The one change that breaks it is a cell static at the start of the search becoming free (a
// GPPC patch, a test toggling static cells): the keys then fall back to the octile h for the
// rest of the search, all of them recomputed at once (the heuristic is only an order: g and
// rhs do not depend on it, so LPA*'s invariants hold with the new keys). So does a start that
// pi does not reach while the previous one was reached (h(old, new) would be infinite).
//
// Speed. Between replans the planner's memory is usually cold (in the benchmark A* runs in
// between), so the work is arranged to touch little of it: the queue (key_queue.h) is a radix
// heap on the exact (k1, k2) that appends and never sifts, with a small binary heap for the keys
// that come below its minimum (a repair's), and no per-state queue position: an entry is told
// stale from the state's own g and rhs (LiveEntry); an entry queued since the start last moved
// carries the current key (its epoch says so) and is not re-keyed when it surfaces, and stale keys
// are refreshed all at once when many surface (compute_shortest_path()); while one state is
// expanded, the records of the next tied one are prefetched; rhs updates that change nothing, or
// leave min(g, rhs) as it was, do not touch the queue (set_rhs()); and the path is read from a
// per-state best move instead of re-examining every successor (extract_path()), which also tells
// an underconsistent expansion its dependents without reading their records. None of this
// changes which states are expanded, or in what order: the queue gives the least (k1, k2, state)
// as an indexed heap would. Two things do spare expansions, exactly: a cell that becomes occupied
// has its states settled at inf at once (recompute_cell()), and an underconsistent state's own
// rhs is not recomputed (expand_direction_state()).

namespace dmiasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSlots = 9;              // incoming directions 0..7 and kNoDir
constexpr int kCellStates = 8;         // a cell's direction states, side by side (the start's kNoDir state lives apart)
constexpr std::uint8_t kOcc = 1;       // occupied on the lattice
constexpr std::uint8_t kPad = 2;       // the ring of padding around the lattice
constexpr std::uint8_t kNear = 4;      // 8-adjacent to an occupied cell (clearance term B)
constexpr std::uint8_t kStatic0 = 8;   // static on the lattice when the search began (the potential's map)
constexpr std::uint8_t kBlocked = kOcc | kPad;
constexpr long kCheckEvery = 1024;     // expansions between wall-clock checks
constexpr std::uint8_t kNoMove = 0xFF;  // best_move_ of a state with no finite successor
constexpr int kSingleRecomputeMax = 2;  // dependent states recomputed one by one, more: the cell at once
constexpr long kRekeyAllAfter = 256;   // stale keys in one call before the whole queue is re-keyed

bool same_model(const CostModel& a, const CostModel& b) {
  return a.connectivity == b.connectivity && a.metric == b.metric && a.weights.distance == b.weights.distance &&
         a.weights.turn == b.weights.turn && a.weights.clearance == b.weights.clearance;
}

// Sets `near` on every cell of the padded grid g (rows of pw cells, the outer ring padding) that
// has none of the bits `skip` and an 8-neighbour with the bit `src`: byte ORs along whole rows,
// then of the rows above and below, instead of 8 reads and a branch per cell.
void mark_near(std::vector<std::uint8_t>& g, std::size_t pw, std::uint8_t src, std::uint8_t skip, std::uint8_t near) {
  const std::size_t rows = g.size() / pw;
  std::vector<std::uint8_t> across(g.size(), 0);  // per cell: src of it or its left or right neighbour
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint8_t* row = g.data() + r * pw;
    std::uint8_t* out = across.data() + r * pw;
    for (std::size_t x = 1; x + 1 < pw; ++x)
      out[x] = static_cast<std::uint8_t>((row[x - 1] | row[x] | row[x + 1]) & src);
  }
  for (std::size_t r = 1; r + 1 < rows; ++r) {
    std::uint8_t* row = g.data() + r * pw;
    const std::uint8_t* up = across.data() + (r - 1) * pw;
    const std::uint8_t* down = across.data() + (r + 1) * pw;
    for (std::size_t x = 1; x + 1 < pw; ++x) {
      // The cell itself is not its own neighbour: its row contributes only x - 1 and x + 1.
      const bool hit = ((up[x] | down[x] | row[x - 1] | row[x + 1]) & src) != 0 && (row[x] & skip) == 0;
      row[x] = static_cast<std::uint8_t>(row[x] | (hit ? near : 0));
    }
  }
}

}  // namespace

template <class T>
void DStarLitePlanner::ZeroedArray<T>::reset(std::size_t n) {
  static_assert(std::is_trivially_copyable_v<T> && 64 % alignof(T) == 0);
  constexpr std::size_t kLine = 64;
  std::free(block_);
  block_ = nullptr;
  data_ = nullptr;
  size_ = 0;
  block_ = std::calloc(std::max<std::size_t>(n, 1) * sizeof(T) + kLine, 1);
  if (!block_) throw std::bad_alloc();
  // A cell's 8 direction records (128 bytes) then fill two cache lines, not three.
  const auto a = reinterpret_cast<std::uintptr_t>(block_);
  data_ = reinterpret_cast<T*>((a + kLine - 1) / kLine * kLine);
  size_ = n;
}

DStarLitePlanner::HugePageDoubles::~HugePageDoubles() { clear(); }

void DStarLitePlanner::HugePageDoubles::clear() {
  if (map_) munmap(map_, map_bytes_);
  map_ = nullptr;
  map_bytes_ = 0;
  data_ = nullptr;
}

void DStarLitePlanner::HugePageDoubles::assign(std::size_t n, double value) {
  clear();
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  map_bytes_ = std::max<std::size_t>(n, 1) * sizeof(double) + kHuge;  // room to start on a 2 MiB boundary
  map_ = mmap(nullptr, map_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map_ == MAP_FAILED) {
    map_ = nullptr;
    throw std::bad_alloc();
  }
  const auto a = reinterpret_cast<std::uintptr_t>(map_);
  const std::uintptr_t aligned = (a + kHuge - 1) / kHuge * kHuge;
  madvise(reinterpret_cast<void*>(aligned), map_bytes_ - (aligned - a), MADV_HUGEPAGE);  // advice only
  data_ = reinterpret_cast<double*>(aligned);
  std::fill(data_, data_ + n, value);
}

namespace {
constexpr std::uint64_t kInfBits = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
}  // namespace

inline DStarLitePlanner::Cost::operator double() const { return std::bit_cast<double>(raw ^ kInfBits); }
inline DStarLitePlanner::Cost& DStarLitePlanner::Cost::operator=(double v) {
  raw = std::bit_cast<std::uint64_t>(v) ^ kInfBits;
  return *this;
}

inline Cell DStarLitePlanner::cell_of(std::size_t p) const {
  return {static_cast<int>(p % static_cast<std::size_t>(pw_)) - 1,
          static_cast<int>(p / static_cast<std::size_t>(pw_)) - 1};
}

inline std::size_t DStarLitePlanner::padded(Cell c) const {
  return static_cast<std::size_t>(c.y + 1) * static_cast<std::size_t>(pw_) + static_cast<std::size_t>(c.x + 1);
}

// slots_ is 1 or kCellStates; the branch keeps the division by a constant (a shift). With
// directions, the start's kNoDir state is the one after every cell's (start_state_).
inline std::size_t DStarLitePlanner::cell_index(std::uint32_t s) const {
  if (slots_ == 1) return s;
  return s == start_state_ ? start_p_ : s / kCellStates;
}

inline int DStarLitePlanner::dir_of(std::uint32_t s) const {
  if (slots_ == 1 || s == start_state_) return kNoDir;
  return static_cast<int>(s % kCellStates);
}

// d = kNoDir: the start's own state (p its cell).
inline std::uint32_t DStarLitePlanner::state(std::size_t p, int d) const {
  if (slots_ == 1) return static_cast<std::uint32_t>(p);
  if (d == kNoDir) return start_state_;
  return static_cast<std::uint32_t>(p * kCellStates + static_cast<std::size_t>(d));
}

// A goal state is a direction state of the goal cell (the start, not a goal, is never there).
inline bool DStarLitePlanner::is_goal(std::uint32_t s) const {
  return cell_index(s) == goal_p_ && (slots_ == 1 || s != start_state_);
}

inline bool DStarLitePlanner::has_out_edges(std::uint32_t s) const {
  return !(grid_[cell_index(s)] & kOcc) || s == start_state_;
}

// move_allowed() on the padded grid: the target free and, diagonally, no corner cut.
inline bool DStarLitePlanner::move_open(std::size_t from, int dir) const {
  const std::size_t to = from + static_cast<std::size_t>(offset_[dir]);
  if (grid_[to] & kBlocked) return false;
  if (dir & 1) {
    const std::size_t side_x = from + static_cast<std::size_t>(kDirX[dir]);
    const std::size_t side_y = from + static_cast<std::size_t>(kDirY[dir] * pw_);
    if ((grid_[side_x] | grid_[side_y]) & kBlocked) return false;
  }
  return true;
}

// move_open() for every direction at once, bit d for direction d (the orthogonal ones only when
// 4-connected): the 8 neighbours' blocked bits, and a diagonal needs its two sides, directions
// d - 1 and d + 1, open as well. Without a branch per direction.
inline unsigned DStarLitePlanner::open_moves(std::size_t from) const {
  unsigned open = 0;
  for (int d = 0; d < 8; ++d) {
    open |= static_cast<unsigned>((grid_[from + static_cast<std::size_t>(offset_[d])] & kBlocked) == 0) << d;
  }
  const unsigned left = ((open << 1) | (open >> 7)) & 0xFFu;   // bit d: direction d - 1 open
  const unsigned right = ((open >> 1) | (open << 7)) & 0xFFu;  // bit d: direction d + 1 open
  const unsigned mask = (open & 0x55u) | (open & left & right & 0xAAu);
  return dir_step_ == 1 ? mask : mask & 0x55u;
}

inline double DStarLitePlanner::cost(int in_dir, int dir, std::size_t to) const {
  if (grid_[to] & kNear) return cost_[in_dir][dir][1];
  return band_.empty() ? cost_[in_dir][dir][0] : cost_[in_dir][dir][0] + band_charge_[band_[to]];
}

double DStarLitePlanner::edge_cost(Cell from, int in_dir, int dir) const {
  assert(initialised_ && in_dir >= 0 && in_dir <= kNoDir && dir >= 0 && dir < 8);
  if (from.x < 0 || from.y < 0 || from.x >= width_ || from.y >= height_) return kInf;
  if ((dir & 1) && model_.connectivity == Connectivity::Four) return kInf;
  const std::size_t p = padded(from);
  if (!move_open(p, dir)) return kInf;
  return cost(in_dir, dir, p + static_cast<std::size_t>(offset_[dir]));
}

// rhs(s) = min over successors s' of c(s, s') + g(s') (paper eq. for rhs; 0 at the goals), and
// in dir the move to the minimising successor, the lowest on ties (kNoMove if none is finite).
double DStarLitePlanner::compute_rhs(std::uint32_t s, std::uint8_t& dir) const {
  dir = kNoMove;
  if (is_goal(s)) return 0.0;
  if (!has_out_edges(s)) return kInf;
  return best_successor(s, dir);
}

// min over the open moves d of c(s, s + d) + g(s + d), and the lowest minimising d (kNoMove if
// none is finite).
double DStarLitePlanner::best_successor(std::uint32_t s, std::uint8_t& dir) const {
  dir = kNoMove;
  const std::size_t p = cell_index(s);
  const int in_dir = dir_of(s);
  double best = kInf;
  for (unsigned moves = open_moves(p); moves != 0; moves &= moves - 1) {  // ascending d
    const int d = std::countr_zero(moves);
    const std::size_t q = p + static_cast<std::size_t>(offset_[d]);
    const double v = cost(in_dir, d, q) + node_[state(q, d)].g;
    if (v < best) {
      best = v;
      dir = static_cast<std::uint8_t>(d);
    }
  }
  return best;
}

// rhs and the best move recomputed; UpdateVertex only if rhs changed (see set_rhs()).
inline void DStarLitePlanner::refresh_rhs(std::uint32_t s) {
  std::uint8_t dir;
  const double rhs = compute_rhs(s, dir);
  best_move_[s] = dir;
  set_rhs(s, rhs);
}

// H(a, b) of "The heuristic" above.
inline double DStarLitePlanner::h_to(Cell a, std::size_t b) const {
  const double octile = heuristic(model_, a, cell_of(b));
  if (!use_potential_) return octile;
  const double pa = potential_[padded(a)];
  if (pa == kInf) return octile;
  return std::max(octile, potential_[b] - pa);  // inf when b is out of pi's reach
}

// pi: the turn-free cost from `from` over the static cells of `lat` (Dijkstra over cells, the
// moves and clearance rule of step_cost(), occupancy = static cells only).
bool DStarLitePlanner::build_potential(const Lattice& lat, Cell from, const Termination& term) {
  const Stopwatch clock;
  const std::vector<std::uint8_t>& st = lat.static_cells();
  const std::size_t cells = grid_.size();
  constexpr std::uint8_t kS = 1, kP = 2, kN = 4, kDone = 8;  // static, padding, next to a static cell, settled
  std::vector<std::uint8_t> sg(cells, kP);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      sg[padded(Cell{x, y})] = st[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + x] ? kS : 0;
    }
  }
  if (model_.weights.clearance != 0.0) mark_near(sg, static_cast<std::size_t>(pw_), kS, kS | kP, kN);
  potential_.assign(cells, kInf);
  // The loop's fields in locals (its stores would make the compiler read them again).
  int off[8];
  std::copy_n(offset_, 8, off);
  const int w = pw_;
  const bool diagonals = dir_step_ == 1;
  double clear_cost[8], near_cost[8];
  for (int d = 0; d < 8; ++d) {
    clear_cost[d] = cost_[kNoDir][d][0];
    near_cost[d] = cost_[kNoDir][d][1];
  }
  const std::uint8_t* const band = band_.empty() ? nullptr : band_.data();
  // The moves out of p on the static map, bit d for direction d: as open_moves() on grid_, less
  // those into cells with `skip` set (a settled cell's label is final: no move can lower it).
  auto moves_from = [&](std::size_t p, std::uint8_t skip) {
    unsigned open = 0, settled = 0;
    for (int d = 0; d < 8; ++d) {
      const std::uint8_t c = sg[p + static_cast<std::size_t>(off[d])];
      open |= static_cast<unsigned>((c & (kS | kP)) == 0) << d;
      settled |= static_cast<unsigned>((c & skip) != 0) << d;
    }
    const unsigned left = ((open << 1) | (open >> 7)) & 0xFFu;
    const unsigned right = ((open >> 1) | (open << 7)) & 0xFFu;
    const unsigned mask = ((open & 0x55u) | (open & left & right & 0xAAu)) & ~settled;
    return diagonals ? mask : mask & 0x55u;
  };
  // Relaxes the moves out of p, settled at g, except into cells with `skip` set; push(v, q)
  // queues q at its new label v. The sums are the same in every variant below, so each gives the
  // same labels to the bit.
  auto relax_from = [&](std::size_t p, double g, std::uint8_t skip, auto&& push) {
    for (unsigned m = moves_from(p, skip); m != 0; m &= m - 1) {
      const int d = std::countr_zero(m);
      const std::size_t q = p + static_cast<std::size_t>(off[d]);
      const double v = g + ((sg[q] & kN) ? near_cost[d] : band ? clear_cost[d] + band_charge_[band[q]] : clear_cost[d]);
      if (v < potential_[q]) {
        potential_[q] = v;
        push(v, q);
      }
    }
  };
  double cheapest = kInf, dearest = 0.0;
  for (int d = 0; d < 8; d += dir_step_) {
    cheapest = std::min(cheapest, clear_cost[d]);
    dearest = std::max({dearest, near_cost[d], clear_cost[d] + (band ? band_charge_[255] : 0.0)});
  }
  const std::size_t s0 = padded(from);
  potential_[s0] = 0.0;
  long pops = 0;
  auto stopped = [&] {
    return ++pops % kCheckEvery == 0 && (term.interrupted() || clock.elapsed_ms() > term.budget_ms);
  };
  // Half-move bands (planner/half_move_bands.h): a cell popped from the band being drained is
  // final, so its first pop is its only expansion (a done bit skips the rest), an entry is its
  // cell alone, and the labels are a sorted Dijkstra's to the bit.
  if (const std::size_t slots = HalfMoveBands<std::uint32_t>::ring_slots(cheapest, dearest); slots > 0) {
    std::vector<std::vector<std::uint32_t>> ring(slots);
    HalfMoveBands<std::uint32_t> bands(ring, cheapest);
    bands.start(0.0);
    bands.push(0.0, static_cast<std::uint32_t>(s0));
    auto push = [&](double v, std::size_t q) {
      bands.push(v, static_cast<std::uint32_t>(q));
      // The rows above and below q, which its expansion reads a few bands later: the wavefront
      // reaches them first here, so they are not yet in cache.
      __builtin_prefetch(&potential_[q - static_cast<std::size_t>(w)]);
      __builtin_prefetch(&potential_[q + static_cast<std::size_t>(w)]);
    };
    while (!bands.empty()) {
      const std::size_t p = bands.pop();
      if (sg[p] & kDone) continue;  // an older entry of a cell already settled
      if (stopped()) {
        potential_.clear();
        return false;  // the search goes on with the octile h
      }
      sg[p] |= kDone;
      relax_from(p, potential_[p], kDone, push);
    }
  } else {
    // A move that costs nothing (w_distance = 0), or one that spans too many bands: one binary
    // heap, improved cells pushed again and stale entries skipped.
    using Item = std::pair<double, std::uint32_t>;
    std::vector<Item> heap;
    auto later = [](const Item& a, const Item& b) { return a.first > b.first; };
    auto push = [&](double v, std::size_t q) {
      heap.push_back({v, static_cast<std::uint32_t>(q)});
      std::push_heap(heap.begin(), heap.end(), later);
    };
    push(0.0, s0);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), later);
      const Item it = heap.back();
      heap.pop_back();
      if (it.first > potential_[it.second]) continue;  // stale
      if (stopped()) {
        potential_.clear();
        return false;
      }
      relax_from(it.second, it.first, 0, push);
    }
  }
  for (std::size_t p = 0; p < cells; ++p) {
    if (sg[p] & kS) grid_[p] |= kStatic0;
  }
  use_potential_ = true;
  return true;
}

// CalculateKey: [min(g, rhs) + h(s_start, s) + k_m; min(g, rhs)].
inline DStarLitePlanner::Key DStarLitePlanner::key_of(std::uint32_t s) const {
  return key_with(s, std::min(node_[s].g, node_[s].rhs));
}

// The same from m = min(g, rhs). A queued entry's k2 is always that (every change of g or rhs
// of a queued state re-keys it), so a key is refreshed without touching node_.
inline DStarLitePlanner::Key DStarLitePlanner::key_with(std::uint32_t s, double m) const {
  return {m + h_to(start_, cell_index(s)) + km_, m};
}

// UpdateVertex, queue part: queued with its key iff inconsistent.
void DStarLitePlanner::update_vertex(std::uint32_t s) {
  if (node_[s].g != node_[s].rhs) {
    queue_.set(s, key_of(s));
  }  // else consistent: its entries are stale (LiveEntry)
}

// A new rhs, and UpdateVertex only if it changed: with g and rhs as they were, the state's queue
// membership is right already and its key at worst stale, which the search tolerates. Nor when
// g stays below rhs: min(g, rhs) is g before and after, so the state's live entry stays live
// with its key (a new one would only leave a stale entry behind).
inline void DStarLitePlanner::set_rhs(std::uint32_t s, double rhs) {
  const double old = node_[s].rhs;
  if (old == rhs) return;
  node_[s].rhs = rhs;
  const double g = node_[s].g;
  if (g < old && g < rhs) return;
  update_vertex(s);
}

// Every queued key recomputed for the current start and k_m (the queue rebuilt in O(n)).
void DStarLitePlanner::rekey_all() {
  queue_.rekey([this](std::uint32_t s, double m) { return key_with(s, m); });
}

void DStarLitePlanner::reset() {
  initialised_ = false;
  queue_.clear();
  km_ = 0.0;
  total_expansions_ = 0;
}

// Initialize() of the paper, plus our own padded copy of the lattice.
void DStarLitePlanner::initialise(const Lattice& lat, const CostModel& m, Cell start, Cell goal,
                                  const Termination& term) {
  ++fresh_searches_;
  model_ = m;
  width_ = lat.width();
  height_ = lat.height();
  pw_ = width_ + 2;
  const std::size_t cells = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(height_ + 2);
  dir_step_ = m.connectivity == Connectivity::Eight ? 1 : 2;
  for (int d = 0; d < 8; ++d) offset_[d] = kDirY[d] * pw_ + kDirX[d];

  // The edge costs straight from step_cost(): on a probe lattice its centre (1,1) is clear of
  // obstacles, on the other it has an occupied corner. step_cost sees the lattice only through that.
  Lattice clear_probe(3, 3, 1.0), near_probe(3, 3, 1.0);
  near_probe.set_static(Cell{0, 0}, true);
  for (int in = 0; in < kSlots; ++in) {
    for (int d = 0; d < 8; ++d) {
      cost_[in][d][0] = step_cost(m, clear_probe, in, d, Cell{1, 1});
      cost_[in][d][1] = step_cost(m, near_probe, in, d, Cell{1, 1});
      cost_by_dir_[d][0][in] = cost_[in][d][0];
      cost_by_dir_[d][1][in] = cost_[in][d][1];
    }
  }

  occ_copy_ = lat.occupancy();
  seen_lineage_ = lat.lineage();
  seen_revision_ = lat.revision();
  grid_.assign(cells, kPad);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      grid_[padded(Cell{x, y})] = occ_copy_[static_cast<std::size_t>(y * width_ + x)] ? kOcc : 0;
    }
  }
  // The near bit only selects the clearance term: without it, both cost_ columns are equal.
  // near_obstacle() on the padded grid (the padding is not an obstacle).
  if (m.weights.clearance != 0.0) mark_near(grid_, static_cast<std::size_t>(pw_), kOcc, kPad, kNear);
  // nav2's inflation band, padded: static for the whole search (moving bodies do not add to it),
  // so changes never touch it; a lattice with another band starts the search afresh (solve()).
  band_.clear();
  band_source_.clear();
  if (m.weights.clearance != 0.0 && lat.has_clearance_band()) {
    band_source_ = lat.clearance_band();
    band_.assign(cells, 0);
    for (int y = 0; y < height_; ++y) {
      std::copy_n(band_source_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_), width_,
                  band_.data() + padded(Cell{0, y}));
    }
    // step_cost()'s charge, w_clearance * (band cost / kBandCostFull), added to the clear column.
    for (int b = 0; b < 256; ++b) band_charge_[b] = m.weights.clearance * (b / kBandCostFull);
  }
  mark_.reset(cells);
  mark_epoch_ = 0;

  slots_ = m.weights.turn == 0.0 ? 1 : kCellStates;
  // With directions, one more state: the start's (kNoDir), after every cell's 8.
  const std::size_t states = cells * static_cast<std::size_t>(slots_) + (slots_ == 1 ? 0 : 1);
  assert(states < std::numeric_limits<std::uint32_t>::max());
  node_.reset(states);       // g = rhs = inf
  best_move_.reset(states);  // kNoMove
  queue_.attach(LiveEntry{&node_[0]});
  km_ = 0.0;
  use_potential_ = false;
  if (potential_wanted_) build_potential(lat, start, term);
  rekey_pending_ = false;
  goal_ = goal;
  goal_p_ = padded(goal);
  start_ = start;
  start_p_ = padded(start);
  start_state_ = static_cast<std::uint32_t>(slots_ == 1 ? start_p_ : states - 1);
  for (int d = 0; d < (slots_ == 1 ? 1 : 8); d += dir_step_) {
    const std::uint32_t s = state(goal_p_, d);
    node_[s].rhs = 0.0;
    update_vertex(s);
  }
  initialised_ = true;
}

// Whether `lat` prices the clearance band the search was built with (the band is static: another
// one changes edge costs everywhere, so the search starts afresh). Compared only when the
// lattice is not the one seen last (a lineage is given one band).
bool DStarLitePlanner::same_band(const Lattice& lat) const {
  const bool want = model_.weights.clearance != 0.0 && lat.has_clearance_band();
  if (want != !band_source_.empty()) return false;
  if (!want || lat.lineage() == seen_lineage_) return true;
  return lat.clearance_band() == band_source_;
}

// Finds the cells whose occupancy changed since the last call, updates the padded grid, then
// recomputes rhs of every state whose out edges may have changed (the 5x5 block of each change).
void DStarLitePlanner::sync_occupancy(const Lattice& lat) {
  const std::vector<std::uint8_t>& occ = lat.occupancy();
  std::vector<std::size_t> changed;
  std::span<const int> flips;
  const bool journal = lat.lineage() == seen_lineage_ && lat.changes_since(seen_revision_, flips);
  if (journal) {
    // The lattice's own history, no scan. Comparing against the copy (updated as cells are taken)
    // drops a cell that flipped back and takes a cell listed twice once.
    for (const int f : flips) {
      const auto i = static_cast<std::size_t>(f);
      if (occ[i] == occ_copy_[i]) continue;
      occ_copy_[i] = occ[i];
      changed.push_back(i);
    }
  } else {
    const std::size_t cells = occ.size();
    for (std::size_t i = 0; i < cells;) {
      // Skip equal 8-byte words: changes are few and local.
      if (i + 8 <= cells) {
        std::uint64_t a, b;
        std::memcpy(&a, occ.data() + i, 8);
        std::memcpy(&b, occ_copy_.data() + i, 8);
        if (a == b) {
          i += 8;
          continue;
        }
      }
      const std::size_t end = std::min(cells, i + 8);
      for (; i < end; ++i) {
        if (occ[i] != occ_copy_[i]) changed.push_back(i);
      }
    }
  }
  seen_lineage_ = lat.lineage();
  seen_revision_ = lat.revision();
  if (changed.empty()) return;
  for (std::size_t& i : changed) {
    occ_copy_[i] = occ[i];
    if (!occ[i] && use_potential_ && (grid_[padded(Cell{static_cast<int>(i % static_cast<std::size_t>(width_)),
                                                        static_cast<int>(i / static_cast<std::size_t>(width_))})] &
                                      kStatic0)) {
      use_potential_ = false;  // a cell of the potential's map is free: see "The heuristic"
      rekey_pending_ = true;
      queue_.next_epoch();
    }
    const Cell c{static_cast<int>(i % static_cast<std::size_t>(width_)),
                 static_cast<int>(i / static_cast<std::size_t>(width_))};
    const std::size_t p = padded(c);
    grid_[p] = static_cast<std::uint8_t>((grid_[p] & ~kOcc) | (occ[i] ? kOcc : 0));
    i = p;  // from here on, changed holds padded indices
  }
  if (++mark_epoch_ == 0) {
    for (std::size_t i = 0; i < mark_.size(); ++i) mark_[i] = 0;
    mark_epoch_ = 1;
  }
  std::vector<std::size_t> touched;
  for (const std::size_t p : changed) {
    const Cell c = cell_of(p);
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (n.x < 0 || n.y < 0 || n.x >= width_ || n.y >= height_) continue;
        const std::size_t q = padded(n);
        if (mark_[q] == mark_epoch_) continue;
        mark_[q] = mark_epoch_;
        touched.push_back(q);
      }
    }
  }
  // The clearance bit can only change within one cell of a change.
  for (const std::size_t q : touched) {
    bool near = false;
    for (int d = 0; d < 8 && !near; ++d) {
      near = (grid_[q + static_cast<std::size_t>(offset_[d])] & kOcc) != 0;
    }
    grid_[q] = static_cast<std::uint8_t>((grid_[q] & ~kNear) | (near ? kNear : 0));
  }
  // The states of the touched block are (most likely) cold: ask for all of them at once, so the
  // misses overlap instead of queueing behind the loop below.
  for (const std::size_t q : touched) {
    const char* n = reinterpret_cast<const char*>(&node_[state(q, 0)]);
    for (std::size_t b = 0; b < sizeof(Node) * static_cast<std::size_t>(slots_); b += 64) __builtin_prefetch(n + b);
  }
  for (const std::size_t q : touched) {
    if (slots_ == 1) {
      const std::uint32_t s = state(q, kNoDir);
      if (is_goal(s)) continue;
      if (!has_out_edges(s)) {  // occupied, not the start: consistent at inf, see recompute_cell()
        best_move_[s] = kNoMove;
        node_[s].g = kInf;
        node_[s].rhs = kInf;
        continue;
      }
      refresh_rhs(s);
      continue;
    }
    recompute_cell(q);
  }
}

// compute_rhs() + update_vertex() for every state of padded cell p (its 8 or 4 direction states,
// and its kNoDir state if it is the start) in one pass: they share the moves and the successors'
// g, only the turn term differs.
void DStarLitePlanner::recompute_cell(std::size_t p) {
  const std::size_t first = p * kCellStates;
  const bool start_here = p == start_p_;
  const bool goal = p == goal_p_;  // its direction states are goals: rhs stays 0
  const bool blocked = (grid_[p] & kOcc) != 0;  // no out edges, but for the start state
  if (goal && !start_here) return;
  double best[kSlots];
  std::uint8_t move[kSlots];
  std::fill(best, best + kSlots, kInf);
  std::fill(move, move + kSlots, kNoMove);
  if (!blocked || start_here) {
    for (unsigned moves = open_moves(p); moves != 0; moves &= moves - 1) {  // ascending d
      const int d = std::countr_zero(moves);
      const std::size_t q = p + static_cast<std::size_t>(offset_[d]);
      const double g = node_[state(q, d)].g;
      const int near = (grid_[q] & kNear) ? 1 : 0;
      const double add = (!near && !band_.empty()) ? band_charge_[band_[q]] : 0.0;  // + 0.0 changes nothing
      const double* c = cost_by_dir_[d][near];
      for (int in = 0; in < kSlots; ++in) {
        const double v = (c[in] + add) + g;
        if (v < best[in]) {  // ascending d: the lowest move wins ties, as in compute_rhs()
          best[in] = v;
          move[in] = static_cast<std::uint8_t>(d);
        }
      }
    }
  }
  if (!goal && blocked) {
    // No move enters an occupied cell, so no rhs reads the g of its states: they are made
    // consistent at inf here, and any entry they have goes stale. Fig. 4 would instead queue each
    // one whose g was finite and expand it as underconsistent, an expansion that finds no
    // predecessor and changes nothing else; the values after the search are the same.
    for (int d = 0; d < 8; d += dir_step_) {
      const auto s = static_cast<std::uint32_t>(first + static_cast<std::size_t>(d));
      best_move_[s] = kNoMove;
      node_[s].g = kInf;
      node_[s].rhs = kInf;
    }
  } else if (!goal) {
    for (int d = 0; d < 8; d += dir_step_) {
      const auto s = static_cast<std::uint32_t>(first + static_cast<std::size_t>(d));
      best_move_[s] = move[d];
      set_rhs(s, best[d]);
    }
  }
  if (start_here) {
    best_move_[start_state_] = move[kNoDir];
    set_rhs(start_state_, best[kNoDir]);
  }
}

// The robot moved: k_m += h(s_last, s_start) (paper, the main loop), swap the start state.
void DStarLitePlanner::move_start(Cell start) {
  if (start == start_) return;
  const double step = h_to(start_, padded(start));
  if (step == kInf) {  // the new start is out of pi's reach: see "The heuristic"
    use_potential_ = false;
    rekey_pending_ = true;
  }
  km_ += use_potential_ ? step : heuristic(model_, start_, start);
  queue_.next_epoch();  // every key queued so far may now be stale
  if (slots_ == 1) {
    // One state per cell: the old and new start states are ordinary vertices, so they stay in
    // the graph; only their out edges change if their cell is occupied (the start may leave it).
    const std::uint32_t old = start_state_;
    start_ = start;
    start_p_ = padded(start);
    start_state_ = state(start_p_, kNoDir);
    refresh_rhs(old);
    refresh_rhs(start_state_);
    return;
  }
  // The old start state leaves the graph (no state enters it) and the new one, stored in the same
  // record, enters it with g = inf and the rhs of its new cell. An entry queued for the old one
  // whose k2 is the new rhs reads as live: its k1 (old k_m, h = 0) is no higher than the new key,
  // so it is re-keyed when it surfaces, as any entry from before k_m grew.
  start_ = start;
  start_p_ = padded(start);
  node_[start_state_].g = kInf;
  std::uint8_t dir;
  node_[start_state_].rhs = compute_rhs(start_state_, dir);
  best_move_[start_state_] = dir;
  update_vertex(start_state_);
}

// Prefetches what expanding s reads first: its own record and those of its predecessors (with
// directions, the states of the one cell p = q - dir(d); else the three rows around q).
inline void DStarLitePlanner::prefetch_expansion(std::uint32_t s) const {
  const std::size_t q = cell_index(s);
  __builtin_prefetch(&node_[s]);
  if (slots_ == 1) {
    __builtin_prefetch(&node_[q - static_cast<std::size_t>(pw_)]);
    __builtin_prefetch(&node_[q + static_cast<std::size_t>(pw_)]);
    return;
  }
  const int d = dir_of(s);
  if (d == kNoDir) return;
  const std::size_t first = (q - static_cast<std::size_t>(offset_[d])) * kCellStates;
  const char* n = reinterpret_cast<const char*>(&node_[first]);  // 128 bytes on a 64-byte boundary
  __builtin_prefetch(n);
  __builtin_prefetch(n + 64);
  __builtin_prefetch(&best_move_[first]);
}

// One expansion of compute_shortest_path() when the states carry their incoming direction
// (slots_ == kCellStates), for the top state u of padded cell q, already checked to be live and due.
// The predecessors of u = (q, d) are the states of the one cell p = q - dir(d) (none for the
// start's own state, or when the move p -> q is shut), so what they share is read once: whether p
// is occupied or the goal cell, the start's place, and the clearance charge of entering q.
// The same updates, in the same order, as the general loop gives them.
void DStarLitePlanner::expand_direction_state(std::uint32_t u, std::size_t q) {
  const int du = dir_of(u);
  std::size_t p = 0;
  bool preds = false;
  if (du != kNoDir && !(grid_[q] & kBlocked)) {
    p = q - static_cast<std::size_t>(offset_[du]);
    preds = !(grid_[p] & kPad) && move_open(p, du);
  }
  const std::size_t first = p * kCellStates;
  const bool start_in_p = preds && p == start_p_;
  // The direction states of p have out edges unless p is occupied; those of the goal cell are goals.
  const bool dir_preds = preds && !(grid_[p] & kOcc) && p != goal_p_;
  const int near = (grid_[q] & kNear) ? 1 : 0;
  // cost(in, du, q) = cost_[in][du][near] + add (adding 0.0 changes no cost).
  const double add = (!near && !band_.empty()) ? band_charge_[band_[q]] : 0.0;
  if (node_[u].g > node_[u].rhs) {  // overconsistent: settle it, relax the predecessors
    const double gu = node_[u].rhs;
    node_[u].g = gu;
    queue_.pop();
    if (!dir_preds && !start_in_p) return;
    double h_val = -1.0;  // h(start, p), once for the cell's states
    auto relax = [&](int in) {
      const auto s = in == kNoDir ? start_state_ : static_cast<std::uint32_t>(first + static_cast<std::size_t>(in));
      const double v = (cost_[in][du][near] + add) + gu;
      if (v < node_[s].rhs) {
        node_[s].rhs = v;
        best_move_[s] = static_cast<std::uint8_t>(du);
        // update_vertex(s) only if min(g, rhs) changed, i.e. v < g (g <= v: consistent now, or
        // min(g, rhs) = g before and after, see set_rhs()).
        if (v < node_[s].g) {
          if (h_val < 0.0) h_val = h_to(start_, p);
          queue_.set(s, {v + h_val + km_, v});
        }
      } else if (v == node_[s].rhs && du < best_move_[s]) {
        best_move_[s] = static_cast<std::uint8_t>(du);  // a tie: the lower move, as compute_rhs()
      }
    };
    if (dir_preds) {
      for (int in = 0; in < 8; in += dir_step_) relax(in);
    }
    if (start_in_p) relax(kNoDir);
    return;
  }
  // Underconsistent: raise it to inf and recompute the rhs of the predecessors that took theirs
  // through u: one at a time when they are few, else the whole cell p in one pass over its moves
  // (recompute_cell() finds the others' rhs and best moves as they are; it costs about as much as
  // two or three single recomputations).
  //
  // The paper's test for a predecessor s, rhs(s) = c(s, u) + g_old, also holds for s whose rhs
  // ties through another successor; best_move_[s] is the lowest minimising move, so the rhs of s
  // can change only if that move is du (a tie keeps its value and its lower move: recomputing it
  // would change nothing). The test reads one byte per state, not its record.
  //
  // Fig. 4 also recomputes rhs(u) itself (u is in Pred(u) u {u}); but rhs(u) depends only on the
  // g of u's successors and the costs of its out edges, and every change of those has already
  // updated it (relaxation, the dependents' recomputation, sync_occupancy()): it is left as it is.
  node_[u].g = kInf;
  queue_.pop();  // update_vertex(u) below queues it again if it stays inconsistent
  int dependents[kSlots];
  int count = 0;
  if (dir_preds) {
    for (int in = 0; in < 8; in += dir_step_) {
      if (best_move_[first + static_cast<std::size_t>(in)] == du) dependents[count++] = in;
    }
  }
  if (start_in_p && best_move_[start_state_] == du) dependents[count++] = kNoDir;
  if (count > kSingleRecomputeMax) {
    recompute_cell(p);
  } else {
    for (int k = 0; k < count; ++k) refresh_rhs(state(p, dependents[k]));
  }
  assert(is_goal(u) || [&] {
    std::uint8_t dir;
    return compute_rhs(u, dir) == node_[u].rhs;
  }());
  update_vertex(u);
}

// ComputeShortestPath of the optimised D* Lite (Koenig & Likhachev 2002, Fig. 4).
bool DStarLitePlanner::compute_shortest_path(const Termination& term, long& expansions) {
  const Stopwatch clock;
  // Keys go stale as the robot moves (k_m grows; they stay lower bounds). They are refreshed one
  // at a time as they surface, unless many surface in one call: on open maps with many tied
  // costs most of the queue can sit just below the start's key, and re-keying it all at once
  // (O(n)) is far cheaper than one sift per entry. The expansion order is the same either way:
  // it is the order of the true keys, which (k1, k2, state) makes total.
  long stale = 0;
  bool rekeyed = false;
  bool first = true;
  for (;;) {
    const std::uint32_t start = start_state_;
    // CalculateKey(s_start): h(s_start, s_start) = 0 (octile 0, pi(s) - pi(s) = 0).
    const double m_start = std::min(node_[start].g, node_[start].rhs);
    const Key k_start{m_start + km_, m_start};
    // The paper's TopKey < CalculateKey(s_start), made safe against rounding: sums of
    // non-integer weights along different routes make exact k1 ties come out a few ulps apart,
    // and stopping on the wrong side of a tie leaves stale g ahead of the robot. So every state
    // with k1 up to the start's (within a relative 1e-9) is expanded, whatever its k2. With a
    // consistent h, a tied state with k2 >= the start's can only lie in the start cell: the
    // extra work is a handful of states.
    const double slack = 1e-9 * std::max(1.0, std::abs(k_start.k1));
    const double stop_at = k_start.k1 + slack;
    // Fig. 4 stops on rhs(start) <= g(start); waiting for equality also settles g(start) itself.
    const bool start_settled = node_[start].rhs == node_[start].g;
    if (first) {
      if (rekey_pending_) {  // a new h: every key recomputed
        rekey_all();
        rekey_pending_ = false;
      }
      // The changes and the moved start queued their keys below the radix heap's last minimum:
      // one radix heap again, so that the repair's keys rise through it (a repair through the
      // binary heap of the low part cost a quarter of its instructions in the scaling study).
      low_at_start_ = queue_.low_size();
      queue_.merge_low();
    }
    first = false;
    const Queue::Entry* top_entry = queue_.top();
    if (!top_entry) break;  // the queue is empty
    const Queue::Entry top = *top_entry;
    const bool top_below_start = top.k1 <= stop_at;
    if (!top_below_start && start_settled) break;
    // The interrupt (SIGINT/SIGTERM) is polled from the first expansion on, the clock from the
    // 1024th.
    if (expansions >= term.max_iterations ||
        (expansions % kCheckEvery == 0 &&
         (term.interrupted() || (expansions > 0 && clock.elapsed_ms() > term.budget_ms)))) {
      return false;
    }
    const std::uint32_t u = top.state;
    assert(top.k2 == std::min(node_[u].g, node_[u].rhs));
    // An entry of the current epoch has its key; an older one may have gone stale as k_m grew.
    const Key k_new = queue_.current(top) ? Key{top.k1, top.k2} : key_with(u, top.k2);
    if (top.k1 < k_new.k1) {  // its key went stale as k_m grew
      if (!rekeyed && ++stale > kRekeyAllAfter && stale * 16 > static_cast<long>(queue_.size())) {
        rekey_all();
        rekeyed = true;
      } else {
        queue_.pop();
        queue_.set(u, k_new);
      }
      continue;
    }
    ++expansions;
    // The next expansion's records are most likely cold: ask for them now, so that the misses
    // overlap with this expansion (a hint: it changes nothing if another state comes next).
    if (const Queue::Entry* next = queue_.next_hint()) prefetch_expansion(next->state);
    const std::size_t q = cell_index(u);
    if (slots_ != 1) {
      expand_direction_state(u, q);
      continue;
    }
    // One state per cell: the predecessors of u are the states of its open neighbours
    // p = q - dir(d) (the move p -> q open).
    auto for_each_pred = [&](auto&& fn) {
      if ((grid_[q] & kBlocked) != 0) return;
      for (int d = 0; d < 8; d += dir_step_) {
        const std::size_t p = q - static_cast<std::size_t>(offset_[d]);
        if ((grid_[p] & kPad) != 0 || !move_open(p, d)) continue;
        fn(state(p, kNoDir), kNoDir, d);
      }
    };
    if (node_[u].g > node_[u].rhs) {  // overconsistent: settle it, relax the predecessors
      node_[u].g = node_[u].rhs;
      queue_.pop();
      for_each_pred([&](std::uint32_t s, int in, int d) {
        if (is_goal(s) || !has_out_edges(s)) return;
        const double v = cost(in, d, q) + node_[u].g;
        if (v < node_[s].rhs) {
          node_[s].rhs = v;
          best_move_[s] = static_cast<std::uint8_t>(d);
          // update_vertex(s) only if min(g, rhs) changed, i.e. v < g (g <= v: consistent now, or
          // min(g, rhs) = g before and after, see set_rhs()).
          if (v < node_[s].g) queue_.set(s, {v + h_to(start_, cell_index(s)) + km_, v});
        } else if (v == node_[s].rhs && d < best_move_[s]) {
          best_move_[s] = static_cast<std::uint8_t>(d);  // a tie: the lower move, as compute_rhs()
        }
      });
    } else {  // underconsistent: raise it to inf, recompute whoever depended on it
      // As in expand_direction_state(): a predecessor whose best move enters u, and not rhs(u).
      node_[u].g = kInf;
      queue_.pop();  // update_vertex(u) below queues it again if it stays inconsistent
      for_each_pred([&](std::uint32_t s, int, int d) {
        if (is_goal(s) || !has_out_edges(s)) return;
        if (best_move_[s] == d) refresh_rhs(s);
      });
      assert(is_goal(u) || [&] {
        std::uint8_t dir;
        return compute_rhs(u, dir) == node_[u].rhs;
      }());
      update_vertex(u);
    }
  }
  return true;
}

// From the start, always to the successor minimising c(s, s') + g(s'), the lowest move on ties.
// That successor is kept for every state as best_move_ (rhs(s) is that minimum, and every change
// of a successor's g or of an edge updates rhs and the move together), so the walk reads one byte
// per step instead of 8 successors' g. check_extraction compares it with the full search.
// Moves that cost nothing (w_distance = 0, away from obstacles) leave neighbours with equal g,
// and the lowest minimising moves can then run in a circle. Then the path is a breadth-first
// search from the start over minimising moves only: each keeps c(s, s') + g(s') at the least
// over s's successors, g(s) once the search is done, so any path of them to the goal costs
// g(start), and one with fewest moves is found whatever the ties.
bool DStarLitePlanner::extract_by_ties(Path& path) const {
  std::unordered_map<std::uint32_t, std::uint32_t> parent{{start_state_, start_state_}};
  std::deque<std::uint32_t> open{start_state_};
  while (!open.empty()) {
    const std::uint32_t t = open.front();
    open.pop_front();
    if (cell_index(t) == goal_p_) {
      path.clear();
      for (std::uint32_t u = t; u != start_state_; u = parent[u]) path.push_back(cell_of(cell_index(u)));
      path.push_back(start_);
      std::reverse(path.begin(), path.end());
      return true;
    }
    std::uint8_t dir;
    const double best = best_successor(t, dir);
    if (best == kInf) continue;
    const std::size_t p = cell_index(t);
    for (unsigned moves = open_moves(p); moves != 0; moves &= moves - 1) {
      const int d = std::countr_zero(moves);
      const std::size_t q = p + static_cast<std::size_t>(offset_[d]);
      const std::uint32_t next = state(q, d);
      if (cost(dir_of(t), d, q) + node_[next].g != best || !parent.emplace(next, t).second) continue;
      open.push_back(next);
    }
  }
  return false;
}

bool DStarLitePlanner::extract_path(Path& path) const {
  path.clear();
  path.push_back(start_);
  std::uint32_t s = start_state_;
  const std::size_t max_steps = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  while (cell_index(s) != goal_p_) {
    if (path.size() > max_steps) return extract_by_ties(path);  // the best moves run in a circle
    const int d = best_move_[s];
    if (d == kNoMove || node_[s].rhs == kInf) return false;
    s = state(cell_index(s) + static_cast<std::size_t>(offset_[d]), d);
    path.push_back(cell_of(cell_index(s)));
  }
  if (check_extraction_) {
    Path full{start_};
    std::uint32_t t = start_state_;
    while (cell_index(t) != goal_p_ && full.size() <= max_steps) {
      std::uint8_t d;
      if (best_successor(t, d) == kInf) break;
      t = state(cell_index(t) + static_cast<std::size_t>(offset_[d]), d);
      full.push_back(cell_of(cell_index(t)));
    }
    if (full != path) throw std::logic_error("DStarLitePlanner: best_move_ path differs from the full extraction");
  }
  return true;
}

PlanResult DStarLitePlanner::solve(const PlanRequest& request) {
  assert(request.lattice && request.cost);
  const Lattice& lat = *request.lattice;
  const CostModel& m = *request.cost;
  PlanResult result;
  const Cell start = request.start, goal = request.goal;
  if (auto trivial = answer_trivial_request(request)) return *std::move(trivial);  // bad ends, start == goal

  if (!initialised_ || goal != goal_ || lat.width() != width_ || lat.height() != height_ ||
      !same_model(m, model_) || !same_band(lat)) {
    initialise(lat, m, start, goal, request.termination);
  } else {
    sync_occupancy(lat);
    move_start(start);
  }

  long expansions = 0;
  const bool done = compute_shortest_path(request.termination, expansions);
  result.iterations = expansions;
  total_expansions_ += expansions;
  if (!done) {
    result.status = PlanStatus::Timeout;
    return result;
  }
  if (node_[start_state_].g == kInf || !extract_path(result.path)) {
    result.path.clear();
    result.status = PlanStatus::NoPath;
    return result;
  }
  result.status = PlanStatus::Exact;
  result.cost = evaluate(m, lat, result.path);
  return result;
}

}  // namespace dmiasim
