#include "planner/astar/astar.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <limits>

#include "lattice/lattice.h"

namespace dmiasim {
namespace {

constexpr std::uint8_t kBlocked = 1;  // occupied, or the padding ring around the lattice
constexpr std::uint8_t kNear = 2;     // 8-adjacent to an occupied cell (clearance term B)
constexpr long kCheckEvery = 1024;    // expansions between budget checks

}  // namespace

PlanResult AStarPlanner::solve(const PlanRequest& request) {
  assert(request.lattice && request.cost);
  const Lattice& lat = *request.lattice;
  const CostModel& m = *request.cost;
  const Stopwatch clock;
  PlanResult result;
  const Cell start = request.start, goal = request.goal;
  if (!lat.inside(start)) {
    result.status = PlanStatus::InvalidStart;
    return result;
  }
  if (!lat.inside(goal) || lat.occupied(goal)) {
    result.status = PlanStatus::InvalidGoal;
    return result;
  }
  if (start == goal) {
    result.status = PlanStatus::Exact;
    result.path = {start};
    result.cost = evaluate(m, lat, result.path);
    return result;
  }

  // The lattice padded with one blocked ring, so neighbour lookups need no bounds checks.
  const int w = lat.width(), h = lat.height();
  const int pw = w + 2, ph = h + 2;
  const std::size_t cells = static_cast<std::size_t>(pw) * ph;
  grid_.assign(cells, kBlocked);
  const auto& occ = lat.occupancy();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = occ.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* dst = grid_.data() + static_cast<std::size_t>(y + 1) * pw + 1;
    for (int x = 0; x < w; ++x) dst[x] = src[x] ? kBlocked : 0;
  }
  const bool clearance_on = m.weights.clearance != 0.0;
  if (clearance_on) {
    // 3x3 dilation of the real occupancy (outside is not an obstacle): a row pass, then columns.
    // Including the cell itself is harmless: only free cells are ever entered.
    row_near_.assign(cells, 0);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* src = occ.data() + static_cast<std::size_t>(y) * w;
      std::uint8_t* dst = row_near_.data() + static_cast<std::size_t>(y + 1) * pw + 1;
      for (int x = 0; x < w; ++x) {
        dst[x] = static_cast<std::uint8_t>((src[x] != 0) | (x > 0 && src[x - 1] != 0) |
                                           (x + 1 < w && src[x + 1] != 0));
      }
    }
    for (int y = 1; y <= h; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * pw;
      for (int x = 1; x <= w; ++x) {
        const std::size_t i = row + x;
        if (row_near_[i - pw] | row_near_[i] | row_near_[i + pw]) grid_[i] |= kNear;
      }
    }
  }

  // With no turn weight the incoming direction never matters: search cells, not (cell, dir).
  const bool turns_on = m.weights.turn != 0.0;
  const int slots = turns_on ? 9 : 1;
  const std::size_t states = cells * slots;
  if (stamp_.size() < states) {
    g_.resize(states);
    parent_.resize(states);
    stamp_.assign(states, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: every stamp could look current
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }

  int offset[8];
  double move_cost[8];
  for (int d = 0; d < 8; ++d) {
    offset[d] = kDirY[d] * pw + kDirX[d];
    move_cost[d] = m.weights.distance * move_length(m, d);
  }
  const bool diagonals = m.connectivity == Connectivity::Eight;
  const int dir_step = diagonals ? 1 : 2;
  const double turn_w = m.weights.turn, clear_w = m.weights.clearance;
  auto padded = [pw](Cell c) { return static_cast<std::size_t>(c.y + 1) * pw + (c.x + 1); };
  auto to_cell = [pw](std::size_t p) {
    return Cell{static_cast<int>(p % pw) - 1, static_cast<int>(p / pw) - 1};
  };
  const std::size_t goal_p = padded(goal);

  heap_.clear();
  const std::size_t start_p = padded(start);
  const std::uint32_t start_s = static_cast<std::uint32_t>(start_p * slots + (turns_on ? kNoDir : 0));
  g_[start_s] = 0.0;
  parent_[start_s] = -1;
  stamp_[start_s] = epoch_;
  heap_.push_back({heuristic(m, start, goal), 0.0, start_s});

  // Min-heap order on f; among equal f the deeper entry (larger g) first, then the lower state
  // index, so ties are broken the same way on every run.
  const auto later = [](const Entry& a, const Entry& b) {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.state > b.state;
  };
  long expansions = 0;
  std::int64_t found = -1;
  bool timed_out = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Entry e = heap_.back();
    heap_.pop_back();
    if (e.g > g_[e.state]) continue;  // stale: a cheaper entry for this state was expanded
    const std::size_t p = e.state / slots;
    if (p == goal_p) {
      found = e.state;
      break;
    }
    if (expansions >= request.termination.max_iterations ||
        (expansions % kCheckEvery == 0 && expansions > 0 &&
         clock.elapsed_ms() > request.termination.budget_ms)) {
      timed_out = true;
      break;
    }
    ++expansions;
    const int in_dir = turns_on ? static_cast<int>(e.state % 9) : kNoDir;
    for (int d = 0; d < 8; d += dir_step) {
      const std::size_t q = p + offset[d];
      const std::uint8_t code = grid_[q];
      if (code & kBlocked) continue;
      // Step 2 of move_allowed: no corner cutting on a diagonal move.
      if ((d & 1) && ((grid_[p + kDirX[d]] | grid_[p + kDirY[d] * pw]) & kBlocked)) continue;
      double g = e.g + move_cost[d];
      if (in_dir != kNoDir && in_dir != d) g += turn_w;
      if (clearance_on && (code & kNear)) g += clear_w;
      const std::uint32_t s = static_cast<std::uint32_t>(q * slots + (turns_on ? d : 0));
      if (stamp_[s] == epoch_ && g_[s] <= g) continue;
      stamp_[s] = epoch_;
      g_[s] = g;
      parent_[s] = static_cast<std::int64_t>(e.state);
      heap_.push_back({g + heuristic(m, to_cell(q), goal), g, s});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }

  result.iterations = expansions;
  if (found < 0) {
    result.status = timed_out ? PlanStatus::Timeout : PlanStatus::NoPath;
    return result;
  }
  for (std::int64_t s = found; s >= 0; s = parent_[static_cast<std::size_t>(s)]) {
    result.path.push_back(to_cell(static_cast<std::size_t>(s) / slots));
  }
  std::reverse(result.path.begin(), result.path.end());
  result.status = PlanStatus::Exact;
  result.cost = evaluate(m, lat, result.path);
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
