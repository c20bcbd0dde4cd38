#include "planner/astar/astar.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <span>
#include <type_traits>

#include <sys/mman.h>

#include "lattice/lattice.h"
#include "planner/astar/min_turns.h"
#include "planner/half_move_bands.h"

namespace dmiasim {
namespace {

using Entry = AStarPlanner::Entry;
using CellEight = AStarPlanner::CellEight;

constexpr std::uint8_t kBlocked = 1;  // occupied, or the padding ring around the lattice
constexpr std::uint8_t kNear = 2;     // 8-adjacent to an occupied cell (clearance term B)
constexpr long kCheckEvery = 1024;    // expansions between budget checks
constexpr int kMaxBuckets = 1 << 16;
constexpr double kBandsPerMove = 64.0;  // f-bands per cheapest move: small heaps per band
constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The start's own state when turns are weighted, (start, no direction): kept out of the records.
constexpr std::uint32_t kStartState = std::numeric_limits<std::uint32_t>::max();

// The turn-free records store g as its bits XOR those of +inf, so that zero bytes read as +inf.
constexpr std::uint64_t kInfBits = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
inline double load_g(std::uint64_t v) { return std::bit_cast<double>(v ^ kInfBits); }
inline std::uint64_t store_g(double g) { return std::bit_cast<std::uint64_t>(g) ^ kInfBits; }

// Octile distance only, unit moves: a path's length is a + b * sqrt 2 for its a straight and b
// diagonal moves, so a cell's record is the pair (a, b) in 4 bytes, stored inverted so that zero
// bytes read as (0xFFFF, 0xFFFF): longer than any pair stored (each count is kept <= kMaxCount).
// Its length as a double is a + b * sqrt 2 with one rounding of each operation, so equal pairs
// give equal lengths whatever the order of the moves, and distinct ones keep their order (their
// exact lengths differ by far more than the rounding for counts below 2^16).
constexpr std::uint32_t kMaxCount = 0xFFFE;
inline std::uint32_t store_counts(std::uint32_t a, std::uint32_t b) { return ~(b << 16 | a); }
inline double counts_length(std::uint32_t a, std::uint32_t b) {
  return static_cast<double>(a) + static_cast<double>(b) * kSqrt2;
}
inline double load_counts_length(std::uint32_t rec) { return counts_length(~rec & 0xFFFFu, ~rec >> 16); }

// Heap order on f; among equal f the deeper entry (larger g) first, then the lower state, so
// ties are broken the same way on every run.
struct Later {
  bool operator()(const Entry& a, const Entry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  }
};

// Any weights, turns free: a ring of f-bands of width `band` (1/kBandsPerMove of the cheapest
// move). f never drops below the current band (consistent heuristic), so the bands are drained in
// order and, within the band being drained, entries leave in the order of Later: the least
// (f, larger g, lower state) first, exactly as one binary heap over the whole open list would
// give them. Entries pushed into a band before it is reached are sorted once when it is (one
// sort of an array is far cheaper than a heap pop per entry); entries pushed into the band being
// drained go to a stack when they precede its top (the deeper successors of the entry just popped,
// on the same f: most of them where the heuristic is exact), else to a heap beside it; each pop
// takes the least of the three heads.
struct BandQueue {
  using BandChunk = AStarPlanner::BandChunk;
  using BandSlot = AStarPlanner::BandSlot;
  static constexpr std::uint32_t kItems = AStarPlanner::kBandChunkItems;
  // The bands not yet reached: per ring slot (a power-of-two count, so a mask picks the slot) a
  // stack of chunks from one pool, kept between solves; a band holds only what was pushed into
  // it, in pieces of kItems, never copied as it grows.
  std::vector<BandSlot>& ring;
  std::vector<std::unique_ptr<BandChunk>>& chunks;
  std::vector<std::int32_t>& free_chunks;
  std::vector<Entry>& sorted;             // the band being drained, sorted when it was reached
  std::vector<Entry>& stack;              // entries pushed into band `cur`, the least on top
  std::vector<Entry>& side;               // heap of the other entries pushed into band `cur`
  double per_band;                        // 1 / band width (multiplying keeps the order of f)
  std::int64_t cur = 0;  // absolute index of the band being drained
  std::size_t head = 0;  // the next entry of `sorted`
  std::size_t count = 0;
  Later later;
  // The search's g per padded cell (store_g()) when states are cells: entries whose state has a
  // lower g by the time their band is reached are stale, and dropped before the sort (the search
  // would skip them; g only falls, so they would still be stale when popped). Null: none dropped.
  const std::uint64_t* free_g = nullptr;
  // The same for a search whose g per state is a plain array (the backward phase's cost to go).
  const double* plain_g = nullptr;
  // The same for the search over move counts (store_counts()).
  const std::uint32_t* count_g = nullptr;
  BandSlot& at(std::int64_t b) { return ring[static_cast<std::size_t>(b) & (ring.size() - 1)]; }
  bool empty() const { return count == 0; }
  // push() and pop() inline (called once per successor and expansion), their rare parts not.
  [[gnu::always_inline]] void push(const Entry& e) {
    // max(): rounding may put a successor a hair below the band being drained.
    const std::int64_t b = std::max(cur, static_cast<std::int64_t>(e.f * per_band));
    assert(b - cur < static_cast<std::int64_t>(ring.size()));
    ++count;
    if (b != cur) {
      BandSlot& slot = at(b);
      if (slot.fill == kItems) new_chunk(slot);  // a fresh slot reads as a full chunk
      chunks[static_cast<std::size_t>(slot.top)]->items[slot.fill++] = e;
    } else if (stack.empty() || later(stack.back(), e)) {
      stack.push_back(e);
    } else {
      push_side(e);
    }
  }
  [[gnu::noinline]] void new_chunk(BandSlot& slot) {
    if (free_chunks.empty()) {
      chunks.push_back(std::make_unique_for_overwrite<BandChunk>());  // items are written before read
      free_chunks.push_back(static_cast<std::int32_t>(chunks.size() - 1));
    }
    const std::int32_t c = free_chunks.back();
    free_chunks.pop_back();
    chunks[static_cast<std::size_t>(c)]->below = slot.top;
    slot.top = c;
    slot.fill = 0;
  }
  [[gnu::noinline]] void push_side(const Entry& e) {
    side.push_back(e);
    std::push_heap(side.begin(), side.end(), later);
  }
  [[gnu::always_inline]] Entry pop() {
    for (;;) {
      const bool sorted_left = head < sorted.size();
      if (!stack.empty() && (!sorted_left || later(sorted[head], stack.back())) &&
          (side.empty() || later(side.front(), stack.back()))) {
        const Entry e = stack.back();
        stack.pop_back();
        --count;
        return e;
      }
      if (!side.empty() && (!sorted_left || later(sorted[head], side.front()))) return pop_side();
      if (sorted_left) {
        --count;
        return sorted[head++];
      }
      Entry last;
      if (next_band(last)) return last;
    }
  }
  [[gnu::noinline]] Entry pop_side() {
    std::pop_heap(side.begin(), side.end(), later);
    const Entry e = side.back();
    side.pop_back();
    --count;
    return e;
  }
  // Appends the entries of items[0, n) that are not stale to `sorted`, without a branch per
  // entry (about half are stale, in no pattern a predictor could follow); `dropped` is set to a
  // stale one when there is one.
  template <class Fresh>
  [[gnu::always_inline]] void keep_fresh(const Entry* items, std::uint32_t n, Entry& dropped, Fresh fresh) {
    const std::size_t base = sorted.size();
    sorted.resize(base + n);
    Entry* out = sorted.data() + base;
    std::size_t kept = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const Entry& e = items[i];
      const bool keep = fresh(e);
      out[kept] = e;
      kept += keep;
      if (!keep) dropped = e;
    }
    sorted.resize(base + kept);
  }
  // The band being drained is empty: on to the next, its chunks gathered into `sorted` (stale
  // entries dropped) and handed back to the pool, then sorted. The order of the gathered entries
  // does not matter: no two entries are equal in (f, g, state) (a state is pushed again only with
  // a lower g), so the sort orders them one way. True (and `last` set) when that left the queue
  // empty: `last` is a stale entry to hand back for the search to skip.
  [[gnu::noinline]] bool next_band(Entry& last) {
    ++cur;
    sorted.clear();
    head = 0;
    BandSlot& slot = at(cur);
    std::size_t gathered = 0;
    Entry dropped{};
    for (std::int32_t c = slot.top; c >= 0;) {
      BandChunk& chunk = *chunks[static_cast<std::size_t>(c)];
      const std::uint32_t n = c == slot.top ? slot.fill : kItems;
      gathered += n;
      if (free_g != nullptr) {
        keep_fresh(chunk.items, n, dropped, [this](const Entry& e) { return e.g <= load_g(free_g[e.state]); });
      } else if (count_g != nullptr) {
        keep_fresh(chunk.items, n, dropped,
                   [this](const Entry& e) { return e.g <= load_counts_length(count_g[e.state]); });
      } else if (plain_g != nullptr) {
        keep_fresh(chunk.items, n, dropped, [this](const Entry& e) { return e.g <= plain_g[e.state]; });
      } else {
        sorted.insert(sorted.end(), chunk.items, chunk.items + n);
      }
      free_chunks.push_back(c);
      c = chunk.below;
    }
    slot = BandSlot{};
    count -= gathered - sorted.size();
    // Everything left was stale: hand one back for the search to skip, so that it then finds the
    // queue empty (pop() is only called on a non-empty queue).
    if (count == 0) {
      last = dropped;
      return true;
    }
    std::sort(sorted.begin(), sorted.end(), [this](const Entry& a, const Entry& b) { return later(b, a); });
    return false;
  }
  void start(double f0) {
    cur = static_cast<std::int64_t>(f0 * per_band);
    head = 0;
    sorted.clear();
    stack.clear();
    side.clear();
    for (auto& slot : ring) slot = BandSlot{};
    free_chunks.clear();
    for (std::size_t c = chunks.size(); c-- > 0;) free_chunks.push_back(static_cast<std::int32_t>(c));
  }
};

// The backward phase's queue (a Dijkstra over cells, f = g) when every move costs something:
// half-move bands (planner/half_move_bands.h), whose costs to go are a sorted Dijkstra's to the bit.
struct SettleQueue {
  HalfMoveBands<AStarPlanner::SettleItem> bands;
  bool empty() const { return bands.empty(); }
  void start(double f0) { bands.start(f0); }
  [[gnu::always_inline]] void push(const Entry& e) { bands.push(e.g, {e.g, e.state}); }
  [[gnu::always_inline]] Entry pop() {
    const AStarPlanner::SettleItem it = bands.pop();
    return {it.g, it.g, it.state};
  }
};

// The turn-weighted forward search's queue when the weights are not integral. f there is the
// exact turn-free cost-to-go plus g and a few turns, so the open list piles up on a handful of
// f levels (on nav2's warehouse map about 150 000 entries each, equal up to rounding), and a heap
// per band pays log n cache misses per pop to order entries that are all equal. Here f is cut
// into quanta of 2^-kQuantumBits of a band; a band holds its few levels (one per quantum in
// use, found by a linear scan), each a stack (last in, first out: the newest entry of a level
// is the deepest, which reaches the goal soonest on the last level). Pops follow the quanta in
// order, so F is optimal to within one quantum (2^-26 of the cheapest move, 1.5e-8 for unit
// moves): below the gap between any two distinct path costs of the paper's weights, and of the
// order of the rounding of the sums themselves.
constexpr int kQuantumBits = 20;
struct LevelQueue {
  using Level = AStarPlanner::Level;
  using Chunk = AStarPlanner::Chunk;
  static constexpr std::uint32_t kChunkItems = AStarPlanner::kChunkItems;
  std::vector<std::vector<Level>>& ring;          // a power-of-two size, so a mask picks the slot
  std::vector<Chunk*>& chunks;
  std::vector<std::unique_ptr<AStarPlanner::ZeroedArray<Chunk>>>& slabs;
  static constexpr std::size_t kSlabChunks = 511;  // just under 4 MiB: two huge pages
  std::vector<std::int32_t>& free_chunks;
  double per_quantum;                             // quanta per unit of f
  // A ring slot holds a band's 2^slot_bits quanta: slots only group levels for finding them, pops
  // follow the quanta.
  static constexpr int slot_bits = kQuantumBits;
  std::int64_t cur_q = 0;                         // the quantum being drained
  std::size_t count = 0;
  // Where in band(cur_q) the level of quantum cur_q was last found. No entry goes below cur_q,
  // so while that level lasts it is the band's least and pop() takes it without a scan; the
  // quantum is checked because a removal moves another level into a freed index.
  std::size_t cur_index = 0;
  // Where in its band the level of the last push was (the successors of one expansion often
  // share a level), checked the same way.
  std::size_t push_index = 0;
  std::vector<Level>& band(std::int64_t q) {
    return ring[static_cast<std::size_t>(q >> slot_bits) & (ring.size() - 1)];
  }
  bool empty() const { return count == 0; }
  void start(double f0) {
    cur_q = static_cast<std::int64_t>(f0 * per_quantum);
    cur_index = push_index = 0;
    for (auto& b : ring) b.clear();
    free_chunks.clear();
    for (std::size_t c = chunks.size(); c-- > 0;) free_chunks.push_back(static_cast<std::int32_t>(c));
  }
  std::int32_t new_chunk(std::int32_t below) {
    if (free_chunks.empty()) {
      if (chunks.size() % kSlabChunks == 0) {
        slabs.push_back(std::make_unique<AStarPlanner::ZeroedArray<Chunk>>());
        slabs.back()->ensure(kSlabChunks, true);
      }
      chunks.push_back(slabs.back()->get() + chunks.size() % kSlabChunks);
      free_chunks.push_back(static_cast<std::int32_t>(chunks.size() - 1));
    }
    const std::int32_t c = free_chunks.back();
    free_chunks.pop_back();
    chunks[static_cast<std::size_t>(c)]->below = below;
    return c;
  }
  void push(const Entry& e) {
    // max(): rounding may put a successor a hair below the level being drained.
    const std::int64_t q = std::max(cur_q, static_cast<std::int64_t>(e.f * per_quantum));
    assert((q >> slot_bits) - (cur_q >> slot_bits) < static_cast<std::int64_t>(ring.size()));
    std::vector<Level>& b = band(q);
    Level* l = nullptr;
    if (push_index < b.size() && b[push_index].quantum == q) {
      l = &b[push_index];
    } else {
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (b[i].quantum == q) {
          l = &b[i];
          push_index = i;
          break;
        }
      }
    }
    if (!l) {
      push_index = b.size();
      b.push_back({q, new_chunk(-1), 0});
      l = &b.back();
    } else if (l->fill == kChunkItems) {
      l->top = new_chunk(l->top);
      l->fill = 0;
    }
    chunks[static_cast<std::size_t>(l->top)]->items[l->fill++] = {e.state, e.aux};
    ++count;
  }
  Entry pop() {
    for (;;) {
      std::vector<Level>& b = band(cur_q);
      const std::int64_t this_band = cur_q >> slot_bits;
      std::size_t best = b.size();
      if (cur_index < b.size() && b[cur_index].quantum == cur_q) {
        best = cur_index;
      } else {
        for (std::size_t i = 0; i < b.size(); ++i) {
          // The ring spans a move's largest f increase, so a slot holds one band's levels only.
          assert((b[i].quantum >> slot_bits) == this_band);
          if (best == b.size() || b[i].quantum < b[best].quantum) best = i;
        }
      }
      if (best == b.size()) {
        cur_q = (this_band + 1) << slot_bits;  // the next slot's first quantum
        continue;
      }
      Level& l = b[best];
      cur_q = l.quantum;
      cur_index = best;
      Chunk& c = *chunks[static_cast<std::size_t>(l.top)];
      const AStarPlanner::LevelItem it = c.items[--l.fill];
      if (l.fill == 0) {
        free_chunks.push_back(l.top);
        l.top = c.below;
        l.fill = kChunkItems;
        if (l.top < 0) {  // the level is empty
          if (best + 1 != b.size()) b[best] = b.back();
          b.pop_back();
        }
      }
      --count;
      return {0.0, 0.0, it.state, it.aux};  // f and g unused by the search once popped
    }
  }
};

