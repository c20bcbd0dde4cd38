// The planning lattice: W x H square cells of side cell_m, each free or occupied.
// Obstacle cells = static map cells + a per-cell count of the moving bodies that overlap the cell.
// Occupancy is the configuration space of a disc robot (lattice/footprint.h): a cell is occupied
// when an obstacle cell lies closer than the footprint radius to its centre. Without a footprint
// (or with one of at most half a cell) occupancy and obstacle cells are the same.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cell.h"
#include "lattice/footprint.h"

namespace dmiasim {

/// The largest lattice a scenario, map or GPPC patch may ask for (cells).
inline constexpr long long kMaxLatticeCells = 16'777'216;

class Lattice {
 public:
  Lattice();
  /// width x height cells of side cell_m metres, all free.
  Lattice(int width, int height, double cell_m);
  /// A copy has the same cells but a new lineage() and no change history.
  Lattice(const Lattice& other);
  Lattice& operator=(const Lattice& other);
  /// A move keeps the lineage and the history; the moved-from lattice gets a new lineage.
  Lattice(Lattice&& other) noexcept;
  Lattice& operator=(Lattice&& other) noexcept;

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_m() const { return cell_m_; }
  int size() const { return width_ * height_; }

  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  int index(Cell c) const { return c.y * width_ + c.x; }
  Cell cell(int index) const { return {index % width_, index / width_}; }

  /// Occupied for the robot's centre: an obstacle cell (static, or overlapped by at least one
  /// moving body) within the footprint radius. Outside is not occupied.
  bool occupied(Cell c) const { return inside(c) && occ_[index(c)] != 0; }
  bool occupied(int index) const { return occ_[index] != 0; }
  /// An obstacle cell as rasterised: static, or overlapped by a moving body (no footprint).
  bool obstacle(Cell c) const { return inside(c) && obstacle(index(c)); }
  bool obstacle(int index) const { return static_[index] != 0 || dynamic_count(index) != 0; }
  /// Occupied only because an obstacle cell lies within the footprint radius (the inflated band).
  bool inflated(int index) const { return occ_[index] != 0 && !obstacle(index); }
  bool is_static(Cell c) const { return inside(c) && static_[index(c)] != 0; }
  bool is_static(int index) const { return static_[index] != 0; }
  /// Free: inside the lattice and not occupied.
  bool free(Cell c) const { return inside(c) && occ_[index(c)] == 0; }

  void set_static(Cell c, bool blocked);
  /// One more / one fewer moving body overlaps cell `index`.
  void add_dynamic(int index);
  void remove_dynamic(int index);
  /// Replaces the dynamic occupancy with exactly these cells (each counted once); used by tests
  /// and by the GPPC patch replay. Static cells are kept.
  void set_dynamic_cells(std::span<const Cell> cells);
  void clear_dynamic();

  /// The robot's footprint: from now on a cell is occupied when an obstacle cell, or the
  /// lattice's edge (a wall), lies closer than radius_m to its centre (0 <= radius_m <=
  /// kMaxFootprintRadiusCells cells). Occupancy
  /// changes are recorded like any other. Static cells set later update their neighbourhood.
  void set_footprint(double radius_m);
  double footprint_radius_m() const { return footprint_radius_m_; }
  /// The disc of cells the footprint covers around a cell (the cell itself first).
  const std::vector<CellOffset>& footprint() const { return disc_; }

  /// nav2's inflation cost band (0..252 per cell, footprint.h's inflation_band(); empty: none),
  /// priced by the clearance term B (cost/cost.h). It is the static map's band: moving bodies do
  /// not add to it, and static cells set later do not update it. Setting it gives the lattice a
  /// new lineage(), so an incremental planner that saw the old one starts afresh.
  void set_clearance_band(std::vector<std::uint8_t> cost);
  bool has_clearance_band() const { return !band_.empty(); }
  /// The band's cost of cell `index` (0 without a band).
  std::uint8_t band_cost(int index) const { return band_.empty() ? 0 : band_[static_cast<std::size_t>(index)]; }
  const std::vector<std::uint8_t>& clearance_band() const { return band_; }

  /// 0/1 per cell, row-major from the bottom row: the combined occupancy.
  const std::vector<std::uint8_t>& occupancy() const { return occ_; }
  const std::vector<std::uint8_t>& static_cells() const { return static_; }

  /// Cell centre in world metres.
  Vec2 centre(Cell c) const { return {(c.x + 0.5) * cell_m_, (c.y + 0.5) * cell_m_}; }
  /// The cell containing a world point (may be outside the lattice).
  Cell cell_at(const Vec2& p) const;

  /// Bumped on every change of occupancy (one per cell that flips); planners use it to notice a
  /// changed lattice.
  std::uint64_t revision() const { return revision_; }
  /// Unique per lattice object and per copy (never reused in a process): together with revision()
  /// it names one occupancy state, so a planner that saw (lineage, revision) can ask for the
  /// changes since then instead of diffing the whole lattice.
  std::uint64_t lineage() const { return lineage_; }
  /// The cells whose occupancy flipped after revision r, oldest first (a cell flipping twice is
  /// listed twice). False when that history is no longer kept: r is older than the last
  /// max(256, size() / 8) flips or newer than revision(); the caller then diffs occupancy().
  bool changes_since(std::uint64_t r, std::span<const int>& flips) const;

 private:
  void refresh(int index);
  /// Moving bodies overlapping the cell (count_ stays unallocated until the first body comes).
  std::uint16_t dynamic_count(int index) const { return count_.empty() ? 0 : count_[static_cast<std::size_t>(index)]; }
  /// Allocates count_ (and, with a footprint, dyn_near_) on the first moving body.
  void allocate_dynamic();
  void record_flip(int index);
  bool dilated() const { return disc_.size() > 1; }
  /// Adds `delta` to the dynamic footprint count of every cell in the disc around `index`.
  void stamp_dynamic(int index, int delta);
  /// The cell's centre is closer than the footprint radius to the lattice's edge.
  bool near_border(int x, int y) const;
  /// Recomputes the static footprint of the cells in the disc around `index`.
  void restamp_static(int index);

  int width_ = 0, height_ = 0;
  double cell_m_ = 1.0;
  std::vector<std::uint8_t> static_;   // 1 = static obstacle
  // Moving bodies overlapping the cell; empty until the first one is added (a lattice that never
  // sees one, e.g. a reachability copy or a map without obstacles, keeps 2 bytes a cell fewer).
  std::vector<std::uint16_t> count_;
  std::vector<std::uint8_t> occ_;      // static_near_ || dyn_near_ > 0 (no footprint: static_ || count_ > 0)
  double footprint_radius_m_ = 0.0;
  std::vector<CellOffset> disc_{CellOffset{}};  // the footprint's cells; {(0, 0)}: none
  std::vector<std::uint8_t> static_near_;  // a static cell within the footprint (with a footprint only)
  // Cells with moving bodies within the footprint (with a footprint, once count_ is allocated). At
  // most the disc's size (about 52,000 at kMaxFootprintRadiusCells), so 16 bits hold it.
  std::vector<std::uint16_t> dyn_near_;
  std::vector<std::uint8_t> band_;         // nav2 inflation cost per cell, or empty
  std::uint64_t revision_ = 0;
  std::uint64_t lineage_ = 0;
  // The flips numbered journal_from_ + 1 .. revision_, oldest first: the history changes_since()
  // serves. Bounded: past its cap the older half is dropped.
  std::vector<int> journal_;
  std::uint64_t journal_from_ = 0;
};

}  // namespace dmiasim
