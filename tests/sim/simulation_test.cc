#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <memory>
#include <string>

#include "core/interrupt.h"
#include "cost/cost.h"
#include "model/model.h"
#include "planner/factory.h"
#include "sim/scenes.h"

namespace dmiasim {
namespace {

Model compiled(ScenarioSpec spec) { return compile(std::move(spec)); }

std::unique_ptr<Simulation> run(const Model& m, SimObserver* obs = nullptr) {
  auto sim = std::make_unique<Simulation>(m, make_scenario_planner(m));
  sim->set_observer(obs);
  sim->run();
  return sim;
}

ScenarioSpec empty_scene(int movers = 0) {
  MoversSceneDef d;
  d.movers = movers;
  return movers_scene(d);
}

// A box ping-ponging vertically through the robot's row (row 1) at x = x_m.
ObstacleSpec crossing_mover(double x_m, double speed_mps, const std::string& id = "crossing") {
  ObstacleSpec o;
  o.id = id;
  o.motion = MotionKind::Waypoints;
  o.shape.kind = ShapeKind::Box;
  o.shape.half_width_m = 0.45;
  o.shape.half_height_m = 0.45;
  o.waypoints.points_m = {Vec2(x_m, 6.5), Vec2(x_m, 0.5)};
  o.waypoints.speed_mps = speed_mps;
  o.waypoints.mode = WaypointMode::PingPong;
  o.pose.position_m = o.waypoints.points_m.front();
  return o;
}

void block(ScenarioSpec& s, Cell c) {
  s.map.blocked[static_cast<std::size_t>(c.y * s.width + c.x)] = 1;
  s.map.rows[static_cast<std::size_t>(s.height - 1 - c.y)][static_cast<std::size_t>(c.x)] = '#';
}

// Records, per step, the occupancy the robot saw before it moved, to check it never enters an
// occupied cell.
class EntryChecker final : public SimObserver {
 public:
  void on_event(const Simulation&, const PlanEvent&) override {}
  void on_step(const Simulation& sim) override {
    const SimState& s = sim.state();
    if (have_prev_ && s.entered.size() > prev_entered_) {
      for (std::size_t i = prev_entered_; i < s.entered.size(); ++i) {
        const Cell c = s.entered[i];
        if (prev_occ_[static_cast<std::size_t>(s.lattice.index(c))] != 0) ++violations;
      }
    }
    prev_occ_ = s.lattice.occupancy();
    prev_entered_ = s.entered.size();
    have_prev_ = true;
  }
  int violations = 0;