// Dial's bucket queue for integral f (costs counted in quanta): a ring of buckets wide enough
// for the largest f increase of one move; last in, first out within a bucket.
struct BucketQueue {
  std::vector<std::vector<Entry>>& b;  // a power-of-two size, so a mask picks the slot
  std::size_t count = 0;
  double cur_f = 0.0;  // f of the bucket being drained; never decreases (consistent heuristic)
  std::size_t slot(double f) const { return static_cast<std::size_t>(f) & (b.size() - 1); }
  bool empty() const { return count == 0; }
  void push(const Entry& e) {
    assert(e.f >= cur_f && e.f - cur_f < static_cast<double>(b.size()));
    b[slot(e.f)].push_back(e);
    ++count;
  }
  Entry pop() {
    while (b[slot(cur_f)].empty()) cur_f += 1.0;
    std::vector<Entry>& bucket = b[slot(cur_f)];
    const Entry e = bucket.back();
    bucket.pop_back();
    --count;
    return e;
  }
};

// The multiplier that makes every step cost an integer, or 0 when there is none small enough.
double integral_scale(const CostModel& m, bool turns_on, bool clearance_on) {
  if (m.metric == Metric::Octile && m.connectivity == Connectivity::Eight) return 0.0;  // sqrt 2
  for (double k : {1.0, 2.0, 4.0, 5.0, 8.0, 10.0, 16.0, 20.0, 25.0, 32.0, 50.0, 64.0, 100.0}) {
    bool ok = true;
    double sum = 0.0;
    for (double w : {m.weights.distance, turns_on ? m.weights.turn : 0.0, clearance_on ? m.weights.clearance : 0.0}) {
      const double q = w * k;
      if (!(q >= 0.0) || std::abs(q - std::round(q)) > 1e-9 * std::max(1.0, q)) ok = false;
      sum += std::round(q);
    }
    // The ring must hold a move's largest f increase: under twice the sum of the weights.
    if (ok && 2.0 * sum + 1.0 <= kMaxBuckets) return k;
  }
  return 0.0;
}

