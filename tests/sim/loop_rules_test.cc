// The loop's documented rules at and between cell centres, each pinned to exact steps, cells and
// counts. A scripted planner fixes every path and boxes appear or vanish by schedule, so nothing
// but the loop decides what happens. The robot drives 0.25 cells per step (2.5 m/s, dt 0.1 s,
// 1 m cells) along row 1: after step k it is at x = 1.5 + 0.25 k m, so it stands between two
// centres after steps 1-3 and at the centre of (2, 1) after step 4.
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

// Call 1: the row y = 1 from the start to the goal. Every later call answers `later` from the
// request's start: a detour over row 2 (up, along, down to the goal), or no path, or infeasible.
enum class Later { Detour, NoPath, Infeasible, Straight };

class ScriptedPlanner final : public Planner {
 public:
  explicit ScriptedPlanner(Later later) : later_(later) {}
  std::string_view name() const override { return "scripted"; }
  PlanResult solve(const PlanRequest& request) override {
    ++calls;
    starts.push_back(request.start);
    PlanResult r;
    const Cell s = request.start, g = request.goal;
    if (calls == 1 || later_ == Later::Straight) {
      for (int x = s.x; x <= g.x; ++x) r.path.push_back(Cell{x, 1});
      r.status = PlanStatus::Exact;
    } else if (later_ == Later::Detour) {
      r.path.push_back(s);
      for (int x = s.x; x < g.x; ++x) r.path.push_back(Cell{x, 2});  // up, then along row 2
      r.path.push_back(g);                                          // and down diagonally
      r.status = PlanStatus::Exact;
    } else if (later_ == Later::Infeasible) {
      for (int x = s.x; x <= g.x; ++x) r.path.push_back(Cell{x, 1});
      r.status = PlanStatus::Infeasible;  // its best antibody, kept but never driven
    } else {
      return r;  // NoPath
    }
    r.cost = evaluate(*request.cost, *request.lattice, r.path);
    return r;
  }
  int calls = 0;
  std::vector<Cell> starts;

 private:
  Later later_;
};

struct Box {
  Cell cell;
  long appear_step;
  long vanish_step = -1;  ///< -1: stays
};

std::string scenario(const std::vector<Box>& boxes, long max_steps) {
  std::string s = "name: loop-rules\ndt_s: 0.1\nmax_steps: " + std::to_string(max_steps) +
                  "\nlattice: {width: 12, height: 4}\nrobot: {start: [1, 1], goal: [10, 1], speed_mps: 2.5}\n";
  if (!boxes.empty()) s += "obstacles:\n";
  int k = 0;
  for (const Box& b : boxes) {
    s += "  - {id: b" + std::to_string(k++) + ", type: static, shape: {box: [0.8, 0.8]}, pose: {position_m: [" +
         std::to_string(b.cell.x) + ".5, " + std::to_string(b.cell.y) + ".5]}, present: false, schedule: [{at_step: " +
         std::to_string(b.appear_step) + ", action: appear}";
    if (b.vanish_step >= 0) s += ", {at_step: " + std::to_string(b.vanish_step) + ", action: disappear}";
    s += "]}\n";
  }
  return s;
}

struct LoopRun {
  std::unique_ptr<Model> model;
  std::unique_ptr<Simulation> sim;
  ScriptedPlanner* planner = nullptr;
  std::vector<double> x_m;  ///< the robot's x after each step (index 0: step 0)
  std::vector<WaitReason> waits;

  explicit LoopRun(const std::vector<Box>& boxes, Later later, long max_steps = 60) {
    model = std::make_unique<Model>(compile(load_scenario_text(scenario(boxes, max_steps), "loop.yaml", ".")));
    auto p = std::make_unique<ScriptedPlanner>(later);
    planner = p.get();
    sim = std::make_unique<Simulation>(*model, std::move(p));
    sim->start();
    x_m.push_back(sim->state().robot_m.x());
    waits.push_back(WaitReason::None);
    while (sim->step()) {
      x_m.push_back(sim->state().robot_m.x());
      waits.push_back(sim->state().waiting);
    }
    x_m.push_back(sim->state().robot_m.x());
    waits.push_back(sim->state().waiting);
  }
};