 private:
  bool have_prev_ = false;
  std::size_t prev_entered_ = 0;
  std::vector<std::uint8_t> prev_occ_;
};

TEST(Simulation, StaticRunFollowsTheInitialPlanToTheGoal) {
  const Model m = compiled(empty_scene());
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  ASSERT_EQ(sim->events().size(), 1u);
  EXPECT_EQ(sim->events()[0].trigger, Trigger::Initial);
  EXPECT_EQ(sim->events()[0].step, 0);
  // 61 moves along row 1 at one cell per step.
  EXPECT_EQ(s.step, 61);
  EXPECT_EQ(s.replans, 0);
  EXPECT_EQ(s.danger_signals, 0);
  EXPECT_TRUE(s.collisions.empty());
  ASSERT_EQ(s.entered.size(), 62u);
  EXPECT_EQ(s.entered.front(), (Cell{1, 1}));
  EXPECT_EQ(s.entered.back(), (Cell{62, 1}));
  // On an unchanging lattice the executed F is the planned F.
  const CostBreakdown planned = sim->events()[0].result.cost;
  EXPECT_DOUBLE_EQ(s.executed.total, planned.total);
  EXPECT_DOUBLE_EQ(s.executed.distance, planned.distance);
  EXPECT_EQ(s.executed.turns, planned.turns);
  EXPECT_EQ(s.executed.clearance, planned.clearance);
  const CostBreakdown again = evaluate(m.spec.cost, s.lattice, s.entered);
  EXPECT_DOUBLE_EQ(s.executed.total, again.total);
  EXPECT_EQ(s.trail_m.size(), 62u);
}

TEST(Simulation, SlowRobotCarriesDistanceAcrossCellBoundaries) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 12;
  d.height = 4;
  d.robot_speed_mps = 4.0;  // 0.4 cells per step
  const Model m = compiled(movers_scene(d));
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  // 9 cells at 0.4 cells per step: 22.5 -> the centre is reached during step 23.
  EXPECT_EQ(s.step, 23);
  EXPECT_EQ(s.entered.size(), 10u);
}

TEST(Simulation, MoversClearOfThePathNeverTriggerAReplan) {
  const Model m = compiled(empty_scene(10));
  auto sim = run(m);
  EXPECT_EQ(sim->state().outcome, Outcome::Reached);
  EXPECT_EQ(sim->state().replans, 0);
  EXPECT_TRUE(sim->state().collisions.empty());
}

TEST(Simulation, SameSeedSameRun) {
  ScenarioSpec spec = empty_scene(4);
  spec.obstacles.push_back(crossing_mover(20.5, 3.0));
  const Model m = compiled(spec);
  auto a = run(m);
  auto b = run(m);
  ASSERT_EQ(a->state().trail_m.size(), b->state().trail_m.size());
  for (std::size_t i = 0; i < a->state().trail_m.size(); ++i) {
    EXPECT_EQ(a->state().trail_m[i], b->state().trail_m[i]) << "step " << i;
  }
  ASSERT_EQ(a->events().size(), b->events().size());
  for (std::size_t i = 0; i < a->events().size(); ++i) {
    EXPECT_EQ(a->events()[i].step, b->events()[i].step);
    EXPECT_EQ(a->events()[i].result.path, b->events()[i].result.path);
  }
}

TEST(Simulation, DangerPointsAreOccupiedCellsOfTheRemainingMemoryCell) {
  ScenarioSpec spec = empty_scene();
  spec.obstacles.push_back(crossing_mover(20.5, 3.0, "c1"));
  spec.obstacles.push_back(crossing_mover(40.5, 2.0, "c2"));
  const Model m = compiled(spec);
  EntryChecker entries;
  auto sim = run(m, &entries);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_GE(s.danger_signals, 1);
  EXPECT_EQ(entries.violations, 0);
  long danger_events = 0;
  for (const PlanEvent& ev : sim->events()) {
    if (ev.trigger != Trigger::Danger) continue;
    ++danger_events;
    ASSERT_FALSE(ev.danger.points.empty());
    ASSERT_EQ(ev.danger.points.size(), ev.danger.path_indices.size());
    EXPECT_EQ(ev.danger.radius, m.spec.planner.dmia.danger_radius);
    for (std::size_t i = 0; i < ev.danger.points.size(); ++i) {
      const int j = ev.danger.path_indices[i];
      ASSERT_GE(j, 1);
      ASSERT_LT(static_cast<std::size_t>(j), ev.old_path.size());
      EXPECT_EQ(ev.old_path[static_cast<std::size_t>(j)], ev.danger.points[i]);
    }
    EXPECT_EQ(ev.old_path.front(), ev.start);
    if (has_path(ev.result.status)) {
      EXPECT_EQ(ev.result.path.front(), ev.start);
    }
  }
  EXPECT_EQ(danger_events, s.danger_signals);
  EXPECT_EQ(s.replans, static_cast<long>(sim->events().size()) - 1);
}

TEST(Simulation, EnclosedGoalEndsAsNoPathAfterMaxSteps) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 30;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{10, 4};
  for (int x = 9; x <= 11; ++x) {
    for (int y = 3; y <= 5; ++y) {
      if (Cell{x, y} != spec.robot.goal) block(spec, Cell{x, y});
    }
  }
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::NoPath);
  EXPECT_EQ(s.step, 30);
  EXPECT_EQ(s.replans, 30);  // one "blocked" replan per step
  EXPECT_EQ(s.entered.size(), 1u);
  for (std::size_t i = 1; i < sim->events().size(); ++i) EXPECT_EQ(sim->events()[i].trigger, Trigger::Blocked);
  EXPECT_EQ(s.robot_m, s.lattice.centre(spec.robot.start));
}