// Per pattern of blocked neighbours (bit d: the cell one move in direction d is blocked), the
// moves move_allowed() permits: bit d when that neighbour is free and, for a diagonal, both
// orthogonal neighbours beside it (directions d - 1 and d + 1) are free too (no corner cut).
constexpr auto kOpenMoves = [] {
  std::array<std::uint8_t, 256> t{};
  for (unsigned nb = 0; nb < 256; ++nb) {
    unsigned m = 0;
    for (unsigned d = 0; d < 8; ++d) {
      const bool free = !(nb >> d & 1);
      const bool corners = (d & 1) == 0 || (!(nb >> ((d + 7) & 7) & 1) && !(nb >> ((d + 1) & 7) & 1));
      if (free && corners) m |= 1u << d;
    }
    t[nb] = static_cast<std::uint8_t>(m);
  }
  return t;
}();

// The same indexed by the 3x3 block around the cell, row by row from the row above (y - 1),
// each row's bits from x - 1 to x + 1 (the centre's bit, 4, ignored).
constexpr auto kOpenMoves3x3 = [] {
  // Bit i of the block is the neighbour in direction kBlockDir[i] (8: the centre).
  constexpr int kBlockDir[9] = {5, 6, 7, 4, 8, 0, 3, 2, 1};
  std::array<std::uint8_t, 512> t{};
  for (unsigned block = 0; block < 512; ++block) {
    unsigned nb = 0;
    for (int i = 0; i < 9; ++i) {
      if (kBlockDir[i] < 8 && (block >> i & 1)) nb |= 1u << kBlockDir[i];
    }
    t[block] = kOpenMoves[nb];
  }
  return t;
}();

// min_turns(): the turn term, exact on the empty unbounded lattice (planner/astar/min_turns.h).
using astar_detail::min_turns;

// The turn-free search's tag: one state per cell (state = padded cell), its records in
// Search::free_g and Search::free_parent.
struct CellStates {};

// The turn-free heuristic's shape, known when the search is compiled (kAnyMetric: read from the
// cost model at each call): heuristic()'s three cases.
// kOctileCounts: octile, unit moves, distance only, the records move counts (store_counts()).
constexpr int kAnyMetric = -1, kFourSum = 0, kEightMax = 1, kOctile = 2, kOctileCounts = 3;

// The search over one kind of record: CellStates, or CellEight (state = padded cell * 8 +
// incoming direction, the start's state kStartState). kClear: whether entering a cell can cost
// clearance (without, the charge is 0.0 and adding it changes no sum, so it is left out); kMetric:
// the heuristic's case; kBand: whether the lattice may carry nav2's inflation band (without, the
// clearance charge is the near-obstacle one alone).
template <class Block, bool kClear = true, int kMetric = kAnyMetric, bool kBand = true>
struct Search {
  static constexpr bool kTurns = std::is_same_v<Block, CellEight>;
  const std::uint8_t* grid;
  // With nav2's inflation band (clearance on): per padded cell its band cost (0..252), and the
  // clearance charge of entering a cell of each band cost; null without a band.
  const std::uint8_t* band = nullptr;
  const double* band_charge = nullptr;
  // Turn-weighted records: per padded cell its block's number (0: none), the pool of blocks and
  // their links, and the blocks in use (block 0 is never handed out).
  std::uint32_t* index = nullptr;
  Block* blocks = nullptr;
  AStarPlanner::EightLinks* links = nullptr;
  std::uint32_t used = 0;
  // Turn-free records: g per padded cell (store_g()), the direction of the move into it, and the
  // range of cells written [lo, hi) (the next solve resets it).
  std::uint64_t* free_g = nullptr;
  std::uint8_t* free_parent = nullptr;
  // kOctileCounts: the records are move counts (store_counts()) instead of free_g, and g is the
  // length a + b * sqrt 2 (w_distance left out: a positive factor common to every cost changes
  // no comparison). `overflow`: a count would pass kMaxCount; the search stopped unfinished.
  static constexpr bool kCounts = kMetric == kOctileCounts;
  std::uint32_t* count_g = nullptr;
  bool overflow = false;
  bool jumps = false;  // kCounts: search by jump points (run_jumps()) instead of every cell
  std::size_t lo = std::numeric_limits<std::size_t>::max(), hi = 0;
  int pw;  // padded width
  bool clearance_on, diagonals;
  int offset[8];
  double move_cost[8];
  double turn_cost, clear_cost;
  double near_charge[2] = {0.0, 0.0};  // the clearance charge of a cell away from / next to an obstacle
  double scale;  // quanta per unit of cost in bucket mode, else 1
  bool round_h;
  const CostModel* model;
  Cell goal;
  std::size_t start_p;
  Termination term;
  const Stopwatch* clock;
  long expansions = 0;
  bool timed_out = false;

  const double* hcell = nullptr;  // exact cell-level cost to the goal (turns ignored), or null
  // Whether the heuristic adds the fewest turns (min_turns()) to hcell. Off with integral weights:
  // Dial's buckets already make those searches cheap, and their tie order (hence the paths the
  // simulations and their pinned outputs follow) stays what it was.
  bool turn_term = false;
  // min_turns() depends only on the signs of dx, dy, dx - dy and dx + dy (its tests compare
  // those with 0, and a rotation by 90 degrees permutes them up to sign). A cell whose offset
  // to the goal keeps |dx|, |dy| >= 2 and |dx - dy|, |dx + dy| >= 3 gives every neighbour the
  // same signs, so its successors' turn terms come from this table, per sign class and move
  // direction: turn_cost * min_turns(), the same products. Filled by fill_turn_table().
  // Away from the rays none of the four is 0, so a class is their four sign bits.
  double turn_table[16][8] = {};

  static unsigned sign_class(int dx, int dy) {
    auto neg = [](int v) { return static_cast<unsigned>(v) >> 31; };
    return neg(dx) | neg(dy) << 1 | neg(dx - dy) << 2 | neg(dx + dy) << 3;
  }
  void fill_turn_table() {
    // Every class off the rays is met by an offset within [-3, 3]^2 (the 8 open sectors).
    for (int dy = -3; dy <= 3; ++dy) {
      for (int dx = -3; dx <= 3; ++dx) {
        if (dx == 0 || dy == 0 || dx == dy || dx == -dy) continue;
        for (int d = 0; d < 8; ++d) turn_table[sign_class(dx, dy)][d] = turn_cost * min_turns(dx, dy, d, diagonals);
      }
    }
  }
  // The table row for a cell at goal offset (dx, dy), or null near the goal's rays:
  // |dx|, |dy| >= 2 and |dx - dy|, |dx + dy| >= 3, as unsigned range tests.
  const double* turn_row(int dx, int dy) const {
    auto at_least = [](int v, unsigned k) { return static_cast<unsigned>(v) + (k - 1) > 2 * (k - 1); };
    const bool far = at_least(dx, 2) && at_least(dy, 2) && at_least(dx - dy, 3) && at_least(dx + dy, 3);
    return far ? turn_table[sign_class(dx, dy)] : nullptr;
  }

  double h(std::size_t p) const {
    if (hcell) return hcell[p];
    if constexpr (kCounts) {  // in moves, as the search's f: the octile distance's counts
      const int dx = std::abs(static_cast<int>(p % pw) - 1 - goal.x),
                dy = std::abs(static_cast<int>(p / pw) - 1 - goal.y);
      return counts_length(static_cast<std::uint32_t>(std::abs(dx - dy)), static_cast<std::uint32_t>(std::min(dx, dy)));
    }
    const double v = heuristic(*model, Cell{static_cast<int>(p % pw) - 1, static_cast<int>(p / pw) - 1}, goal) * scale;
    return round_h ? std::round(v) : v;
  }
  double w_distance = 0.0;

  static std::size_t cell_of(std::uint32_t s) { return kTurns ? s >> 3 : s; }

  // The moves move_allowed() permits out of padded cell p, bit d for direction d (only the four
  // orthogonal ones when the lattice is 4-connected). The move a -> b in direction d passes the
  // same three cells as b -> a in the opposite direction (d + 4), so the moves into p are this
  // mask rotated by four.
  // The blocked bits of the 3x3 block come from three 4-byte loads (the row below read one byte
  // early, so that no load passes the padded grid's last cell).
  unsigned open_moves(std::size_t p) const { return open_moves_at(grid, pw, diagonals, p); }
  [[gnu::always_inline]] static unsigned open_moves_at(const std::uint8_t* grid, int pw, bool diagonals,
                                                       std::size_t p) {
    static_assert(kBlocked == 1);
    auto load = [](const std::uint8_t* at) {  // at[0] in the low byte
      std::uint32_t v;
      std::memcpy(&v, at, sizeof v);
      if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
      return v;
    };
    // Bits 0, 1, 2: the blocked bits of the three low bytes (the multiply gathers them at 16-18).
    auto row = [](std::uint32_t v) { return ((v & 0x010101u) * 0x010204u) >> 16 & 7u; };
    const std::uint8_t* c = grid + p;
    const unsigned up = row(load(c - pw - 1)), mid = row(load(c - 1)), down = row(load(c + pw - 2) >> 8);
    // up: directions 5, 6, 7; mid: 4 and 0; down: 3, 2, 1.
    return kOpenMoves3x3[up | mid << 3 | down << 6] & (diagonals ? 0xFFu : 0x55u);
  }

