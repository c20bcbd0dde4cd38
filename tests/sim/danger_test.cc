// Step 0 / Definition 2, the danger check, through a whole Simulation: obstacles appear by
// schedule on known cells of a memory cell that a scripted planner fixed, so the event's danger
// points and their indices are known exactly. Every cell of the remaining memory cell after the
// robot's cell (the first one right after it, the goal too) that is occupied is a danger point,
// in path order, with its index counted from the robot's cell; cells behind the robot and its own
// cell are not.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "planner/factory.h"
#include "planner/planner.h"
#include "scenario/loader.h"
#include "sim/simulation.h"

namespace dmiasim {
namespace {

// The straight row y = 1 from x = 1 to x = 18 at the first call; no path afterwards (the robot
// then waits, so nothing after the first danger event depends on a planner).
class ScriptedPlanner final : public Planner {
 public:
  std::string_view name() const override { return "scripted"; }
  PlanResult solve(const PlanRequest& request) override {
    ++calls;
    PlanResult r;
    if (calls > 1) return r;  // NoPath
    for (int x = request.start.x; x <= request.goal.x; ++x) r.path.push_back(Cell{x, 1});
    r.status = PlanStatus::Exact;
    r.cost = evaluate(*request.cost, *request.lattice, r.path);
    return r;
  }
  int calls = 0;
};

// One cell per step along row 1 (10 m/s, dt 0.1 s, 1 m cells): after step k the robot's cell is
// x = 1 + k. Boxes of 0.8 m at cell centres appear at step 3, when the robot has just reached
// x = 4 (path index 3).
std::string scenario(const std::vector<Cell>& appear_at_step_3) {
  std::string s = R"(name: danger
dt_s: 0.1
max_steps: 6
lattice: {width: 20, height: 3}
robot: {start: [1, 1], goal: [18, 1], speed_mps: 10}
obstacles:
)";
  int k = 0;
  for (const Cell c : appear_at_step_3) {
    s += "  - {id: o" + std::to_string(k++) + ", type: static, shape: {box: [0.8, 0.8]}, pose: {position_m: [" +
         std::to_string(c.x) + ".5, " + std::to_string(c.y) + ".5]}, present: false, schedule: [{at_step: 3, action: appear}]}\n";
  }
  return s;
}

struct DangerRun {
  std::unique_ptr<Model> model;
  std::unique_ptr<Simulation> sim;
};

DangerRun simulate(const std::vector<Cell>& appear) {
  DangerRun r;
  r.model = std::make_unique<Model>(compile(load_scenario_text(scenario(appear), "danger.yaml", ".")));
  r.sim = std::make_unique<Simulation>(*r.model, std::make_unique<ScriptedPlanner>());
  r.sim->run();
  return r;
}

const PlanEvent* first_danger(const Simulation& sim) {
  for (const PlanEvent& ev : sim.events()) {
    if (ev.trigger == Trigger::Danger) return &ev;
  }
  return nullptr;
}

TEST(Danger, EveryOccupiedCellAheadIsADangerPointWithItsIndexFromTheRobot) {
  // Right after the robot (x = 5, index 1), two further on (x = 7, 11) and the goal (x = 18).
  const DangerRun r = simulate({{5, 1}, {7, 1}, {11, 1}, {18, 1}});
  const PlanEvent* ev = first_danger(*r.sim);
  ASSERT_NE(ev, nullptr) << "no danger event";
  EXPECT_EQ(ev->step, 3);
  EXPECT_EQ(ev->start, (Cell{4, 1}));
  EXPECT_EQ(ev->danger.points, (std::vector<Cell>{{5, 1}, {7, 1}, {11, 1}, {18, 1}}));
  EXPECT_EQ(ev->danger.path_indices, (std::vector<int>{1, 3, 7, 14}));
  // The indices count in the remaining memory cell, which starts at the robot's cell.
  ASSERT_EQ(ev->old_path.front(), ev->start);
  for (std::size_t i = 0; i < ev->danger.points.size(); ++i) {
    EXPECT_EQ(ev->old_path[static_cast<std::size_t>(ev->danger.path_indices[i])], ev->danger.points[i]);
  }
  EXPECT_EQ(r.sim->state().danger_signals, 1);
}

TEST(Danger, TheCellRightAfterTheRobotAloneRaisesTheSignal) {
  const DangerRun r = simulate({{5, 1}});
  const PlanEvent* ev = first_danger(*r.sim);
  ASSERT_NE(ev, nullptr) << "an obstacle on the robot's next cell raised no danger signal";
  EXPECT_EQ(ev->step, 3);
  EXPECT_EQ(ev->danger.points, (std::vector<Cell>{{5, 1}}));
  EXPECT_EQ(ev->danger.path_indices, (std::vector<int>{1}));
}

TEST(Danger, CellsBehindTheRobotAndOffThePathAreNoDanger) {
  // Behind it (x = 2, 3) and beside the path (row 2): no danger at all.
  const DangerRun r = simulate({{2, 1}, {3, 1}, {6, 2}, {9, 0}});
  EXPECT_EQ(first_danger(*r.sim), nullptr);
  EXPECT_EQ(r.sim->state().danger_signals, 0);
  EXPECT_EQ(r.sim->events().size(), 1u);  // only the initial plan
}

TEST(Danger, ThePointsComeInPathOrderAndOnlyOnce) {
  // Listed out of order, two of them side by side: the points come sorted along the path, once each.
  const DangerRun r = simulate({{16, 1}, {8, 1}, {9, 1}});
  const PlanEvent* ev = first_danger(*r.sim);
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(ev->danger.points, (std::vector<Cell>{{8, 1}, {9, 1}, {16, 1}}));
  EXPECT_EQ(ev->danger.path_indices, (std::vector<int>{4, 5, 12}));
}

// Simulation::danger_now() is the check the loop itself runs: read from inside the planner at
// the danger event (the state the loop just checked), it equals the request's danger points and
// indices. Before the boxes appear and once the plan is dropped it is empty; R is always set.
class RecordingPlanner final : public Planner {
 public:
  std::string_view name() const override { return "recording"; }
  PlanResult solve(const PlanRequest& request) override {
    ++calls;
    PlanResult r;
    if (calls == 2) {
      seen = sim->danger_now();
      asked = request.danger;
      return r;  // NoPath: the robot waits from here on
    }
    for (int x = request.start.x; x <= request.goal.x; ++x) r.path.push_back(Cell{x, 1});
    r.status = PlanStatus::Exact;
    r.cost = evaluate(*request.cost, *request.lattice, r.path);
    return r;
  }
  const Simulation* sim = nullptr;
  int calls = 0;
  DangerInfo seen, asked;
};

TEST(Danger, DangerNowIsTheLoopsOwnCheck) {
  const Model model = compile(load_scenario_text(scenario({Cell{6, 1}, Cell{9, 1}}), "danger.yaml", "."));
  auto planner = std::make_unique<RecordingPlanner>();
  RecordingPlanner* p = planner.get();
  Simulation sim(model, std::move(planner));
  p->sim = &sim;
  sim.start();
  sim.step();
  sim.step();
  EXPECT_TRUE(sim.danger_now().points.empty());  // the boxes appear at step 3
  EXPECT_EQ(sim.danger_now().radius, scenario_danger_radius(model.spec.planner));
  sim.step();
  ASSERT_EQ(p->calls, 2);
  EXPECT_EQ(p->seen.points, (std::vector<Cell>{Cell{6, 1}, Cell{9, 1}}));
  EXPECT_EQ(p->seen.points, p->asked.points);
  EXPECT_EQ(p->seen.path_indices, p->asked.path_indices);
  EXPECT_TRUE(sim.danger_now().points.empty());  // no plan any more: nothing to be in danger
}

// Simulation::drive() replaces the memory cell without a planning event; the robot follows it
// and the executed F counts the cells it enters.
TEST(Danger, DriveMovesTheRobotWithoutAnEvent) {
  const Model model = compile(load_scenario_text(scenario({}), "drive.yaml", "."));
  Simulation sim(model, std::make_unique<ScriptedPlanner>());
  sim.start();
  ASSERT_EQ(sim.state().robot_cell, (Cell{1, 1}));
  sim.drive({Cell{1, 1}, Cell{2, 1}});  // 1 m at 1 m per step
  sim.step();
  EXPECT_EQ(sim.state().robot_cell, (Cell{2, 1}));
  sim.drive({Cell{2, 1}});  // stay
  sim.step();
  EXPECT_EQ(sim.state().robot_cell, (Cell{2, 1}));
  EXPECT_EQ(sim.events().size(), 1u);  // the initial plan only
  EXPECT_EQ(sim.state().cells_entered, 2);
  EXPECT_NEAR(sim.state().executed.distance, 1.0, 1e-12);
}

}  // namespace
}  // namespace dmiasim
