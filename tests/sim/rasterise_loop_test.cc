// The loop's incremental rasteriser against rasterising everything afresh: after every step each
// body's cells are what PhysicsWorld::cells() gives now, and the lattice (with the robot's
// footprint) is the lattice built from scratch out of the static map and those cells. A body that
// moved within its cells keeps them untouched (its row spans compare equal); the scene has both
// kinds of step, for discs, rotating boxes, a concave polygon in pieces, a crawler and a body
// that disappears, appears and jumps.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/factory.h"
#include "scenario/loader.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {

constexpr const char* kScene = R"(name: rasterise-loop
seed: 4
dt_s: 0.05
max_steps: 400
map:
  rows:
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "...........##..........."
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
obstacles:
  - {id: d1, type: dynamic, shape: {circle: 0.61}, pose: {position_m: [3.3, 9.2]}, dynamic: {velocity_mps: [2.6, 1.3]}}
  - {id: d2, type: dynamic, shape: {circle: 1.3}, pose: {position_m: [12.5, 10.5]}, dynamic: {velocity_mps: [-1.9, 2.2]}}
  - {id: d3, type: dynamic, shape: {circle: 0.35}, pose: {position_m: [19.4, 4.6]}, dynamic: {velocity_mps: [0.7, -3.1]}}
  - {id: b1, type: dynamic, shape: {box: [0.87, 0.93]}, pose: {position_m: [7.4, 5.2], angle_deg: 56.5}, dynamic: {velocity_mps: [1.1, -2.0], angular_velocity_dps: 80.6}}
  - {id: b2, type: dynamic, shape: {box: [2.2, 0.6]}, pose: {position_m: [17.1, 11.3], angle_deg: 5.0}, dynamic: {velocity_mps: [-2.4, 0.4], angular_velocity_dps: -52.9}}
  - {id: ell, type: velocity, shape: {polygon: [[-1.5, -1.5], [1.5, -1.5], [1.5, -0.4], [-0.4, -0.4], [-0.4, 1.5], [-1.5, 1.5]]}, pose: {position_m: [5.0, 3.0]}, velocity_mps: [0.5, 0.3], angular_velocity_dps: 23}
  - {id: worm, type: crawler, crawler: {cells: [[20, 2], [20, 3], [21, 3]], move_probability: 0.7}}
  - {id: late, type: static, shape: {box: [1.4, 1.0]}, pose: {position_m: [14.3, 4.7], angle_deg: 30}, present: false,
     schedule: [{at_step: 40, action: appear}, {at_step: 90, action: jump, pose: {position_m: [9.6, 11.2], angle_deg: 10}}, {at_step: 150, action: disappear}]}
robot: {start: [1, 1], goal: [22, 1], speed_mps: 0.01, radius_m: 0.6}
planner: {algorithm: astar}
)";

TEST(RasteriseLoop, IncrementalCellsAndLatticeEqualAFreshRasterisation) {
  const Model m = compile(load_scenario_text(kScene, "rasterise-loop.yaml", "."));
  Simulation sim(m, make_scenario_planner(m));
  sim.start();
  const int n = sim.world().body_count();
  std::vector<std::vector<int>> before(static_cast<std::size_t>(n));
  long changed = 0, kept = 0;
  for (long k = 1; k <= 400 && !sim.done(); ++k) {
    for (int i = 0; i < n; ++i)
      before[static_cast<std::size_t>(i)] = sim.state().body_cells[static_cast<std::size_t>(i)];
    sim.step();
    Lattice fresh(m.width, m.height, m.cell_m);
    for (int c = 0; c < fresh.size(); ++c) {
      if (m.static_blocked[static_cast<std::size_t>(c)] != 0) fresh.set_static(fresh.cell(c), true);
    }
    fresh.set_footprint(m.spec.robot.radius_m);
    std::vector<Cell> dynamic;
    for (int i = 0; i < n; ++i) {
      const auto& have = sim.state().body_cells[static_cast<std::size_t>(i)];
      std::vector<int> want;
      if (!m.obstacles[static_cast<std::size_t>(i)].fixed) sim.world().cells(i, want);
      ASSERT_EQ(have, want) << "step " << k << " body " << i;
      for (const int c : want) dynamic.push_back(fresh.cell(c));
      if (sim.world().body(i).moved) ++(have == before[static_cast<std::size_t>(i)] ? kept : changed);
    }
    fresh.set_dynamic_cells(dynamic);
    ASSERT_EQ(sim.state().lattice.occupancy(), fresh.occupancy()) << "step " << k;
    for (int c = 0; c < fresh.size(); ++c) {
      ASSERT_EQ(sim.state().lattice.obstacle(c), fresh.obstacle(c)) << "step " << k << " cell " << c;
    }
  }
  EXPECT_EQ(sim.state().step, 400);
  // Both rules ran often: bodies that moved onto other cells, and bodies that moved within theirs.
  EXPECT_GT(changed, 500);
  EXPECT_GT(kept, 500);
}

}  // namespace
}  // namespace dmiasim