  // The clearance term of entering padded cell p whose grid code is `code`: step_cost()'s
  // w_clearance * clearance_of() (the full weight next to an obstacle, else the band's share).
  // Without clearance clear_cost is 0, so a stale near bit (the grid keeps one from an earlier
  // solve) charges 0 too, and the band is only set with clearance on.
  double enter_charge(std::size_t p, std::uint8_t code) const {
    if constexpr (kBand) {
      if (band && !(code & kNear)) return band_charge[band[p]];
    }
    return near_charge[(code & kNear) != 0];
  }

  // The interrupt is polled from the first expansion on (a signal that came before the solve
  // stops it at once), the clock from the 1024th.
  bool out_of_budget() {
    if (expansions >= term.max_iterations ||
        (expansions % kCheckEvery == 0 &&
         (term.interrupted() || (expansions > 0 && clock->elapsed_ms() > term.budget_ms)))) {
      timed_out = true;
    }
    return timed_out;
  }

  // Dijkstra backwards from the goal over cells with turns ignored: out[p] = the least cost of
  // distance and clearance from p to the goal (+inf when the goal cannot be reached). A lower
  // bound of the true cost-to-go of every state of p, and a consistent one: the A* heuristic
  // when turns are weighted. The caller marks an occupied start free for this search (a
  // relaxation: the bound stays admissible, and symmetric, which bounds a move's f increase).
  // Returns false when the budget ran out.
  template <class Queue>
  bool reverse(Queue& q, double* out, std::size_t goal_p) {
    // The loop's fields in locals (its stores would make the compiler read them again).
    const std::uint8_t* const cells = grid;
    const int w = pw;
    const bool diag = diagonals;
    int off[8];
    double mc[8];
    std::copy_n(offset, 8, off);
    std::copy_n(move_cost, 8, mc);
    out[goal_p] = 0.0;
    q.push({0.0, 0.0, static_cast<std::uint32_t>(goal_p)});
    while (!q.empty()) {
      const Entry e = q.pop();
      const std::size_t b = e.state;
      if (e.g > out[b]) continue;
      if (out_of_budget()) return false;
      ++expansions;
      const double enter = e.g + enter_charge(b, cells[b]);
      const unsigned out_moves = open_moves_at(cells, w, diag, b);
      for (unsigned in_moves = ((out_moves >> 4) | (out_moves << 4)) & 0xFFu; in_moves != 0; in_moves &= in_moves - 1) {
        const int d = std::countr_zero(in_moves);
        const std::size_t a =
            b - static_cast<std::size_t>(static_cast<std::ptrdiff_t>(off[d]));  // a -> b goes in direction d
        const double nd = enter + mc[d];
        if (nd < out[a]) {
          out[a] = nd;
          q.push({nd, nd, static_cast<std::uint32_t>(a)});
          // The rows above and below a, which its expansion reads a few bands later: the
          // wavefront reaches them first here, so they are not yet in cache.
          __builtin_prefetch(out + a - w);
          __builtin_prefetch(out + a + w);
        }
      }
    }
    return true;
  }

  // The turn-weighted search: returns the goal's state, or -1 (no path, or stopped: see
  // timed_out).
  // The cost of one path from the start to the goal by the forward search's own sums (ng below),
  // an upper bound on the optimum it will find (+inf when none is found): from each cell a move
  // to a neighbour whose cost to go, with the step, is the cell's own (the backward phase set it
  // from that neighbour, so one always is), the incoming direction kept where it is one of them.
  // No state of f above it is ever popped before the goal, so the forward search need not keep
  // one (solve() adds the margin that covers the queue's quanta and the rounding: bound_slack).
  // Only when every move costs something: the cost to go then falls at each step, so the walk
  // ends within `cells` steps (with free moves it could circle among cells of equal cost to go).
  double path_bound(std::size_t goal_p, std::size_t cells) const {
    if (!(std::min(move_cost[0], diagonals ? move_cost[1] : move_cost[0]) > 0.0)) return kInf;
    double g = 0.0;
    int in = kNoDir;
    std::size_t p = start_p;
    for (std::size_t steps = 0; p != goal_p; ++steps) {
      if (steps > cells) return kInf;  // a guard only
      int pick = -1;
      for (unsigned moves = open_moves(p); moves != 0; moves &= moves - 1) {
        const int d = std::countr_zero(moves);
        const std::size_t b = p + offset[d];
        if (hcell[b] == kInf) continue;
        // reverse()'s sum for the move p -> b, in its order.
        const double via = hcell[b] + enter_charge(b, grid[b]) + move_cost[d];
        if (via == hcell[p] && (pick < 0 || d == in)) pick = d;
      }
      if (pick < 0) return kInf;
      const std::size_t b = p + offset[pick];
      g += move_cost[pick];
      g += pick != in && in != kNoDir ? turn_cost : 0.0;
      g += enter_charge(b, grid[b]);
      in = pick;
      p = b;
    }
    return g;
  }

