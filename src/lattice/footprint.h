// The robot's footprint on the lattice: a disc robot of radius r may put its centre on a cell only
// when no obstacle cell lies closer than r to that cell's centre. Distances are measured from the
// cell centre to the nearest point of the obstacle cell's square, so a robot whose centre keeps
// to such cells (and moves between 8-neighbours without cutting corners) never overlaps an
// obstacle cell. nav2's inflation layer measures centre to centre instead: this rule is nav2's
// inscribed radius grown by up to half a cell, the price of the guarantee.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace dmiasim {

/// A cell offset (dx, dy) in cells.
struct CellOffset {
  int dx = 0;
  int dy = 0;
};

/// The largest footprint radius, in cells: the disc then has about 51,000 cells, each a counter
/// update per obstacle cell that appears or leaves.
inline constexpr double kMaxFootprintRadiusCells = 128.0;

/// Metres from the centre of a cell to the nearest point of the cell (dx, dy) cells away.
double centre_to_cell_m(int dx, int dy, double cell_m);

/// The offsets of the cells closer than radius_m to a cell's centre (by centre_to_cell_m), the
/// cell itself first. A radius of at most half a cell gives the cell alone: the footprint then
/// changes nothing. Symmetric: (dx, dy) is listed iff (-dx, -dy) is.
std::vector<CellOffset> footprint_offsets(double radius_m, double cell_m);

/// Marks, in the cells of `cells` (width * height, row-major from the bottom row), the robot's
/// configuration-space obstacles of the cells that carry `obstacle_bit`: `occupied_bit` is set on
/// every cell whose centre lies closer than radius_m to such a cell (by centre_to_cell_m) or, when
/// the footprint covers more than the cell itself, to the lattice's edge; `obstacle_bit` is left
/// as it was. Without a footprint (radius_m at most half a cell) that is the obstacle cells alone.
/// This is the occupancy a Lattice with these static cells and set_footprint(radius_m) has while
/// no moving body is on it, for callers that need it without a whole Lattice (one byte a cell).
void mark_footprint_occupancy(std::span<std::uint8_t> cells, int width, int height, double cell_m, double radius_m,
                              std::uint8_t obstacle_bit, std::uint8_t occupied_bit);

/// nav2's inflation cost (costmap_2d InflationLayer::computeCost) on its 0..252 scale for a cell
/// whose centre is distance_m from the nearest obstacle cell, for a robot of radius
/// inscribed_m: 252 * exp(-cost_scaling_factor * (distance_m - inscribed_m)), rounded down;
/// 0 beyond inflation_m. Cells closer than inscribed_m are blocked (not priced).
std::uint8_t inflation_cost(double distance_m, double inscribed_m, double inflation_m, double cost_scaling_factor);

/// Per cell (row-major from the bottom row, width * height): the inflation cost of its distance
/// to the nearest blocked cell of `blocked`, 0 for blocked cells, for cells closer than
/// inscribed_m and for cells farther than inflation_m. Computed from the obstacle cells that
/// border free space, over the disc of inflation_m around each.
std::vector<std::uint8_t> inflation_band(const std::vector<std::uint8_t>& blocked, int width, int height,
                                         double cell_m, double inscribed_m, double inflation_m,
                                         double cost_scaling_factor);

}  // namespace dmiasim
