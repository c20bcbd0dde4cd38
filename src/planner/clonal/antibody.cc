#include "planner/clonal/antibody.h"

#include <cassert>
#include <cmath>
#include <cstdlib>

#include "lattice/lattice.h"

namespace dmiasim {

void ScoreContext::reset(const Lattice& lat, const CostModel& cost, double infeasible_penalty) {
  lat_ = &lat;
  cost_ = &cost;
  penalty_ = infeasible_penalty;
  evaluations_ = 0;
  const std::size_t n = static_cast<std::size_t>(lat.size());
  if (near_stamp_.size() != n) {
    near_stamp_.assign(n, 0);
    near_.assign(n, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: every stamp could look current
    std::fill(near_stamp_.begin(), near_stamp_.end(), 0);
    epoch_ = 1;
  }
}

namespace {
// The cache's code for "8-adjacent to an occupied cell": above every band cost (0..252).
constexpr std::uint8_t kNearCode = 253;
}  // namespace

double ScoreContext::clearance(Cell c) {
  const int i = lat_->index(c);
  if (near_stamp_[i] != epoch_) {
    near_stamp_[i] = epoch_;
    near_[i] = near_obstacle(*lat_, c) ? kNearCode : lat_->band_cost(i);
  }
  const std::uint8_t v = near_[i];
  return v == kNearCode ? 1.0 : v / kBandCostFull;
}

ScoreContext::MoveScore ScoreContext::move(std::span<const Cell> path, int k) {
  assert(k >= 1 && k < static_cast<int>(path.size()));
  const Lattice& lat = *lat_;
  const CostModel& m = *cost_;
  const Cell a = path[k - 1], c = path[k];
  const int d = direction_of(a, c);
  const int pd = k >= 2 ? direction_of(path[k - 2], a) : -1;  // -1: no incoming direction
  MoveScore s;
  if (d < 0) {
    // A jump, scored as evaluate() scores it: Euclidean length, a turn if a move came before.
    s.f += m.weights.distance * std::hypot(double(c.x - a.x), double(c.y - a.y));
    if (pd >= 0) s.f += m.weights.turn;
    ++s.violations;
  } else {
    s.f += m.weights.distance * move_length(m, d);
    if (pd >= 0 && pd != d) s.f += m.weights.turn;
    if (d & 1) {
      if (m.connectivity == Connectivity::Four) ++s.violations;
      if (!lat.free(Cell{c.x, a.y}) || !lat.free(Cell{a.x, c.y})) ++s.violations;  // corner cut
    }
  }
  if (lat.inside(c)) {
    s.f += m.weights.clearance * clearance(c);
    if (lat.occupied(c)) ++s.violations;
  } else {
    s.f += m.weights.clearance * clearance_of(lat, c);
    ++s.violations;
  }
  return s;
}

ScoreContext::MoveScore ScoreContext::moves(std::span<const Cell> path, int lo, int hi) {
  MoveScore sum;
  if (lo < 1) lo = 1;
  const int last = static_cast<int>(path.size()) - 1;
  if (hi > last) hi = last;
  for (int k = lo; k <= hi; ++k) {
    const MoveScore s = move(path, k);
    sum.f += s.f;
    sum.violations += s.violations;
  }
  return sum;
}

void ScoreContext::score(Antibody& ab) {
  const MoveScore s = moves(ab.path, 1, static_cast<int>(ab.path.size()) - 1);
  ab.f = s.f;
  ab.violations = s.violations;
  // The first cell is the robot's: an occupied or outside start is not the path's fault.
  ab.affinity = ab.f + penalty_ * ab.violations;
  ab.hash = path_hash(ab.path);
  ++evaluations_;
}

std::uint64_t path_hash(std::span<const Cell> path) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const Cell c : path) {
    h ^= static_cast<std::uint32_t>(c.x);
    h *= 0x100000001b3ull;
    h ^= static_cast<std::uint32_t>(c.y);
    h *= 0x100000001b3ull;
  }
  return h;
}

Path straight_line(Cell a, Cell b, Connectivity conn) {
  Path line;
  const int dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1, sy = a.y < b.y ? 1 : -1;
  line.reserve(static_cast<std::size_t>(dx + dy + 1));
  int err = dx - dy;
  Cell c = a;
  line.push_back(c);
  while (c != b) {
    const int e2 = 2 * err;
    const bool step_x = e2 > -dy, step_y = e2 < dx;
    if (step_x) {
      err -= dy;
      c.x += sx;
    }
    if (step_x && step_y && conn == Connectivity::Four) line.push_back(c);  // x first, then y
    if (step_y) {
      err += dx;
      c.y += sy;
    }
    line.push_back(c);
  }
  return line;
}

void remove_loops(Path& path, int lattice_width, int lattice_height, std::vector<int>& seen) {
  const std::size_t n = static_cast<std::size_t>(lattice_width) * lattice_height;
  if (seen.size() < n) seen.assign(n, 0);
  auto slot = [&](Cell c) -> int* {
    if (c.x < 0 || c.y < 0 || c.x >= lattice_width || c.y >= lattice_height) return nullptr;
    return &seen[static_cast<std::size_t>(c.y) * lattice_width + c.x];
  };
  std::size_t w = 0;  // write position: path[0, w) is the loop-free prefix
  for (std::size_t r = 0; r < path.size(); ++r) {
    const Cell c = path[r];
    int* s = slot(c);
    if (s && *s > 0) {
      // c was visited at position *s - 1: cut the loop back to that visit.
      const std::size_t keep = static_cast<std::size_t>(*s);
      for (std::size_t i = keep; i < w; ++i) {
        if (int* t = slot(path[i])) *t = 0;
      }
      w = keep;
      continue;
    }
    path[w++] = c;
    if (s) *s = static_cast<int>(w);
  }
  path.resize(w);
  for (const Cell c : path) {
    if (int* t = slot(c)) *t = 0;  // leave the scratch all zero for the next call
  }
}

}  // namespace dmiasim