  // The turn-weighted search: returns the goal's state, or -1 (no path, or stopped: see
  // timed_out). States whose f passes `bound` are not kept (neither recorded nor queued). The
  // fields the loop reads are held in locals (its stores would make the compiler read them again).
  template <class Queue>
  std::int64_t run(Queue& q, std::uint32_t start_s, std::size_t goal_p, double bound) {
    static_assert(kTurns);
    std::uint32_t* const idx = index;
    Block* const pool = blocks;
    AStarPlanner::EightLinks* const link = links;
    const double* const hc = hcell;
    const std::uint8_t* const cells = grid;
    const int w = pw;
    const bool diag = diagonals;
    const double turn = turn_cost;
    const bool turn_on = turn_term;
    const int gx = goal.x + 1, gy = goal.y + 1;  // padded
    int off[8];
    double mc[8];
    std::copy_n(offset, 8, off);
    std::copy_n(move_cost, 8, mc);
    std::uint32_t next = used;
    q.push({h(start_p), 0.0, start_s});
    std::int64_t found = -1;
    while (!q.empty()) {
      const Entry e = q.pop();
      const bool at_start = e.state == kStartState;
      const std::size_t p = at_start ? start_p : cell_of(e.state);
      // The incoming direction (kNoDir at the start), and a turn's cost out of this state (none
      // out of the start's).
      const int in_slot = at_start ? kNoDir : static_cast<int>(e.state & 7);
      const double turn_from = at_start ? 0.0 : turn;
      // The state's g, from its record. An entry whose state was expanded since its g last fell
      // (the g negated) is stale: a cheaper entry for it came later, and left the queue first
      // (its f is lower, or the same with the later entry on top of the same level: every queue
      // here takes the last of equal entries first, or orders them by g).
      double eg = 0.0;
      if (!at_start) {
        eg = pool[e.aux].g[in_slot];
        if (std::signbit(eg)) continue;
      }
      if (p == goal_p) {
        found = e.state;
        break;
      }
      if (out_of_budget()) break;
      ++expansions;
      if (!at_start) {
        // A state of this cell expanded with a g below this one's by more than a turn has given
        // every successor of this one a lower g already (the same move from it costs at most a
        // turn more): none of the tests below would pass, so they are skipped (the expansion still
        // counts, as it did when it was made in vain). The margin covers the rounding of the sums.
        // The expanded states are those whose g is negated (a new g is stored positive). The test
        // is branch-free (& on the two comparisons, not &&): with a branch per direction the
        // mispredictions made the closed loop's 256 x 256 plans 1.3x slower. A g of -0.0 (a
        // state reached at no cost) does not count as expanded here: that only skips less.
        double* const gs = pool[e.aux].g;
        const double above = eg - turn - 1e-9 * (1.0 + eg);
        bool dominated = false;
        for (int k = 0; k < 8; ++k) dominated |= (gs[k] < 0.0) & (-gs[k] < above);
        gs[in_slot] = -eg;
        if (dominated) continue;
      }
      // The goal's offset from this cell, for the turn term of the heuristic.
      int gdx = 0, gdy = 0;
      const double* turns_row = nullptr;
      if (turn_on) {
        gdx = gx - static_cast<int>(p % static_cast<std::size_t>(w));
        gdy = gy - static_cast<int>(p / static_cast<std::size_t>(w));
        turns_row = turn_row(gdx, gdy);
      }
      // move_allowed(): a free neighbour, and for a diagonal both orthogonal ones (no corner cut).
      for (unsigned moves = open_moves_at(cells, w, diag, p); moves != 0; moves &= moves - 1) {
        const int d = std::countr_zero(moves);
        const std::size_t nq = p + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(off[d]));
        const std::uint8_t code = cells[nq];
        // step_cost(): distance, a turn if the direction changes, clearance if next to an obstacle.
        double ng = eg + mc[d];
        ng += d != in_slot ? turn_from : 0.0;  // + 0.0 leaves ng as it was
        ng += enter_charge(nq, code);
        // No test of hcell[nq] for +inf: the backward phase ran to the end over the same cells
        // (the start freed), and a permitted move p -> nq passes the cells nq -> p does, so nq
        // reaches the goal whenever p does, and every cell this search enters does.
        assert(hc[nq] != kInf);
        double f = ng + hc[nq];
        if (turn_on) f += turns_row ? turns_row[d] : turn * min_turns(gdx - kDirX[d], gdy - kDirY[d], d, diag);
        if (f > bound) continue;  // never popped before the goal
        std::uint32_t& slot = idx[nq];
        if (slot == 0) {  // first touch of this cell in this solve: the pool's next block
          slot = ++next;
          std::fill(pool[slot].g, pool[slot].g + 8, kInf);
          link[slot].cell = static_cast<std::uint32_t>(nq);
        }
        const std::uint32_t block = slot;
        Block& n = pool[block];
        if (std::fabs(n.g[d]) <= ng) continue;
        n.g[d] = ng;  // positive: not expanded with this g
        link[block].parent[d] = static_cast<std::uint8_t>(in_slot);
        q.push({f, ng, static_cast<std::uint32_t>(nq * 8 + static_cast<std::size_t>(d)), block});
        // The cost to go and the index of the rows above and below nq, which its expansion reads.
        __builtin_prefetch(hc + nq - w);
        __builtin_prefetch(hc + nq + w);
        __builtin_prefetch(idx + nq - w);
        __builtin_prefetch(idx + nq + w);
      }
    }
    used = next;
    return found;
  }

  // The turn-free search over cells, from start_p (its g already 0): returns the goal's cell, or
  // -1. Everything the loop reads is held in locals: its stores (a g, a move byte, a queue entry)
  // would otherwise make the compiler read the search's fields again after each. An entry's aux
  // is its cell's padded row * 16 + the move that reached it with that g (kNoMove at the start);
  // the move back to where it came from is not tried: it leads to a cell whose g is already no
  // more than the g it would give (the costs are not negative), so the test would reject it.
  static constexpr unsigned kNoMove = 8;
  template <class Queue>
  std::int64_t run_cells(Queue& q, std::size_t goal_p) {
    static_assert(!kTurns);
    std::uint64_t* const gs = free_g;
    std::uint32_t* const cs = count_g;
    std::uint8_t* const par = free_parent;
    const std::uint8_t* const cells = grid;
    const std::uint8_t* const band_cost = band;
    const double* const band_price = band_charge;
    const double near_price[2] = {near_charge[0], near_charge[1]};
    const int w = pw;
    const bool diag = diagonals;
    const int gx = goal.x + 1, gy = goal.y + 1;  // padded
    const double wd = w_distance, sc = scale;
    const bool rh = round_h;
    int off[8];
    double mc[8];
    std::copy_n(offset, 8, off);
    std::copy_n(move_cost, 8, mc);
    std::size_t written_lo = lo, written_hi = hi;
    // h_at()'s value, from the locals.
    auto hc = [&](int px, int py) {
      double v;
      if constexpr (kMetric == kAnyMetric) {
        v = heuristic(*model, Cell{px - 1, py - 1}, goal);
      } else if constexpr (kCounts) {
        const int dx = std::abs(px - gx), dy = std::abs(py - gy);
        v = counts_length(static_cast<std::uint32_t>(std::abs(dx - dy)), static_cast<std::uint32_t>(std::min(dx, dy)));
      } else {
        const int dx = std::abs(px - gx), dy = std::abs(py - gy);
        double hd;
        if constexpr (kMetric == kFourSum) {
          hd = dx + dy;
        } else if constexpr (kMetric == kEightMax) {
          hd = dx > dy ? dx : dy;
        } else {
          hd = (dx > dy ? dx : dy) + (kSqrt2 - 1.0) * (dx < dy ? dx : dy);
        }
        v = wd * hd;
      }
      v *= sc;
      return rh ? std::round(v) : v;
    };
    const auto start_row = static_cast<std::uint32_t>(start_p / static_cast<std::size_t>(w));
    q.push({hc(static_cast<int>(start_p - start_row * static_cast<std::size_t>(w)), static_cast<int>(start_row)), 0.0,
            static_cast<std::uint32_t>(start_p), start_row * 16 + kNoMove});
    std::int64_t found = -1;
    while (!q.empty()) {
      const Entry e = q.pop();
      const std::size_t p = e.state;
      // The counts of this cell's path (when e is not stale, its g is theirs).
      std::uint32_t ca = 0, cb = 0;
      if constexpr (kCounts) {
        const std::uint32_t rec = ~cs[p];
        ca = rec & 0xFFFFu;
        cb = rec >> 16;
        if (e.g > counts_length(ca, cb)) continue;  // stale: a cheaper entry came later
      } else {
        if (e.g > load_g(gs[p])) continue;  // stale: a cheaper entry came later
      }
      if (p == goal_p) {
        found = e.state;
        break;
      }
      if constexpr (kCounts) {
        if (ca >= kMaxCount || cb >= kMaxCount) [[unlikely]] {
          overflow = true;
          break;
        }
      }
      if (out_of_budget()) break;
      ++expansions;
      // The padded column and row of this cell, for the heuristic of its successors; the cells
      // an expansion may write lie within one row and column of it.
      const int py = static_cast<int>(e.aux >> 4), px = static_cast<int>(p) - py * w;
      written_lo = std::min(written_lo, p - static_cast<std::size_t>(w) - 1);
      written_hi = std::max(written_hi, p + static_cast<std::size_t>(w) + 2);
      const unsigned in = e.aux & 15u;
      const unsigned back = in == kNoMove ? 0u : 1u << ((in + 4) & 7u);
      // move_allowed(): a free neighbour, and for a diagonal both orthogonal ones (no corner cut).
      for (unsigned moves = open_moves_at(cells, w, diag, p) & ~back; moves != 0; moves &= moves - 1) {
        const int d = std::countr_zero(moves);
        const std::size_t nq = p + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(off[d]));
        const int ny = py + kDirY[d];
        if constexpr (kCounts) {
          // step_cost() is w_distance times the move's length: one more straight or diagonal move.
          const std::uint32_t na = ca + (~d & 1), nb = cb + (d & 1);
          const double ng = counts_length(na, nb);
          if (load_counts_length(cs[nq]) <= ng) continue;  // (0xFFFF, 0xFFFF) where not yet reached
          cs[nq] = store_counts(na, nb);
          par[nq] = static_cast<std::uint8_t>(d);
          // f = the counts of the path plus those of the octile distance to the goal.
          const int dx = std::abs(px + kDirX[d] - gx), dy = std::abs(ny - gy);
          const double f = counts_length(na + static_cast<std::uint32_t>(std::abs(dx - dy)),
                                         nb + static_cast<std::uint32_t>(std::min(dx, dy)));
          q.push({f, ng, static_cast<std::uint32_t>(nq),
                  static_cast<std::uint32_t>(ny) * 16 + static_cast<std::uint32_t>(d)});
          continue;
        }
        // step_cost(): distance, and clearance if the cell is next to an obstacle or in the band.
        double ng = e.g + mc[d];
        if constexpr (kClear) {
          const std::uint8_t code = cells[nq];
          if constexpr (kBand) {
            ng += band_cost && !(code & kNear) ? band_price[band_cost[nq]] : near_price[(code & kNear) != 0];
          } else {
            ng += near_price[(code & kNear) != 0];
          }
        }
        if (load_g(gs[nq]) <= ng) continue;  // +inf where not yet reached
        gs[nq] = store_g(ng);
        par[nq] = static_cast<std::uint8_t>(d);
        q.push({ng + hc(px + kDirX[d], ny), ng, static_cast<std::uint32_t>(nq),
                static_cast<std::uint32_t>(ny) * 16 + static_cast<std::uint32_t>(d)});
      }
    }
    lo = written_lo;
    hi = written_hi;
    return found;
  }

  // Octile distance only (kCounts), with jump points: A* over the cells where an optimal path
  // may have to change direction, the rest of the lattice crossed by scans. Exact here because
  // every move's cost is its length alone (no turn, clearance or per-cell charge), so among the
  // optimal paths there is one that moves diagonally first and straight after, changing that
  // only next to an obstacle; the rules below generate those paths and no others:
  // - A straight scan in direction d stops at the goal, or at a cell with a free side neighbour
  //   whose cell behind it (one back against d) is blocked: that neighbour, and the diagonal
  //   towards it, are reached more cheaply through this cell than any other way ("forced").
  // - A diagonal scan stops at the goal, or at a cell from which a straight scan along either of
  //   its two components stops somewhere. With no corner cutting a diagonal move has no forced
  //   neighbours (a blocked cell beside it would have forbidden the move).
  // - A cell reached straight expands its direction and its forced neighbours' directions; one
  //   reached diagonally its direction and the direction's two components; the start all eight.
  // Each scan is capped at kMaxJump cells (the cell there is treated as a jump point: expanding
  // it continues the same scan), which bounds a successor's f above its parent's for the band
  // ring. A jump point's record is the counts of its path and the direction of the scan that
  // reached it, the cells between its parent and itself left unwritten (walk_back_counts()).
  static constexpr int kMaxJump = 64;
  bool free_at(std::size_t p) const { return (grid[p] & kBlocked) == 0; }
  // Whether a straight scan from padded cell p in direction d (even) stops within `cap` cells:
  // at the returned distance (0: it does not).
  [[gnu::always_inline]] int scan_straight(std::size_t p, unsigned d, std::size_t goal_p, int cap) const {
    const std::ptrdiff_t o = offset[d], left = offset[(d + 2) & 7u], right = offset[(d + 6) & 7u];
    std::size_t n = p;
    for (int k = 1; k <= cap; ++k) {
      n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(n) + o);
      if (!free_at(n)) return 0;
      if (n == goal_p) return k;
      const std::size_t behind = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(n) - o);
      if ((free_at(n + left) && !free_at(behind + left)) || (free_at(n + right) && !free_at(behind + right))) {
        return k;
      }
      if (k == cap) return k;
    }
    return 0;
  }
  // A diagonal scan from p in direction d (odd): the distance to where it stops, 0 if nowhere.
  [[gnu::always_inline]] int scan_diagonal(std::size_t p, unsigned d, std::size_t goal_p) const {
    const unsigned d1 = (d + 7) & 7u, d2 = (d + 1) & 7u;
    const std::ptrdiff_t o = offset[d], o1 = offset[d1], o2 = offset[d2];
    std::size_t c = p;
    for (int k = 1; k <= kMaxJump; ++k) {
      // move_allowed(): the cell and both orthogonal ones beside the move free.
      const std::size_t n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + o);
      if (!free_at(n) || !free_at(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + o1)) ||
          !free_at(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + o2))) {
        return 0;
      }
      c = n;
      if (c == goal_p || k == kMaxJump) return k;
      if (scan_straight(c, d1, goal_p, std::numeric_limits<int>::max()) != 0 ||
          scan_straight(c, d2, goal_p, std::numeric_limits<int>::max()) != 0) {
        return k;
      }
    }
    return 0;
  }
  template <class Queue>
  std::int64_t run_jumps(Queue& q, std::size_t goal_p) {
    static_assert(kCounts);
    std::uint32_t* const cs = count_g;
    std::uint8_t* const par = free_parent;
    const int w = pw;
    const int gx = goal.x + 1, gy = goal.y + 1;  // padded
    std::size_t written_lo = lo, written_hi = hi;
    auto h_counts = [&](int px, int py, std::uint32_t a, std::uint32_t b) {
      const int dx = std::abs(px - gx), dy = std::abs(py - gy);
      return counts_length(a + static_cast<std::uint32_t>(std::abs(dx - dy)), b + static_cast<std::uint32_t>(std::min(dx, dy)));
    };
    const auto start_row = static_cast<std::uint32_t>(start_p / static_cast<std::size_t>(w));
    q.push({h_counts(static_cast<int>(start_p - start_row * static_cast<std::size_t>(w)), static_cast<int>(start_row), 0, 0),
            0.0, static_cast<std::uint32_t>(start_p), start_row * 16 + kNoMove});
    std::int64_t found = -1;
    while (!q.empty()) {
      const Entry e = q.pop();
      const std::size_t p = e.state;
      const std::uint32_t rec = ~cs[p];
      const std::uint32_t ca = rec & 0xFFFFu, cb = rec >> 16;
      if (e.g > counts_length(ca, cb)) continue;  // stale: a cheaper entry came later
      if (p == goal_p) {
        found = e.state;
        break;
      }
      if (out_of_budget()) break;
      ++expansions;
      const int py = static_cast<int>(e.aux >> 4), px = static_cast<int>(p) - py * w;
      const unsigned in = e.aux & 15u;
      const unsigned open = open_moves_at(grid, w, true, p);
      unsigned dirs;  // the directions to scan, before open moves are applied
      if (in == kNoMove) {
        dirs = 0xFFu;
      } else if (in & 1u) {
        dirs = 1u << in | 1u << ((in + 7) & 7u) | 1u << ((in + 1) & 7u);
      } else {
        dirs = 1u << in;
        const std::size_t behind = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) - offset[in]);
        for (const unsigned s : {(in + 2) & 7u, (in + 6) & 7u}) {
          if (free_at(p + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(offset[s]))) &&
              !free_at(behind + static_cast<std::size_t>(static_cast<std::ptrdiff_t>(offset[s])))) {
            dirs |= 1u << s | 1u << (s == ((in + 2) & 7u) ? (in + 1) & 7u : (in + 7) & 7u);
          }
        }
      }
      for (unsigned moves = dirs & open; moves != 0; moves &= moves - 1) {
        const unsigned d = static_cast<unsigned>(std::countr_zero(moves));
        const int k = d & 1u ? scan_diagonal(p, d, goal_p) : scan_straight(p, d, goal_p, kMaxJump);
        if (k == 0) continue;
        const std::uint32_t na = ca + (d & 1u ? 0u : static_cast<std::uint32_t>(k)),
                            nb = cb + (d & 1u ? static_cast<std::uint32_t>(k) : 0u);
        if (na > kMaxCount || nb > kMaxCount) [[unlikely]] {
          overflow = true;
          lo = written_lo;
          hi = written_hi;
          return -1;
        }
        const std::size_t nq = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + k * offset[d]);
        const double ng = counts_length(na, nb);
        if (load_counts_length(cs[nq]) <= ng) continue;  // (0xFFFF, 0xFFFF) where not yet reached
        cs[nq] = store_counts(na, nb);
        par[nq] = static_cast<std::uint8_t>(d);
        written_lo = std::min(written_lo, nq);
        written_hi = std::max(written_hi, nq + 1);
        const int nx = px + k * kDirX[d], ny = py + k * kDirY[d];
        q.push({h_counts(nx, ny, na, nb), ng, static_cast<std::uint32_t>(nq),
                static_cast<std::uint32_t>(ny) * 16 + d});
      }
    }
    lo = written_lo;
    hi = written_hi;
    return found;
  }

  // The parent links walked back from the goal's state to the start.
  void walk_back(std::uint32_t found, Cell start, Path& path) const {
    auto cell = [this](std::size_t p) { return Cell{static_cast<int>(p % pw) - 1, static_cast<int>(p / pw) - 1}; };
    std::uint32_t st = found;
    if constexpr (kTurns) {
      while (st != kStartState) {
        const std::size_t p = st >> 3;
        const int d = static_cast<int>(st & 7);
        path.push_back(cell(p));
        const int in = links[index[p]].parent[d];
        st = in == kNoDir ? kStartState : static_cast<std::uint32_t>((p - offset[d]) * 8 + static_cast<std::size_t>(in));
      }
    } else if constexpr (kCounts) {
      // Back along each record's move until a cell whose record is the counts the path has
      // there: a jump point's parent, or a cell between them reached as cheaply (its own path
      // then serves as well). Counts only fall on the way, so this ends at the start.
      std::uint32_t rec = ~count_g[st];
      while (st != start_p) {
        path.push_back(cell(st));
        const unsigned d = free_parent[st];
        st = static_cast<std::uint32_t>(st - offset[d]);
        rec -= d & 1u ? 1u << 16 : 1u;
        while (~count_g[st] != rec) {
          path.push_back(cell(st));
          st = static_cast<std::uint32_t>(st - offset[d]);
          rec -= d & 1u ? 1u << 16 : 1u;
        }
      }
    } else {
      while (st != start_p) {
        path.push_back(cell(st));
        st = static_cast<std::uint32_t>(st - offset[free_parent[st]]);
      }
    }
    path.push_back(start);
    std::reverse(path.begin(), path.end());
  }
};

}  // namespace