// README, "Where a replan starts (no reversing)": "Between two centres: the cell the robot is
// driving into, when that cell is free; the robot goes on to its centre and follows the new path
// from there, so it never turns back in the middle of a cell."
TEST(LoopRules, AReplanBetweenCentresStartsAtTheFreeCellAheadAndGoesOn) {
  const LoopRun r({{Cell{6, 1}, 1}}, Later::Detour);
  const auto& ev = r.sim->events();
  ASSERT_GE(ev.size(), 2u);
  EXPECT_EQ(ev[1].trigger, Trigger::Danger);
  EXPECT_EQ(ev[1].step, 1);
  EXPECT_EQ(ev[1].start, (Cell{2, 1}));  // the cell ahead, not the cell it came from
  // On into (2, 1): 1.75 after step 1, then 2.0, 2.25, its centre 2.5 after step 4; never back.
  EXPECT_DOUBLE_EQ(r.x_m[1], 1.75);
  EXPECT_DOUBLE_EQ(r.x_m[2], 2.0);
  EXPECT_DOUBLE_EQ(r.x_m[3], 2.25);
  EXPECT_DOUBLE_EQ(r.x_m[4], 2.5);
  for (std::size_t k = 1; k < r.x_m.size(); ++k) EXPECT_GE(r.x_m[k], r.x_m[k - 1]) << "turned back at step " << k;
  EXPECT_EQ(r.sim->state().outcome, Outcome::Reached);
  EXPECT_EQ(r.sim->state().danger_signals, 1);
  EXPECT_EQ(r.sim->state().wait_steps, 0);
}

// README, "Where a replan starts": "Only when the cell ahead is occupied (it cannot go on) does
// the replan start from the cell it came from, and the robot backs up to that centre." And
// Step 0: "every cell of the remaining memory cell (from the first cell whose centre the robot has
// not reached, up to the goal) that is now occupied is a danger point". So after a mid-cell replan
// whose first cell (the cell ahead) becomes occupied, that cell is a danger point of a danger
// replan from the cell behind: the robot backs up, it does not wait.
TEST(LoopRules, TheCellAheadOccupiedAfterAMidCellReplanIsADangerReplanAndABackUp) {
  // Step 1: (6, 1) is occupied (a replan from (2, 1), the cell ahead); step 2: (2, 1) itself.
  const LoopRun r({{Cell{6, 1}, 1}, {Cell{2, 1}, 2}}, Later::Detour);
  const auto& ev = r.sim->events();
  ASSERT_GE(ev.size(), 3u);
  EXPECT_EQ(ev[1].start, (Cell{2, 1}));
  EXPECT_EQ(ev[2].trigger, Trigger::Danger);
  EXPECT_EQ(ev[2].step, 2);
  EXPECT_EQ(ev[2].start, (Cell{1, 1}));  // the cell it came from
  EXPECT_EQ(ev[2].danger.points, (std::vector<Cell>{Cell{2, 1}}));
  EXPECT_EQ(ev[2].danger.path_indices, (std::vector<int>{1}));
  // It stood at 2.0 after step 2 and backs up to (1, 1)'s centre: 1.75, 1.5.
  EXPECT_DOUBLE_EQ(r.x_m[2], 2.0);
  EXPECT_DOUBLE_EQ(r.x_m[3], 1.75);
  EXPECT_DOUBLE_EQ(r.x_m[4], 1.5);
  EXPECT_EQ(r.sim->state().wait_steps, 0);  // it always moved
  EXPECT_EQ(r.sim->state().danger_signals, 2);
  // Executed cells: (1, 1), whose centre it backs up to (no new entry: the same cell), then the
  // detour (1, 2), (2, 2) ... (9, 2) and the goal (10, 1).
  EXPECT_EQ(r.sim->state().cells_entered, 11);
  EXPECT_EQ(r.sim->state().outcome, Outcome::Reached);
}

