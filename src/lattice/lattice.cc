#include "lattice/lattice.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <utility>

namespace dmiasim {
namespace {

std::uint64_t next_lineage() {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

}  // namespace

Lattice::Lattice() : lineage_(next_lineage()) {}

Lattice::Lattice(int width, int height, double cell_m)
    : width_(width),
      height_(height),
      cell_m_(cell_m),
      static_(static_cast<std::size_t>(width) * height, 0),
      occ_(static_cast<std::size_t>(width) * height, 0),
      lineage_(next_lineage()) {
  assert(width > 0 && height > 0 && cell_m > 0);
}

Lattice::Lattice(const Lattice& o)
    : width_(o.width_), height_(o.height_), cell_m_(o.cell_m_), static_(o.static_), count_(o.count_),
      occ_(o.occ_), footprint_radius_m_(o.footprint_radius_m_), disc_(o.disc_), static_near_(o.static_near_),
      dyn_near_(o.dyn_near_), band_(o.band_), revision_(o.revision_), lineage_(next_lineage()), journal_from_(o.revision_) {}

Lattice& Lattice::operator=(const Lattice& o) {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  cell_m_ = o.cell_m_;
  static_ = o.static_;
  count_ = o.count_;
  occ_ = o.occ_;
  footprint_radius_m_ = o.footprint_radius_m_;
  disc_ = o.disc_;
  static_near_ = o.static_near_;
  dyn_near_ = o.dyn_near_;
  band_ = o.band_;
  revision_ = o.revision_;
  lineage_ = next_lineage();
  journal_.clear();
  journal_from_ = revision_;
  return *this;
}

Lattice::Lattice(Lattice&& o) noexcept
    : width_(o.width_), height_(o.height_), cell_m_(o.cell_m_), static_(std::move(o.static_)),
      count_(std::move(o.count_)), occ_(std::move(o.occ_)), footprint_radius_m_(o.footprint_radius_m_),
      disc_(std::move(o.disc_)), static_near_(std::move(o.static_near_)), dyn_near_(std::move(o.dyn_near_)),
      band_(std::move(o.band_)), revision_(o.revision_), lineage_(o.lineage_),
      journal_(std::move(o.journal_)), journal_from_(o.journal_from_) {
  o.lineage_ = next_lineage();
  o.journal_.clear();
  o.journal_from_ = o.revision_;
}

void Lattice::set_clearance_band(std::vector<std::uint8_t> cost) {
  assert(cost.empty() || cost.size() == static_cast<std::size_t>(size()));
  band_ = std::move(cost);
  lineage_ = next_lineage();
  journal_.clear();
  journal_from_ = revision_;
}

Lattice& Lattice::operator=(Lattice&& o) noexcept {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  cell_m_ = o.cell_m_;
  static_ = std::move(o.static_);
  count_ = std::move(o.count_);
  occ_ = std::move(o.occ_);
  footprint_radius_m_ = o.footprint_radius_m_;
  disc_ = std::move(o.disc_);
  static_near_ = std::move(o.static_near_);
  dyn_near_ = std::move(o.dyn_near_);
  band_ = std::move(o.band_);
  revision_ = o.revision_;
  lineage_ = o.lineage_;
  journal_ = std::move(o.journal_);
  journal_from_ = o.journal_from_;
  o.lineage_ = next_lineage();
  o.journal_.clear();
  o.journal_from_ = o.revision_;
  return *this;
}

void Lattice::record_flip(int i) {
  ++revision_;
  const std::size_t cap = std::max<std::size_t>(256, static_cast<std::size_t>(size()) / 8);
  if (journal_.size() >= cap) {  // keep the newer half: amortised O(1) per flip
    const std::size_t drop = journal_.size() / 2;
    journal_.erase(journal_.begin(), journal_.begin() + static_cast<std::ptrdiff_t>(drop));
    journal_from_ += drop;
  }
  journal_.push_back(i);
}

bool Lattice::changes_since(std::uint64_t r, std::span<const int>& flips) const {
  if (r < journal_from_ || r > revision_) return false;
  const std::size_t skip = static_cast<std::size_t>(r - journal_from_);
  flips = std::span<const int>(journal_.data() + skip, journal_.size() - skip);
  return true;
}

void Lattice::allocate_dynamic() {
  const auto n = static_cast<std::size_t>(size());
  count_.assign(n, 0);
  if (dilated()) dyn_near_.assign(n, 0);
}

void Lattice::refresh(int i) {
  // dyn_near_ is allocated together with count_: empty, no moving body has come yet.
  const bool dynamic = dilated() ? !dyn_near_.empty() && dyn_near_[i] != 0 : dynamic_count(i) != 0;
  const std::uint8_t v =
      dilated() ? ((static_near_[i] != 0 || dynamic) ? 1 : 0) : ((static_[i] != 0 || dynamic) ? 1 : 0);
  if (v != occ_[i]) {
    occ_[i] = v;
    record_flip(i);
  }
}

void Lattice::set_static(Cell c, bool blocked) {
  assert(inside(c));
  const int i = index(c);
  const std::uint8_t v = blocked ? 1 : 0;
  if (static_[i] == v) return;
  static_[i] = v;
  if (dilated()) {
    restamp_static(i);
  } else {
    refresh(i);
  }
}

void Lattice::add_dynamic(int i) {
  assert(i >= 0 && i < size());
  if (count_.empty()) allocate_dynamic();
  ++count_[i];
  if (dilated()) {
    if (count_[i] == 1) stamp_dynamic(i, +1);
  } else {
    refresh(i);
  }
}

void Lattice::remove_dynamic(int i) {
  assert(i >= 0 && i < size() && dynamic_count(i) > 0);
  --count_[i];
  if (dilated()) {
    if (count_[i] == 0) stamp_dynamic(i, -1);
  } else {
    refresh(i);
  }
}

void Lattice::stamp_dynamic(int i, int delta) {
  const int x = i % width_, y = i / width_;
  for (const CellOffset& o : disc_) {
    const int qx = x + o.dx, qy = y + o.dy;
    if (qx < 0 || qy < 0 || qx >= width_ || qy >= height_) continue;
    const int q = qy * width_ + qx;
    dyn_near_[static_cast<std::size_t>(q)] = static_cast<std::uint16_t>(dyn_near_[static_cast<std::size_t>(q)] + delta);
    refresh(q);
  }
}

void Lattice::restamp_static(int i) {
  const int x = i % width_, y = i / width_;
  for (const CellOffset& o : disc_) {
    const int qx = x + o.dx, qy = y + o.dy;
    if (qx < 0 || qy < 0 || qx >= width_ || qy >= height_) continue;
    std::uint8_t near = 0;
    for (const CellOffset& p : disc_) {
      const int px = qx + p.dx, py = qy + p.dy;
      if (px < 0 || py < 0 || px >= width_ || py >= height_) continue;
      if (static_[static_cast<std::size_t>(py * width_ + px)] != 0) {
        near = 1;
        break;
      }
    }
    const int q = qy * width_ + qx;
    static_near_[static_cast<std::size_t>(q)] = near != 0 || near_border(qx, qy) ? 1 : 0;
    refresh(q);
  }
}

bool Lattice::near_border(int x, int y) const {
  // The lattice's edge is a wall (the physics puts one there): centres closer than the radius to it.
  const double r = footprint_radius_m_ / cell_m_;
  return x + 0.5 < r || width_ - (x + 0.5) < r || y + 0.5 < r || height_ - (y + 0.5) < r;
}

void Lattice::set_footprint(double radius_m) {
  assert(radius_m >= 0 && radius_m / cell_m_ <= kMaxFootprintRadiusCells);
  footprint_radius_m_ = radius_m;
  disc_ = footprint_offsets(radius_m, cell_m_);
  assert(disc_.size() <= 0xFFFF);  // dyn_near_ counts at most the disc's cells
  const auto n = static_cast<std::size_t>(size());
  if (!dilated()) {
    static_near_.clear();
    dyn_near_.clear();
    for (int i = 0; i < size(); ++i) refresh(i);
    return;
  }
  // The static part: the static cells (bit 1) marked with their footprint (bit 2), then 0/1.
  static_near_ = static_;
  mark_footprint_occupancy(static_near_, width_, height_, cell_m_, radius_m, 1, 2);
  for (std::uint8_t& v : static_near_) v = (v & 2) != 0 ? 1 : 0;
  dyn_near_.clear();
  if (!count_.empty()) {
    dyn_near_.assign(n, 0);
    for (int i = 0; i < size(); ++i) {
      if (count_[static_cast<std::size_t>(i)] == 0) continue;
      const int x = i % width_, y = i / width_;
      for (const CellOffset& o : disc_) {
        const int qx = x + o.dx, qy = y + o.dy;
        if (qx < 0 || qy < 0 || qx >= width_ || qy >= height_) continue;
        ++dyn_near_[static_cast<std::size_t>(qy * width_ + qx)];
      }
    }
  }
  for (int i = 0; i < size(); ++i) refresh(i);
}

void Lattice::set_dynamic_cells(std::span<const Cell> cells) {
  clear_dynamic();
  for (Cell c : cells) {
    if (!inside(c)) continue;
    const int i = index(c);
    if (dynamic_count(i) == 0) add_dynamic(i);
  }
}

void Lattice::clear_dynamic() {
  if (count_.empty()) return;
  for (int i = 0; i < size(); ++i) {
    if (count_[i] != 0) {
      count_[i] = 0;
      if (dilated()) {
        stamp_dynamic(i, -1);
      } else {
        refresh(i);
      }
    }
  }
}

Cell Lattice::cell_at(const Vec2& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_m_)), static_cast<int>(std::floor(p.y() / cell_m_))};
}

}  // namespace dmiasim