template <class T>
void AStarPlanner::ZeroedArray<T>::ensure(std::size_t n, bool huge) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (n <= size) return;
  release();
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const std::size_t bytes = n * sizeof(T);
  if (huge && bytes >= kHuge) {
    // Zero pages from the kernel, the array on a 2 MiB boundary.
    map_bytes = bytes + kHuge;
    void* m = mmap(nullptr, map_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) throw std::bad_alloc();
    map = m;
    const auto a = reinterpret_cast<std::uintptr_t>(m);
    const std::uintptr_t aligned = (a + kHuge - 1) / kHuge * kHuge;
    madvise(reinterpret_cast<void*>(aligned), map_bytes - (aligned - a), MADV_HUGEPAGE);  // advice only
    data = reinterpret_cast<T*>(aligned);
  } else {
    if constexpr (alignof(T) > alignof(std::max_align_t)) {  // the pool's cache-line blocks
      data = static_cast<T*>(std::aligned_alloc(alignof(T), bytes));
      if (!data) throw std::bad_alloc();
      std::memset(static_cast<void*>(data), 0, bytes);
    } else {
      data = static_cast<T*>(std::calloc(n, sizeof(T)));
      if (!data) throw std::bad_alloc();
    }
  }
  size = n;
}

template <class T>
void AStarPlanner::ZeroedArray<T>::release() {
  if (map != nullptr) {
    munmap(map, map_bytes);
  } else {
    std::free(data);
  }
  data = nullptr;
  map = nullptr;
  map_bytes = 0;
  size = 0;
}

// The destructor (inline in the header) needs release() for every record kind.
template struct AStarPlanner::ZeroedArray<std::uint64_t>;
template struct AStarPlanner::ZeroedArray<std::uint32_t>;
template struct AStarPlanner::ZeroedArray<double>;
template struct AStarPlanner::ZeroedArray<std::uint8_t>;
template struct AStarPlanner::ZeroedArray<AStarPlanner::CellEight>;
template struct AStarPlanner::ZeroedArray<AStarPlanner::EightLinks>;
template struct AStarPlanner::ZeroedArray<AStarPlanner::Chunk>;