TEST(Simulation, GoalThatOpensLaterIsReached) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 100;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  // A door across the corridor that disappears at step 10.
  for (int y = 0; y < spec.height; ++y) {
    if (y != 1) block(spec, Cell{8, y});
  }
  ObstacleSpec door;
  door.id = "door";
  door.motion = MotionKind::Static;
  door.shape.kind = ShapeKind::Box;
  door.shape.half_width_m = 0.5;
  door.shape.half_height_m = 0.5;
  door.pose.position_m = Vec2(8.5, 1.5);
  ScheduleSpec open;
  open.step = 10;
  open.action = ScheduleAction::Disappear;
  door.schedule.push_back(open);
  spec.obstacles.push_back(door);
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_GE(s.replans, 9);
  EXPECT_EQ(sim->events()[0].result.status, PlanStatus::NoPath);
}

TEST(Simulation, CollisionsAreCountedOncePerContact) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 120;
  ScenarioSpec spec = movers_scene(d);
  // The goal walled in: the robot waits at its start while a box sweeps over it.
  spec.robot.goal = Cell{12, 4};
  for (int x = 11; x <= 13; ++x) {
    for (int y = 3; y <= 5; ++y) {
      if (Cell{x, y} != spec.robot.goal) block(spec, Cell{x, y});
    }
  }
  spec.obstacles.push_back(crossing_mover(1.5, 2.0, "sweeper"));
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  // 120 steps at 2 m/s over a 6 m leg: about 4 passes over the robot.
  EXPECT_GE(s.collisions.size(), 2u);
  EXPECT_LE(s.collisions.size(), 6u);
  for (std::size_t i = 0; i < s.collisions.size(); ++i) {
    EXPECT_EQ(s.collisions[i].id, "sweeper");
    if (i > 0) {
      EXPECT_GT(s.collisions[i].step, s.collisions[i - 1].step + 1);
    }
  }
}

TEST(Simulation, SensorRangeLimitsWhatCountsAsDanger) {
  ScenarioSpec spec = empty_scene();
  spec.obstacles.push_back(crossing_mover(30.5, 2.0));
  spec.robot.sensor_range_m = 3.0;
  const Model m = compiled(spec);
  auto sim = run(m);
  EXPECT_EQ(sim->state().outcome, Outcome::Reached);
  for (const PlanEvent& ev : sim->events()) {
    if (ev.trigger != Trigger::Danger) continue;
    // The robot stood in ev.start (or between it and its neighbour) when it perceived the point.
    for (Cell c : ev.danger.points) {
      const double d_m = (sim->state().lattice.centre(c) - sim->state().lattice.centre(ev.start)).norm();
      EXPECT_LE(d_m, 3.0 + 1.5) << "point " << c.x << "," << c.y;
    }
  }
}

