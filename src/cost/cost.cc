#include "cost/cost.h"

#include <cmath>
#include <cstdlib>
#include <unordered_set>

#include "lattice/lattice.h"

namespace dmiasim {
namespace {
constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kJump = -1;  // "direction" of a non-adjacent step: differs from every move
}

double move_length(const CostModel& m, int dir) {
  return (m.metric == Metric::Octile && (dir & 1)) ? kSqrt2 : 1.0;
}

int near_obstacle(const Lattice& lat, Cell c) {
  for (int d = 0; d < 8; ++d) {
    if (lat.occupied(Cell{c.x + kDirX[d], c.y + kDirY[d]})) return 1;
  }
  return 0;
}

double clearance_of(const Lattice& lat, Cell c) {
  if (near_obstacle(lat, c)) return 1.0;
  if (!lat.has_clearance_band() || !lat.inside(c)) return 0.0;
  return lat.band_cost(lat.index(c)) / kBandCostFull;
}

double step_cost(const CostModel& m, const Lattice& lat, int prev_dir, int dir, Cell to) {
  double c = m.weights.distance * move_length(m, dir);
  if (prev_dir != kNoDir && prev_dir != dir) c += m.weights.turn;
  if (m.weights.clearance != 0.0) c += m.weights.clearance * clearance_of(lat, to);
  return c;
}

CostBreakdown evaluate(const CostModel& m, const Lattice& lat, std::span<const Cell> path) {
  CostBreakdown b;
  int prev = kNoDir;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Cell a = path[i - 1], c = path[i];
    const int d = direction_of(a, c);
    if (d < 0) {
      b.distance += std::hypot(double(c.x - a.x), double(c.y - a.y));
      if (prev != kNoDir) ++b.turns;
      prev = kJump;  // a jump has no direction; the next move counts as a turn
    } else {
      b.distance += move_length(m, d);
      if (prev != kNoDir && prev != d) ++b.turns;
      prev = d;
    }
    if (near_obstacle(lat, c))
      ++b.clearance;
    else if (lat.has_clearance_band() && lat.inside(c))
      b.band += lat.band_cost(lat.index(c)) / kBandCostFull;
  }
  b.banded = lat.has_clearance_band();
  b.total = m.weights.distance * b.distance + m.weights.turn * b.turns +
            m.weights.clearance * (b.clearance + b.band);
  return b;
}

bool move_allowed(const CostModel& m, const Lattice& lat, Cell a, Cell b) {
  return move_allowed_on(
      m, [&lat](Cell c) { return lat.free(c); }, a, b);
}

PathCheck check_path(const CostModel& m, const Lattice& lat, std::span<const Cell> path) {
  if (path.empty()) return PathCheck::Empty;
  std::unordered_set<Cell, CellHash> seen;
  seen.reserve(path.size() * 2);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Cell c = path[i];
    if (!lat.inside(c)) return PathCheck::OutOfBounds;
    if (!seen.insert(c).second) return PathCheck::Repeat;
    if (i == 0) continue;
    if (lat.occupied(c)) return PathCheck::Occupied;
    const Cell a = path[i - 1];
    const int d = direction_of(a, c);
    if (d < 0 || ((d & 1) && m.connectivity == Connectivity::Four)) return PathCheck::NotContiguous;
    if ((d & 1) && (!lat.free(Cell{c.x, a.y}) || !lat.free(Cell{a.x, c.y}))) return PathCheck::CornerCut;
  }
  return PathCheck::Ok;
}

std::string_view to_string(PathCheck c) {
  switch (c) {
    case PathCheck::Ok: return "ok";
    case PathCheck::Empty: return "empty";
    case PathCheck::OutOfBounds: return "out of bounds";
    case PathCheck::NotContiguous: return "not contiguous";
    case PathCheck::Repeat: return "repeated cell";
    case PathCheck::Occupied: return "occupied cell";
    case PathCheck::CornerCut: return "corner cut";
  }
  return "?";
}

std::string_view to_string(Metric m) { return m == Metric::Unit ? "unit" : "octile"; }

}  // namespace dmiasim