void AStarPlanner::update_grid(const Lattice& lat, bool need_near) {
  const int w = lat.width(), h = lat.height();
  const int pw = w + 2;
  const auto& occ = lat.occupancy();
  std::span<const int> flips;
  if (grid_valid_ && grid_w_ == w && grid_h_ == h && grid_lineage_ == lat.lineage() && (grid_near_ || !need_near) &&
      lat.changes_since(grid_revision_, flips)) {
    // The same lattice a few flips later: patch the flipped cells, and the near bits of the 3x3
    // block around each (a cell's near bit is the OR of the occupancy around it, itself included).
    for (const int i : flips) {
      const int x = i % w, y = i / w;
      std::uint8_t& c = grid_.get()[static_cast<std::size_t>(y + 1) * pw + (x + 1)];
      c = static_cast<std::uint8_t>((c & ~kBlocked) | (occ[static_cast<std::size_t>(i)] ? kBlocked : 0));
      if (!grid_near_) continue;
      for (int ny = std::max(0, y - 1); ny <= std::min(h - 1, y + 1); ++ny) {
        for (int nx = std::max(0, x - 1); nx <= std::min(w - 1, x + 1); ++nx) {
          bool near = false;
          for (int ay = std::max(0, ny - 1); ay <= std::min(h - 1, ny + 1) && !near; ++ay) {
            for (int ax = std::max(0, nx - 1); ax <= std::min(w - 1, nx + 1); ++ax) {
              if (occ[static_cast<std::size_t>(ay) * w + ax]) near = true;
            }
          }
          std::uint8_t& n = grid_.get()[static_cast<std::size_t>(ny + 1) * pw + (nx + 1)];
          n = static_cast<std::uint8_t>((n & ~kNear) | (near ? kNear : 0));
        }
      }
    }
    grid_revision_ = lat.revision();
    return;
  }
  // Built afresh: the lattice padded with one blocked ring, so neighbour lookups need no bounds
  // checks.
  const std::size_t cells = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  grid_.ensure(cells, true);  // on huge pages when large: a first plan faults it in at once
  grid_cells_ = cells;
  std::fill(grid_.get(), grid_.get() + cells, kBlocked);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = occ.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* dst = grid_.get() + static_cast<std::size_t>(y + 1) * pw + 1;
    for (int x = 0; x < w; ++x) dst[x] = src[x] ? kBlocked : 0;
  }
  if (need_near) {
    // 3x3 dilation of the real occupancy (outside is not an obstacle): per row, the OR of the
    // column of three around each cell, then of three of those. Including the cell itself is
    // harmless: only free cells are ever entered.
    // Both loops branch-free over whole rows (the compiler vectorises them).
    row_or_.assign(static_cast<std::size_t>(w) + 2, 0);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* mid = occ.data() + static_cast<std::size_t>(y) * w;
      const std::uint8_t* below = y > 0 ? mid - w : mid;
      const std::uint8_t* above = y + 1 < h ? mid + w : mid;
      std::uint8_t* col = row_or_.data() + 1;
      for (int x = 0; x < w; ++x) col[x] = static_cast<std::uint8_t>((below[x] | mid[x] | above[x]) != 0);
      std::uint8_t* dst = grid_.get() + static_cast<std::size_t>(y + 1) * pw + 1;
      for (int x = 0; x < w; ++x) {
        dst[x] = static_cast<std::uint8_t>(dst[x] | ((row_or_[x] | row_or_[x + 1] | row_or_[x + 2]) * kNear));
      }
    }
  }
  // nav2's inflation band, padded like the grid (static: the patches above never touch it).
  if (need_near && lat.has_clearance_band()) {
    const auto& band = lat.clearance_band();
    band_grid_.assign(cells, 0);
    for (int y = 0; y < h; ++y) {
      std::copy_n(band.data() + static_cast<std::size_t>(y) * w, w,
                  band_grid_.data() + static_cast<std::size_t>(y + 1) * pw + 1);
    }
  } else {
    band_grid_.clear();
  }
  grid_valid_ = true;
  grid_near_ = need_near;
  grid_w_ = w;
  grid_h_ = h;
  grid_lineage_ = lat.lineage();
  grid_revision_ = lat.revision();
}

