// The exact planner: A* over states (cell, incoming direction) with an admissible heuristic,
// giving the path of minimum F (cost/cost.h) or NoPath. The reference for every other planner.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "planner/planner.h"

namespace dmiasim {

class AStarPlanner final : public Planner {
 public:
  std::string_view name() const override { return "astar"; }
  /// Ignores request.memory and request.danger. Honours request.termination (iterations =
  /// node expansions, counting the backward pass over cells that runs first when turns are
  /// weighted; a budget hit before the goal gives Timeout, checked every 1024 expansions; so is
  /// an interrupt (Termination::interrupted(), SIGINT/SIGTERM), checked from the first one).
  PlanResult solve(const PlanRequest& request) override;
  /// Octile distance-only searches (8-connected, w_turn = w_clearance = 0) expand jump points
  /// only (on by default; exact there, see src/planner/README.md); off: every cell, as before,
  /// for comparisons. Other cost models never use them.
  void set_jump_points(bool on) { jump_points_ = on; }

  /// A queue entry and the search records (public only so that astar.cc's helpers can name them).
  struct Entry {
    double f, g;
    std::uint32_t state;
    /// turn-free searches: the cell's padded row * 16 + the move into it; turn-weighted ones:
    /// the number of the state's block in the pool of records (unused for the start's state)
    std::uint32_t aux = 0;
  };
  /// One touched cell's 8 states (cell, incoming direction d) when turns are weighted: their g,
  /// one cache line. Only the cells the search reaches get one, from a pool in the order they are
  /// first reached (a compact block of memory, however the search wanders over a large map); an
  /// index per padded cell names it. The start's (cell, no direction) state is kept apart: no move
  /// enters it.
  struct alignas(64) CellEight {
    /// per state: cost so far (+inf: not reached), negated once the state is expanded with it
    double g[8];
  };
  /// The rest of a pooled cell's record: read when the path is walked back, and when the index
  /// is cleared for the next solve.
  struct EightLinks {
    std::uint8_t parent[8];  ///< per state: the parent's incoming direction (kNoDir: the start)
    std::uint32_t cell;      ///< the padded cell the block belongs to
  };

  /// The banded queue's storage (non-integral weights): per band not yet reached a stack of
  /// chunks of entries (a slot starts empty, read as a full chunk, so the first push takes one).
  static constexpr std::uint32_t kBandChunkItems = 128;
  struct BandChunk {
    Entry items[kBandChunkItems];
    std::int32_t below;  ///< the chunk under this one in its band's stack, or -1
  };
  struct BandSlot {
    std::int32_t top = -1;                 ///< the chunk on top, or -1
    std::uint32_t fill = kBandChunkItems;  ///< entries in the top chunk
  };

  /// One entry of the backward phase's unsorted bands (astar.cc's SettleQueue).
  struct SettleItem {
    double g;
    std::uint32_t state;
  };

  /// One level of equal (quantised) f in the turn-weighted forward search's queue: a stack of
  /// (state, aux) kept in fixed chunks (no reallocation, no copying as it grows). No g: the
  /// search reads it from the state's record (an entry left behind by a cheaper one is told by
  /// its state having been expanded since).
  struct LevelItem {
    std::uint32_t state;
    std::uint32_t aux;  ///< the entry's aux (the state's block in the pool)
  };
  static constexpr std::uint32_t kChunkItems = 1024;
  struct Chunk {
    LevelItem items[kChunkItems];
    std::int32_t below;  ///< the chunk under this one in its level's stack, or -1
  };
  struct Level {
    std::int64_t quantum;
    std::int32_t top;     ///< the chunk on top of the stack
    std::uint32_t fill;   ///< items in the top chunk (1..kChunkItems)
  };

  /// A zero-filled array (public so that astar.cc's queues can hold some): pages no search
  /// touches are never faulted in, so a first plan pays (in time and resident memory) only for the
  /// parts of the map it reaches. With `huge`, a large one (2 MiB or more) is an anonymous mapping
  /// that asks for transparent huge pages: one fault per 2 MiB instead of per 4 KiB (thousands
  /// fewer on a big map), at the price of whole 2 MiB pages resident where the search reaches:
  /// worth it for arrays the search fills densely (the turn-free records, the padded grid, the cost
  /// to go, the turn-weighted pool, filled from the front) and for the index of that pool.
  template <class T>
  struct ZeroedArray {
    ZeroedArray() = default;
    ZeroedArray(const ZeroedArray&) = delete;
    ZeroedArray& operator=(const ZeroedArray&) = delete;
    ~ZeroedArray() { release(); }
    T* get() const { return data; }
    void ensure(std::size_t n, bool huge);
    void release();
    T* data = nullptr;
    void* map = nullptr;  // the mapping when it is one (else data is from calloc)
    std::size_t map_bytes = 0;
    std::size_t size = 0;
  };

