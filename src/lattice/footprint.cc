#include "lattice/footprint.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace dmiasim {

double centre_to_cell_m(int dx, int dy, double cell_m) {
  // In half cells: the square of a cell dx cells away starts |dx| - 1/2 cells from the centre.
  const double ex = std::max(0, 2 * std::abs(dx) - 1), ey = std::max(0, 2 * std::abs(dy) - 1);
  return 0.5 * cell_m * std::sqrt(ex * ex + ey * ey);
}

std::vector<CellOffset> footprint_offsets(double radius_m, double cell_m) {
  assert(cell_m > 0 && radius_m >= 0 && radius_m / cell_m <= kMaxFootprintRadiusCells);
  std::vector<CellOffset> out{{0, 0}};
  // Compared in half cells squared, integers up to the bound, so no offset is in or out by rounding.
  const double r_half = 2.0 * radius_m / cell_m;
  const double r2 = r_half * r_half;
  const int reach = static_cast<int>(std::ceil(radius_m / cell_m + 0.5));
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double ex = std::max(0, 2 * std::abs(dx) - 1), ey = std::max(0, 2 * std::abs(dy) - 1);
      if (ex * ex + ey * ey < r2) out.push_back({dx, dy});
    }
  }
  return out;
}

void mark_footprint_occupancy(std::span<std::uint8_t> cells, int width, int height, double cell_m, double radius_m,
                              std::uint8_t obstacle_bit, std::uint8_t occupied_bit) {
  assert(cells.size() == static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  assert(obstacle_bit != 0 && occupied_bit != 0 && (obstacle_bit & occupied_bit) == 0);
  const std::vector<CellOffset> disc = footprint_offsets(radius_m, cell_m);
  auto at = [&](int x, int y) -> std::uint8_t& { return cells[static_cast<std::size_t>(y) * width + x]; };
  auto st = [&](int x, int y) { return (at(x, y) & obstacle_bit) != 0; };
  if (disc.size() <= 1) {
    for (std::uint8_t& c : cells) {
      if ((c & obstacle_bit) != 0) c = static_cast<std::uint8_t>(c | occupied_bit);
    }
    return;
  }
  // The lattice's edge is a wall (the physics puts one there): centres closer than the radius to it.
  const double r = radius_m / cell_m;
  // Only obstacle cells with a 4-neighbour outside the obstacle can be the nearest obstacle of a
  // cell outside it, so only they stamp their disc.
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool border_wall = x + 0.5 < r || width - (x + 0.5) < r || y + 0.5 < r || height - (y + 0.5) < r;
      if (border_wall) at(x, y) = static_cast<std::uint8_t>(at(x, y) | occupied_bit);
      if (!st(x, y)) continue;
      at(x, y) = static_cast<std::uint8_t>(at(x, y) | occupied_bit);
      const bool edge = (x > 0 && !st(x - 1, y)) || (x + 1 < width && !st(x + 1, y)) || (y > 0 && !st(x, y - 1)) ||
                        (y + 1 < height && !st(x, y + 1));
      if (!edge) continue;
      for (const CellOffset& o : disc) {
        const int qx = x + o.dx, qy = y + o.dy;
        if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
        at(qx, qy) = static_cast<std::uint8_t>(at(qx, qy) | occupied_bit);
      }
    }
  }
}

std::uint8_t inflation_cost(double distance_m, double inscribed_m, double inflation_m, double cost_scaling_factor) {
  if (distance_m < inscribed_m || distance_m > inflation_m) return 0;
  const double c = 252.0 * std::exp(-cost_scaling_factor * (distance_m - inscribed_m));
  return static_cast<std::uint8_t>(std::clamp(std::floor(c), 0.0, 252.0));
}

std::vector<std::uint8_t> inflation_band(const std::vector<std::uint8_t>& blocked, int width, int height,
                                         double cell_m, double inscribed_m, double inflation_m,
                                         double cost_scaling_factor) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  assert(blocked.size() == n);
  std::vector<std::uint8_t> band(n, 0);
  if (!(inflation_m > inscribed_m)) return band;
  // The nearest obstacle square of a free cell belongs to an obstacle cell with a free
  // 4-neighbour, so only those are stamped; each stamp keeps the smallest distance in half cells^2.
  std::vector<std::uint32_t> best(n, std::numeric_limits<std::uint32_t>::max());
  const std::vector<CellOffset> disc = footprint_offsets(std::nextafter(inflation_m, inflation_m * 2 + 1), cell_m);
  auto is_blocked = [&](int x, int y) { return blocked[static_cast<std::size_t>(y) * width + x] != 0; };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!is_blocked(x, y)) continue;
      const bool border = (x > 0 && !is_blocked(x - 1, y)) || (x + 1 < width && !is_blocked(x + 1, y)) ||
                          (y > 0 && !is_blocked(x, y - 1)) || (y + 1 < height && !is_blocked(x, y + 1));
      if (!border) continue;
      for (const CellOffset& o : disc) {
        const int qx = x + o.dx, qy = y + o.dy;
        if (qx < 0 || qy < 0 || qx >= width || qy >= height) continue;
        const std::uint32_t ex = static_cast<std::uint32_t>(std::max(0, 2 * std::abs(o.dx) - 1));
        const std::uint32_t ey = static_cast<std::uint32_t>(std::max(0, 2 * std::abs(o.dy) - 1));
        std::uint32_t& b = best[static_cast<std::size_t>(qy) * width + qx];
        b = std::min(b, ex * ex + ey * ey);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (blocked[i] != 0 || best[i] == std::numeric_limits<std::uint32_t>::max()) continue;
    band[i] = inflation_cost(0.5 * cell_m * std::sqrt(static_cast<double>(best[i])), inscribed_m, inflation_m,
                             cost_scaling_factor);
  }
  return band;
}

}  // namespace dmiasim