TEST(Simulation, CrawlerRunsEndCleanlyOverManySeeds) {
  int reached = 0;
  const int seeds = 30;
  for (int seed = 1; seed <= seeds; ++seed) {
    MoversSceneDef d;
    d.movers = 0;
    d.width = 20;
    d.height = 12;
    d.max_steps = 300;
    d.seed = static_cast<std::uint64_t>(seed);
    ScenarioSpec spec = movers_scene(d);
    spec.robot.start = Cell{0, 0};
    spec.robot.goal = Cell{19, 11};
    ObstacleSpec o;
    o.id = "crawler";
    o.motion = MotionKind::Crawler;
    o.crawler.cells = {{9, 6}, {9, 5}, {10, 5}, {11, 5}, {12, 5}, {12, 6}, {12, 7}, {11, 7}};
    o.crawler.move_probability = 0.5;
    spec.obstacles.push_back(o);
    const Model m = compiled(spec);
    EntryChecker entries;
    auto sim = run(m, &entries);
    EXPECT_NE(sim->state().outcome, Outcome::Running);
    EXPECT_LE(sim->state().step, 300);
    EXPECT_EQ(entries.violations, 0) << "seed " << seed;
    if (sim->state().outcome == Outcome::Reached) ++reached;
  }
  // A single 8-cell crawler in an open 20 x 12 room almost never blocks the robot for good.
  EXPECT_GE(reached, seeds * 9 / 10);
}

TEST(Simulation, SnapshotDescribesTheCurrentMoment) {
  ScenarioSpec spec = empty_scene(3);
  const Model m = compiled(spec);
  Simulation sim(m, make_scenario_planner(m));
  sim.start();
  for (int i = 0; i < 5; ++i) sim.step();
  const Snapshot snap = sim.snapshot(&sim.events().back());
  EXPECT_EQ(snap.step, 5);
  EXPECT_TRUE(snap.is_event);
  EXPECT_EQ(snap.event_index, 0);
  EXPECT_EQ(snap.change_counter, 1);
  ASSERT_EQ(snap.bodies.size(), 3u);
  EXPECT_EQ(snap.bodies[0].id, "mover0");
  EXPECT_FALSE(snap.bodies[0].outline.polygons_m.empty());
  EXPECT_EQ(snap.trail_m.size(), 6u);
  EXPECT_EQ(snap.robot_m, sim.state().robot_m);
  ASSERT_FALSE(snap.path.empty());
  EXPECT_EQ(snap.path.front(), sim.state().robot_cell);
  EXPECT_EQ(snap.path.back(), spec.robot.goal);
  EXPECT_EQ(snap.planner, "astar");
}

// Requests an interrupt once the given step has completed, as a signal handler would.
class InterruptAt final : public SimObserver {
 public:
  explicit InterruptAt(long step) : step_(step) {}
  void on_event(const Simulation&, const PlanEvent&) override {}
  void on_step(const Simulation& sim) override {
    ++steps_seen;
    if (sim.state().step == step_) request_interrupt(SIGINT);
  }
  long steps_seen = 0;

 private:
  long step_;
};

TEST(Simulation, InterruptEndsTheRunAfterTheCurrentStep) {
  clear_interrupt();
  const Model m = compiled(empty_scene());  // reached at step 61 when left alone
  InterruptAt obs(7);
  auto sim = run(m, &obs);
  clear_interrupt();
  EXPECT_EQ(sim->state().outcome, Outcome::Interrupted);
  EXPECT_EQ(to_string(sim->state().outcome), "interrupted");
  EXPECT_EQ(sim->state().step, 7);
  EXPECT_EQ(obs.steps_seen, 8);  // step 0 and steps 1..7, each completed
  EXPECT_EQ(sim->state().trail_m.size(), 8u);
}

TEST(Simulation, InterruptBeforeTheFirstStepKeepsTheInitialPlan) {
  clear_interrupt();
  request_interrupt(SIGTERM);
  const Model m = compiled(empty_scene());
  auto sim = run(m);
  clear_interrupt();
  EXPECT_EQ(sim->state().outcome, Outcome::Interrupted);
  EXPECT_EQ(sim->state().step, 0);
  EXPECT_EQ(sim->events().size(), 1u);
}

TEST(Simulation, InterruptAfterTheEndChangesNothing) {
  clear_interrupt();
  const Model m = compiled(empty_scene());
  auto sim = run(m);
  sim->interrupt();
  EXPECT_EQ(sim->state().outcome, Outcome::Reached);
}

}  // namespace
}  // namespace dmiasim