PlanResult AStarPlanner::solve(const PlanRequest& request) {
  assert(request.lattice && request.cost);
  const Lattice& lat = *request.lattice;
  const CostModel& m = *request.cost;
  assert(m.weights.distance >= 0 && m.weights.turn >= 0 && m.weights.clearance >= 0);
  const Stopwatch clock;
  PlanResult result;
  const Cell start = request.start, goal = request.goal;
  if (auto trivial = answer_trivial_request(request)) return *std::move(trivial);  // bad ends, start == goal

  const bool clearance_on = m.weights.clearance != 0.0;
  update_grid(lat, clearance_on);
  const int pw = lat.width() + 2;
  const std::size_t cells = grid_cells_;

  // With no turn weight the incoming direction never matters: search cells, not (cell, dir).
  const bool turns_on = m.weights.turn != 0.0;
  assert(cells * 8 < kStartState);
  if (turns_on) {
    // The last solve's index entries back to none (before ensure(), which may replace the
    // arrays by larger zeroed ones).
    for (std::uint32_t b = 1; b <= eight_used_; ++b) eight_index_.get()[eight_links_.get()[b].cell] = 0;
    eight_used_ = 0;
    // The pool may need a block per cell (and block 0 is never used); on huge pages, as it is
    // filled from the front: only the blocks in use are resident.
    eight_index_.ensure(cells, true);
    eight_.ensure(cells + 1, true);
    eight_links_.ensure(cells + 1, true);
  } else {
    // What the last turn-free solves wrote back to +inf (the ranges lie inside the arrays they
    // were written in; an array replaced by ensure() comes zeroed anyway).
    if (free_hi_ > free_lo_) std::fill(free_g_.get() + free_lo_, free_g_.get() + free_hi_, 0);
    if (count_hi_ > count_lo_) std::fill(count_g_.get() + count_lo_, count_g_.get() + count_hi_, 0);
    free_lo_ = free_hi_ = count_lo_ = count_hi_ = 0;
    free_parent_.ensure(cells, true);
  }

  // Integral weights (the paper's 1/1/1 on the unit metric) go through Dial's bucket queue in
  // exact integer quanta; anything else through the banded heap. An inflation band makes the
  // clearance charges fractions of w_clearance (band cost / 252), which no small multiplier
  // makes integral: those searches take the exact non-integral queues.
  const bool banded = clearance_on && !band_grid_.empty();
  const double k = banded ? 0.0 : integral_scale(m, turns_on, clearance_on);
  const bool bucketed = k > 0.0;
  const double scale = bucketed ? k : 1.0;
  auto quant = [&](double v) { return bucketed ? std::round(v * scale) : v; };
  auto padded = [pw](Cell c) { return static_cast<std::size_t>(c.y + 1) * pw + (c.x + 1); };
  const std::size_t start_p = padded(start), goal_p = padded(goal);

  auto run = [&](auto& s) {
    s.grid = grid_.get();
    s.pw = pw;
    s.clearance_on = clearance_on;
    s.diagonals = m.connectivity == Connectivity::Eight;
    for (int d = 0; d < 8; ++d) {
      s.offset[d] = kDirY[d] * pw + kDirX[d];
      s.move_cost[d] = quant(m.weights.distance * move_length(m, d));
    }
    s.turn_cost = quant(m.weights.turn);
    s.clear_cost = quant(m.weights.clearance);
    s.near_charge[1] = clearance_on ? s.clear_cost : 0.0;
    if (banded) {
      // step_cost()'s charge, w_clearance * (band cost / kBandCostFull), once per band cost.
      for (int b = 0; b < 256; ++b) band_charge_[b] = m.weights.clearance * (b / kBandCostFull);
      s.band = band_grid_.data();
      s.band_charge = band_charge_;
    }
    s.scale = scale;
    s.round_h = bucketed;
    s.model = &m;
    s.w_distance = m.weights.distance;
    s.goal = goal;
    s.start_p = start_p;
    s.term = request.termination;
    s.clock = &clock;

    std::uint32_t start_s;
    if constexpr (std::remove_reference_t<decltype(s)>::kTurns) {
      start_s = kStartState;
    } else {
      start_s = static_cast<std::uint32_t>(start_p);
      if constexpr (std::remove_reference_t<decltype(s)>::kCounts) {
        s.count_g[start_p] = store_counts(0, 0);
      } else {
        s.free_g[start_p] = store_g(0.0);
      }
      s.lo = start_p;
      s.hi = start_p + 1;
    }

    // Weighted turns make the distance-only heuristic weak (the clearance term is most of F on
    // a cluttered map): search backwards over cells first for an exact turn-free cost-to-go.
    const bool two_phase = turns_on;
    if (two_phase) {
      // Every cell is written, so huge pages cost no extra memory and save the faults.
      hcell_.ensure(cells, true);
      std::fill(hcell_.get(), hcell_.get() + cells, kInf);
      s.hcell = hcell_.get();
      s.turn_term = !bucketed;
      if (s.turn_term) s.fill_turn_table();
    }
    std::int64_t found = -1;
    // What the forward queue's order may put ahead of an exact one: the width of its levels of
    // equal f (Dial's buckets: 1 quantum; the level queue: 2^-kQuantumBits of a band), twice over.
    double bound_slack = 0.0;
    auto search = [&](auto make_queue, auto make_forward_queue) {
      if (two_phase) {
        auto rq = make_queue(0.0);
        const std::uint8_t start_code = grid_.get()[start_p];
        grid_.get()[start_p] = static_cast<std::uint8_t>(start_code & ~kBlocked);
        const bool done = s.reverse(rq, hcell_.get(), goal_p);
        grid_.get()[start_p] = start_code;
        if (!done) return;
        if (hcell_.get()[start_p] == kInf) return;  // no path
      }
      auto q = make_forward_queue(s.h(start_p));
      if constexpr (std::remove_reference_t<decltype(s)>::kTurns) {
        // No state above the bound by more than the queue's slack and the rounding of the sums
        // (far below 1e-9 of them) is popped before the goal.
        const double bound = s.path_bound(goal_p, cells);
        found = s.run(q, start_s, goal_p, bound + bound_slack + 1e-9 * bound);
      } else if constexpr (std::remove_reference_t<decltype(s)>::kCounts) {
        found = s.jumps ? s.run_jumps(q, goal_p) : s.run_cells(q, goal_p);
      } else {
        found = s.run_cells(q, goal_p);
      }
    };
    if (bucketed) {
      // Ring: a move's largest f increase, its cost plus the heuristic's largest drop (at most
      // the cost of the move back).
      const std::size_t ring =
          std::bit_ceil(static_cast<std::size_t>(2 * (s.move_cost[0] + s.clear_cost) + s.turn_cost) + 1);
      if (buckets_.size() < ring) buckets_.resize(ring);  // a larger ring from an earlier solve serves too
      auto make = [&](double f0) {
        for (auto& b : buckets_) b.clear();
        BucketQueue q{buckets_};
        q.cur_f = f0;
        return q;
      };
      bound_slack = 2.0;
      search(make, make);
    } else {
      // Band width: a fraction of the cheapest move; ring: a move's largest f increase (as
      // above), in bands.
      const double diag = s.diagonals ? s.move_cost[1] : s.move_cost[0];
      const double cheapest = std::min(s.move_cost[0], diag);
      const double widest = std::max(s.move_cost[0], diag) + s.turn_cost + s.clear_cost;
      double band = (cheapest > 0.0 ? cheapest : 1.0) / kBandsPerMove;
      double span = (2.0 * widest + kSqrt2 * m.weights.distance + 2.0 * s.turn_cost) / band + 2.0;
      if (span > kMaxBuckets) {  // a few very large weights: wider bands, a bigger heap per band
        band *= span / kMaxBuckets;
        span = kMaxBuckets;
      }
      if constexpr (std::remove_reference_t<decltype(s)>::kCounts) {
        // Jump points: a successor up to kMaxJump moves away, its f at most twice that above
        // its parent's (the octile h falls by at most the jump's length), in bands of 1/64 move.
        using S = std::remove_reference_t<decltype(s)>;
        if (s.jumps) span = std::max(span, (2.0 * S::kMaxJump * kSqrt2 + 4.0) * kBandsPerMove);
      }
      const std::size_t ring = std::bit_ceil(static_cast<std::size_t>(span) + 1);
      if (band_ring_.size() < ring) band_ring_.resize(ring);  // a larger ring from an earlier solve serves too
      auto make = [&](double f0) {
        BandQueue q{
            band_ring_, band_chunks_, free_band_chunks_, band_sorted_, side_stack_, side_heap_, 1.0 / band, 0, 0,
            0,          Later{}};
        if constexpr (std::remove_reference_t<decltype(s)>::kCounts) {
          // Lengths in moves (the cheapest is 1), not in cost: the same bands in those units.
          q.count_g = s.count_g;
          q.per_band = kBandsPerMove;
        } else if constexpr (!std::remove_reference_t<decltype(s)>::kTurns) {
          q.free_g = s.free_g;
        }
        q.start(f0);
        return q;
      };
      // The backward phase (f = g) takes the banded queue in exact order, its stale entries
      // dropped against the cost to go: its bands hold many distinct sums of moves, which the level
      // queue would scan per push and pop (it did, at 1.1x these instructions on warehouse).
      auto make_reverse = [&](double f0) {
        BandQueue q{
            band_ring_, band_chunks_, free_band_chunks_, band_sorted_, side_stack_, side_heap_, 1.0 / band, 0, 0,
            0,          Later{}};
        q.plain_g = hcell_.get();
        q.start(f0);
        return q;
      };
      // The level queue's quanta must fit an int64: f is at most twice the cost of a path through
      // every state by its dearest move (g plus an admissible h), far inside on real lattices.
      const double f_cap = 2.0 * static_cast<double>(cells) * 9.0 * (widest + s.turn_cost);
      const bool quanta_fit = f_cap * std::ldexp(1.0 / band, kQuantumBits) < std::ldexp(1.0, 62);
      bool levels = false;
      if constexpr (std::remove_reference_t<decltype(s)>::kTurns) levels = quanta_fit;
      if (levels) {
        // The forward phase's levels are few and large: a ring slot per band.
        if (level_ring_.size() < ring) level_ring_.resize(ring);
        bound_slack = 2.0 * std::ldexp(band, -kQuantumBits);
        auto make_levels = [&](double f0) {
          LevelQueue q{level_ring_, chunks_, chunk_slabs_, free_chunks_, std::ldexp(1.0 / band, kQuantumBits)};
          q.start(f0);
          return q;
        };
        // The backward phase in unsorted bands when every move costs something and a move's
        // dearest step spans few of them (else the sorted bands above).
        const std::size_t settle_ring = HalfMoveBands<SettleItem>::ring_slots(cheapest, widest + s.clear_cost);
        if (settle_ring > 0) {
          if (settle_ring_.size() < settle_ring) settle_ring_.resize(settle_ring);
          auto make_settle = [&](double f0) {
            SettleQueue q{{settle_ring_, cheapest}};
            q.start(f0);
            return q;
          };
          search(make_settle, make_levels);
        } else {
          search(make_reverse, make_levels);
        }
      } else {
        search(make_reverse, make);
      }
    }

    result.iterations = s.expansions;
    if constexpr (std::remove_reference_t<decltype(s)>::kCounts) {
      count_lo_ = s.lo;
      count_hi_ = s.hi;
      if (s.overflow) return;  // the caller searches again with free_g
    } else if constexpr (!std::remove_reference_t<decltype(s)>::kTurns) {
      free_lo_ = s.lo;
      free_hi_ = s.hi;
    }
    if (found < 0) {
      result.status = s.timed_out ? PlanStatus::Timeout : PlanStatus::NoPath;
      return;
    }
    s.walk_back(static_cast<std::uint32_t>(found), start, result.path);
    result.status = PlanStatus::Exact;
    result.cost = evaluate(m, lat, result.path);
  };
  if (turns_on) {
    auto run_turns = [&](auto band_tag) {
      Search<CellEight, true, kAnyMetric, decltype(band_tag)::value> s;
      s.index = eight_index_.get();
      s.blocks = eight_.get();
      s.links = eight_links_.get();
      run(s);
      eight_used_ = s.used;
    };
    if (banded) {
      run_turns(std::true_type{});
    } else {
      run_turns(std::false_type{});
    }
  } else {
    // Clearance off: no band either (the band is only read with clearance on).
    bool overflowed = false;
    long carried = 0;  // expansions of a search over counts that overflowed
    auto run_free = [&](auto clear_tag, auto band_tag, auto metric_tag) {
      Search<CellStates, decltype(clear_tag)::value, decltype(metric_tag)::value, decltype(band_tag)::value> s;
      if constexpr (decltype(s)::kCounts) {
        count_g_.ensure(cells, true);
        s.count_g = count_g_.get();
        s.jumps = jump_points_;
      } else {
        free_g_.ensure(cells, true);
        s.free_g = free_g_.get();
      }
      s.free_parent = free_parent_.get();
      s.expansions = carried;
      run(s);
      if constexpr (decltype(s)::kCounts) {
        overflowed = s.overflow;
        carried = s.expansions;
      }
    };
    auto by_metric = [&](auto clear_tag, auto band_tag) {
      if (m.connectivity == Connectivity::Four) {
        run_free(clear_tag, band_tag, std::integral_constant<int, kFourSum>{});
      } else if (m.metric == Metric::Unit) {
        run_free(clear_tag, band_tag, std::integral_constant<int, kEightMax>{});
      } else if (!decltype(clear_tag)::value && m.weights.distance > 0.0) {
        // Distance only: the records are move counts (4 bytes a cell instead of 8), unless a
        // count would pass kMaxCount (paths of over 65,534 straight or diagonal moves, in a
        // maze): then the search runs again on doubles, its budget counting both.
        run_free(clear_tag, band_tag, std::integral_constant<int, kOctileCounts>{});
        if (overflowed) run_free(clear_tag, band_tag, std::integral_constant<int, kOctile>{});
      } else {
        run_free(clear_tag, band_tag, std::integral_constant<int, kOctile>{});
      }
    };
    if (!clearance_on) {
      by_metric(std::false_type{}, std::false_type{});
    } else if (banded) {
      by_metric(std::true_type{}, std::true_type{});
    } else {
      by_metric(std::true_type{}, std::false_type{});
    }
  }
  return result;
}

PlanResult plan_exact(const Lattice& lat, const CostModel& cost, Cell start, Cell goal) {
  AStarPlanner planner;
  PlanRequest req;
  req.lattice = &lat;
  req.cost = &cost;
  req.start = start;
  req.goal = goal;
  return planner.solve(req);
}

}  // namespace dmiasim