 private:
  /// The padded lattice (blocked / near-obstacle bits) for the lattice state it was built from;
  /// a later solve on the same lattice patches it from Lattice::changes_since() instead of
  /// building it again.
  void update_grid(const Lattice& lat, bool need_near);

  /// The records when turns are free (one state per cell), as two arrays over the padded cells:
  /// g's bits XOR those of +inf (zero bytes, as a fresh mapping has them, mean +inf: no stamp,
  /// no clearing before a first plan), and the direction of the move into the cell. 9 bytes a
  /// cell; a solve resets the range of cells the previous one wrote.
  ZeroedArray<std::uint64_t> free_g_;
  ZeroedArray<std::uint8_t> free_parent_;
  std::size_t free_lo_ = 0, free_hi_ = 0;  ///< the cells [lo, hi) the last turn-free solve wrote
  /// Octile distance-only searches: per padded cell the straight and diagonal move counts of its
  /// path (4 bytes; zero bytes mean not reached), and the range the last one wrote.
  ZeroedArray<std::uint32_t> count_g_;
  bool jump_points_ = true;
  std::size_t count_lo_ = 0, count_hi_ = 0;
  /// The records when turns are weighted: per padded cell the number of its block in the pool
  /// (0: none yet; block 0 is never used), the pool of blocks and their links, and the blocks the
  /// last solve used (their cells' index entries are cleared by the next).
  ZeroedArray<std::uint32_t> eight_index_;
  ZeroedArray<CellEight> eight_;
  ZeroedArray<EightLinks> eight_links_;
  std::uint32_t eight_used_ = 0;
  ZeroedArray<std::uint8_t> grid_;  ///< padded lattice: blocked / near-obstacle bits
  std::size_t grid_cells_ = 0;      ///< its cells (the array may be larger, from a larger lattice)
  bool grid_valid_ = false, grid_near_ = false;
  int grid_w_ = 0, grid_h_ = 0;
  std::uint64_t grid_lineage_ = 0, grid_revision_ = 0;
  std::vector<std::uint8_t> band_grid_;  ///< padded inflation band (0..252), empty without one
  double band_charge_[256] = {};         ///< clearance charge per band cost
  std::vector<std::uint8_t> row_or_;  ///< one row of scratch for the near-obstacle dilation
  ZeroedArray<double> hcell_;         ///< per padded cell: turn-free cost to the goal
  /// Dial's buckets on integral f (integral weights).
  std::vector<std::vector<Entry>> buckets_;
  /// The banded queue (non-integral weights): its ring of bands, their chunks (the free ones
  /// listed), the band being drained sorted, and the entries pushed into that band: a stack
  /// (least on top) and a heap.
  std::vector<BandSlot> band_ring_;
  std::vector<std::unique_ptr<BandChunk>> band_chunks_;
  std::vector<std::int32_t> free_band_chunks_;
  std::vector<Entry> band_sorted_;
  std::vector<Entry> side_stack_, side_heap_;
  /// The turn-weighted searches' queue (non-integral weights): per band of f, its levels of
  /// (quantised) equal f; their chunks, and the free ones among them, kept between solves.
  std::vector<std::vector<Level>> level_ring_;
  /// The backward phase's unsorted bands (every move costing more than nothing), kept between solves.
  std::vector<std::vector<SettleItem>> settle_ring_;
  std::vector<Chunk*> chunks_;
  /// The chunks' storage, in slabs on huge pages (one fault per 2 MiB of queue, not per 4 KiB).
  std::vector<std::unique_ptr<ZeroedArray<Chunk>>> chunk_slabs_;
  std::vector<std::int32_t> free_chunks_;
};

/// Convenience: the optimum of F from start to goal on `lat` (status Exact or NoPath).
PlanResult plan_exact(const Lattice& lat, const CostModel& cost, Cell start, Cell goal);

}  // namespace dmiasim
