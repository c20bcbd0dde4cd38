// Planning problems for the statistical tests of DMIA-PP and AIS-PP: an optimal memory cell,
// then a 3 x 3 obstacle dropped on it (the paper's danger signal), and the exact optimum F*.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "cost/cost.h"
#include "planner/astar/astar.h"
#include "planner/planner.h"
#include "test_maps.h"

namespace dmiasim::testing_maps {

struct Problem {
  std::string name;
  Lattice lat;
  CostModel cost;
  Cell start, goal;
  Path memory;       ///< the optimal path before the block was dropped (empty: first plan)
  DangerInfo danger;
  double f_star = 0.0;
};

inline Lattice rooms() {
  return from_rows({
      "................................",
      "................................",
      "....######..........#######.....",
      "....######..........#######.....",
      "....######..........#######.....",
      "................................",
      "................................",
      "..........#########.............",
      "..........#########.............",
      "..........#########......####...",
      ".........................####...",
      "...............................#",
      "...####.........................",
      "...####........#######..........",
      "...####........#######..........",
      "...............#######..........",
      "................................",
      "..........................###...",
      "..........................###...",
      "................................",
      "................................",
      "....########....................",
      "................................",
      "................................",
  });
}

/// Drops a 3 x 3 block centred on the memory cell's middle cell and fills in the danger info.
/// False if that leaves no path.
inline bool drop_block(Problem& p, int radius) {
  const PlanResult before = plan_exact(p.lat, p.cost, p.start, p.goal);
  if (!has_path(before.status) || before.path.size() < 8) return false;
  p.memory = before.path;
  block_square(p.lat, p.memory[p.memory.size() / 2], 3, p.start, p.goal);
  p.danger = {};
  p.danger.radius = radius;
  for (std::size_t k = 1; k < p.memory.size(); ++k) {
    if (p.lat.occupied(p.memory[k])) {
      p.danger.points.push_back(p.memory[k]);
      p.danger.path_indices.push_back(static_cast<int>(k));
    }
  }
  const PlanResult after = plan_exact(p.lat, p.cost, p.start, p.goal);
  if (!has_path(after.status)) return false;
  p.f_star = after.cost.total;
  return true;
}

/// The replan problems: rooms (8- and 4-connected), and random maps with 15% obstacles.
inline std::vector<Problem> replan_problems(int radius) {
  std::vector<Problem> out;
  for (const Connectivity conn : {Connectivity::Eight, Connectivity::Four}) {
    for (const auto& [s, g] : {std::pair{Cell{0, 0}, Cell{31, 23}}, std::pair{Cell{0, 20}, Cell{30, 2}},
                               std::pair{Cell{2, 12}, Cell{31, 12}}}) {
      Problem p;
      p.name = std::string("rooms") + (conn == Connectivity::Four ? "4" : "8") + " (" + std::to_string(s.x) +
               "," + std::to_string(s.y) + ")";
      p.lat = rooms();
      p.cost.connectivity = conn;
      p.start = s;
      p.goal = g;
      if (drop_block(p, radius)) out.push_back(std::move(p));
    }
  }
  for (std::uint64_t map_seed = 1; out.size() < 12 && map_seed < 40; ++map_seed) {
    Problem p;
    p.name = "random15 seed " + std::to_string(map_seed);
    p.start = {1, 1};
    p.goal = {38, 37};
    p.lat = random_map(40, 40, 0.15, map_seed, p.start, p.goal);
    if (drop_block(p, radius)) out.push_back(std::move(p));
  }
  return out;
}

inline PlanRequest request_for(const Problem& p) {
  PlanRequest req;
  req.lattice = &p.lat;
  req.cost = &p.cost;
  req.start = p.start;
  req.goal = p.goal;
  req.memory = &p.memory;
  req.danger = p.danger;
  return req;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace dmiasim::testing_maps
