// Vocabulary types shared by every module: lattice cells, paths, metric vectors.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

namespace dmiasim {

/// A lattice cell: integer column x (grows right) and row y (grows up); (0,0) is bottom-left.
struct Cell {
  int x = 0;
  int y = 0;
  friend constexpr bool operator==(Cell a, Cell b) = default;
  friend constexpr auto operator<=>(Cell a, Cell b) = default;
};

/// A path is an ordered list of contiguous cells, start first (paper eq. 1).
using Path = std::vector<Cell>;

/// A point or vector in world metres.
using Vec2 = Eigen::Vector2d;

/// Lattice connectivity: 4 (orthogonal moves) or 8 (diagonals too).
enum class Connectivity : int { Four = 4, Eight = 8 };

/// The 8 move directions, counter-clockwise from +x. Index i in [0,8): dx = kDirX[i], dy = kDirY[i].
/// Even indices are orthogonal moves, odd are diagonal.
inline constexpr int kDirX[8] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int kDirY[8] = {0, 1, 1, 1, 0, -1, -1, -1};
/// "No incoming direction" (the first cell of a path).
inline constexpr int kNoDir = 8;

/// Direction index of a unit move a->b, or -1 if b is not an 8-neighbour of a.
constexpr int direction_of(Cell a, Cell b) {
  const int dx = b.x - a.x, dy = b.y - a.y;
  for (int i = 0; i < 8; ++i) {
    if (kDirX[i] == dx && kDirY[i] == dy) return i;
  }
  return -1;
}

struct CellHash {
  std::size_t operator()(Cell c) const noexcept {
    return std::hash<std::uint64_t>{}((static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x)) << 32) |
                                      static_cast<std::uint32_t>(c.y));
  }
};

}  // namespace dmiasim