// README, "Each step", 1: "A step in which it does not move at all is a wait step: its next cell
// is occupied (`occupied`)". A planner that keeps answering through the occupied cell ahead leaves
// the robot standing: one `occupied` wait step per step the box stays (steps 4-9 here: it appears
// at step 3 on (3, 1), the robot reached (2, 1)'s centre at step 4, and it is gone from step 10 on).
// Every one of those steps is also a danger signal (the cell is on the remaining memory cell).
TEST(LoopRules, AnOccupiedNextCellIsOneOccupiedWaitStepPerStepItStays) {
  const LoopRun r({{Cell{3, 1}, 3, 10}}, Later::Straight);
  const SimState& s = r.sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_DOUBLE_EQ(r.x_m[4], 2.5);
  EXPECT_EQ(s.wait_steps_occupied, 6);  // steps 5, 6, 7, 8, 9, 10 (the box leaves at the end of step 10)
  EXPECT_EQ(s.wait_steps, 6);
  for (long k = 5; k <= 10; ++k) EXPECT_EQ(r.waits[static_cast<std::size_t>(k)], WaitReason::Occupied) << "step " << k;
  EXPECT_EQ(r.waits[4], WaitReason::None);
  EXPECT_EQ(r.waits[11], WaitReason::None);
  // Danger at the end of step 3 (mid-cell; the cell ahead (2, 1) is free, so the replan starts
  // there) and of steps 4-9: seven signals; at step 10 the box is gone.
  EXPECT_EQ(s.danger_signals, 7);
  EXPECT_EQ(s.replans, 7);
  EXPECT_EQ(r.planner->calls, 8);
}

// README, "Each step", 5: "after a proven `no_path` answer only once the lattice it knows (or its
// start) has changed, so a long wait is one event and one event frame". The box on (4, 1) appears
// at step 5 and leaves at step 20: one danger event (no path), no event while nothing changes, and
// one blocked event at step 20, when the lattice changed.
TEST(LoopRules, AProvenNoPathIsAskedAgainOnlyWhenTheLatticeChanges) {
  const LoopRun r({{Cell{4, 1}, 5, 20}}, Later::NoPath, 40);
  const auto& ev = r.sim->events();
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[1].trigger, Trigger::Danger);
  EXPECT_EQ(ev[1].step, 5);
  EXPECT_EQ(ev[2].trigger, Trigger::Blocked);
  EXPECT_EQ(ev[2].step, 20);
  const SimState& s = r.sim->state();
  EXPECT_EQ(s.outcome, Outcome::NoPath);  // the last answer (at step 20) was no path too
  // After step 5 the robot stands: every step 6-40 is a no_path wait (it never gets a path again).
  EXPECT_EQ(s.wait_steps_no_path, 35);
  EXPECT_EQ(s.wait_steps, 35);
}

// README, "Each step", 5: "after an `infeasible` or `timeout` answer (a randomised planner or a
// budget) every step, since the next attempt may find a path". From step 5 (the first infeasible
// answer) to step 30: one blocked event per step 6-30, each an infeasible wait.
TEST(LoopRules, AnInfeasibleAnswerIsAskedAgainEveryStep) {
  const LoopRun r({{Cell{4, 1}, 5}}, Later::Infeasible, 30);
  const auto& ev = r.sim->events();
  ASSERT_EQ(ev.size(), 2u + 25u);
  for (std::size_t i = 2; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].trigger, Trigger::Blocked);
    EXPECT_EQ(ev[i].step, static_cast<long>(i) + 4);
    EXPECT_TRUE(ev[i].memory_infeasible);  // Step 5: the kept best antibody is its memory cell
  }
  const SimState& s = r.sim->state();
  EXPECT_EQ(s.infeasible_events, 26);
  EXPECT_EQ(s.wait_steps_infeasible, 25);
  EXPECT_EQ(s.outcome, Outcome::Infeasible);
}

}  // namespace
}  // namespace dmiasim
