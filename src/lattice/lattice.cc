#include "lattice/lattice.h"

#include <cassert>
#include <cmath>

namespace dmiasim {

Lattice::Lattice(int width, int height, double cell_m)
    : width_(width), height_(height), cell_m_(cell_m),
      static_(static_cast<std::size_t>(width) * height, 0),
      count_(static_cast<std::size_t>(width) * height, 0),
      occ_(static_cast<std::size_t>(width) * height, 0) {
  assert(width > 0 && height > 0 && cell_m > 0);
}

void Lattice::refresh(int i) {
  const std::uint8_t v = (static_[i] != 0 || count_[i] != 0) ? 1 : 0;
  if (v != occ_[i]) {
    occ_[i] = v;
    ++revision_;
  }
}

void Lattice::set_static(Cell c, bool blocked) {
  assert(inside(c));
  const int i = index(c);
  static_[i] = blocked ? 1 : 0;
  refresh(i);
}

void Lattice::add_dynamic(int i) {
  assert(i >= 0 && i < size());
  ++count_[i];
  refresh(i);
}

void Lattice::remove_dynamic(int i) {
  assert(i >= 0 && i < size() && count_[i] > 0);
  --count_[i];
  refresh(i);
}

void Lattice::set_dynamic_cells(std::span<const Cell> cells) {
  clear_dynamic();
  for (Cell c : cells) {
    if (!inside(c)) continue;
    const int i = index(c);
    if (count_[i] == 0) add_dynamic(i);
  }
}

void Lattice::clear_dynamic() {
  for (int i = 0; i < size(); ++i) {
    if (count_[i] != 0) {
      count_[i] = 0;
      refresh(i);
    }
  }
}

Cell Lattice::cell_at(const Vec2& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_m_)), static_cast<int>(std::floor(p.y() / cell_m_))};
}

}  // namespace dmiasim
