#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <initializer_list>
#include <memory>
#include <string>

#include "core/interrupt.h"
#include "cost/cost.h"
#include "model/model.h"
#include "planner/factory.h"
#include "scenario/obstacle_kind.h"
#include "sim/scenes.h"

namespace dmiasim {
namespace {

Model compiled(ScenarioSpec spec) { return compile(std::move(spec)); }

std::unique_ptr<Simulation> run(const Model& m, std::initializer_list<SimObserver*> observers = {}) {
  auto sim = std::make_unique<Simulation>(m, make_scenario_planner(m));
  for (SimObserver* o : observers) sim->add_observer(o);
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
    if (have_prev_) {
      for (Cell c : s.entered_this_step) {
        if (c != prev_cell_ && prev_occ_[static_cast<std::size_t>(s.lattice.index(c))] != 0) ++violations;
      }
    }
    prev_occ_ = s.lattice.occupancy();
    prev_cell_ = s.robot_cell;
    have_prev_ = true;
  }
  int violations = 0;

 private:
  bool have_prev_ = false;
  Cell prev_cell_;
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
  EXPECT_EQ(s.cells_entered, 62);
  EXPECT_EQ(s.last_entered, (Cell{62, 1}));
  EXPECT_EQ(s.robot_cell, (Cell{62, 1}));
  // On an unchanging lattice the executed F is the planned F.
  const CostBreakdown planned = sim->events()[0].result.cost;
  EXPECT_DOUBLE_EQ(s.executed.total, planned.total);
  EXPECT_DOUBLE_EQ(s.executed.distance, planned.distance);
  EXPECT_EQ(s.executed.turns, planned.turns);
  EXPECT_EQ(s.executed.clearance, planned.clearance);
  Path row;
  for (int x = 1; x <= 62; ++x) row.push_back(Cell{x, 1});
  const CostBreakdown again = evaluate(m.spec.cost, s.lattice, row);
  EXPECT_DOUBLE_EQ(s.executed.total, again.total);
  EXPECT_EQ(s.wait_steps, 0);
  EXPECT_EQ(s.trail_m.size(), 62u);
  // The last frame's executed F is summary.json's.
  EXPECT_DOUBLE_EQ(sim->snapshot().executed.total, s.executed.total);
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
  EXPECT_EQ(s.cells_entered, 10);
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
  auto sim = run(m, {&entries});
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
    EXPECT_EQ(ev.danger.radius, scenario_danger_radius(m.spec.planner));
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

// A door (a static obstacle a schedule removes at `open_step`) in a wall across the lattice.
void add_door(ScenarioSpec& spec, int wall_x, int gap_y, long open_step) {
  for (int y = 0; y < spec.height; ++y) {
    if (y != gap_y) block(spec, Cell{wall_x, y});
  }
  ObstacleSpec door;
  door.id = "door";
  door.motion = MotionKind::Static;
  door.shape.kind = ShapeKind::Box;
  door.shape.half_width_m = 0.5;
  door.shape.half_height_m = 0.5;
  door.pose.position_m = Vec2(wall_x + 0.5, gap_y + 0.5);
  ScheduleSpec open;
  open.step = open_step;
  open.action = ScheduleAction::Disappear;
  door.schedule.push_back(open);
  spec.obstacles.push_back(door);
}

TEST(Simulation, GoalWalledInByTheStaticMapEndsAtStepZeroWithTheReason) {
  MoversSceneDef d;
  d.movers = 2;
  d.width = 16;
  d.height = 8;
  d.max_steps = 10'000'000;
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
  EXPECT_EQ(s.step, 0);
  EXPECT_EQ(s.events, 0);  // the planner is not asked
  EXPECT_TRUE(sim->events().empty());
  EXPECT_EQ(s.replans, 0);
  EXPECT_NE(s.outcome_reason.find("the goal (10, 4) can never be reached from the start (1, 1)"), std::string::npos)
      << s.outcome_reason;
  // The goal's region is the goal cell alone; the start's is the rest of the free lattice.
  EXPECT_NE(s.outcome_reason.find("the goal's 1"), std::string::npos) << s.outcome_reason;
  EXPECT_NE(s.outcome_reason.find("the start's region has " + std::to_string(16 * 8 - 9) + " cells"), std::string::npos)
      << s.outcome_reason;
}

// The step-0 test moves like the planners: a goal sealed only at its diagonals (its four
// orthogonal neighbours blocked, the diagonal cells free) cannot be entered without cutting a
// corner, so it is unreachable for good on 8 neighbours; on the same map with one orthogonal
// neighbour open it is planned.
TEST(Simulation, AGoalSealedAtItsCornersIsUnreachableForGoodWithoutCornerCutting) {
  MoversSceneDef d;
  d.movers = 2;
  d.width = 16;
  d.height = 8;
  d.max_steps = 10'000'000;
  for (const bool sealed : {true, false}) {
    ScenarioSpec spec = movers_scene(d);
    spec.robot.goal = Cell{10, 4};
    for (const Cell c : {Cell{9, 4}, Cell{11, 4}, Cell{10, 3}, Cell{10, 5}}) {
      if (sealed || c != Cell{9, 4}) block(spec, c);
    }
    const Model m = compiled(spec);
    auto sim = run(m);
    const SimState& s = sim->state();
    if (sealed) {
      EXPECT_EQ(s.outcome, Outcome::NoPath);
      EXPECT_EQ(s.step, 0);
      EXPECT_TRUE(sim->events().empty());  // the planner is not asked
      EXPECT_NE(s.outcome_reason.find("the goal's 1"), std::string::npos) << s.outcome_reason;
    } else {
      EXPECT_FALSE(sim->events().empty()) << s.outcome_reason;
    }
  }
}

// A kind registered at run time whose body model is `body`; its law (when kinematic) holds the
// body where it stands. Only the body model tells the two kinds below apart.
MotionKind registered_kind(const std::string& name, BodyModel body) {
  ObstacleKind k;
  k.name = name;
  k.body = body;
  k.keys = {"shape", "pose"};
  if (body == BodyModel::Kinematic) {
    k.law = [](const ObstacleSpec&, const KinematicAnchor& a, long, double) {
      return KinematicPose{a.position_m, a.angle_rad};
    };
  }
  return register_obstacle_kind(std::move(k));
}

// A wall across the lattice whose one gap an obstacle of `kind` plugs. A schedule entry that
// changes nothing (appear while present) keeps it out of the static map (it is not fixed).
ScenarioSpec plugged_gap(MotionKind kind) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 20;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  for (int y = 0; y < spec.height; ++y) {
    if (y != 4) block(spec, Cell{8, y});
  }
  ObstacleSpec plug;
  plug.id = "plug";
  plug.motion = kind;
  plug.shape.kind = ShapeKind::Box;
  plug.shape.half_width_m = 0.4;
  plug.shape.half_height_m = 0.4;
  plug.pose.position_m = Vec2(8.5, 4.5);
  ScheduleSpec noop;
  noop.step = 5;
  noop.action = ScheduleAction::Appear;
  plug.schedule.push_back(noop);
  spec.obstacles.push_back(plug);
  return spec;
}

TEST(Simulation, ARegisteredKindWithAStaticBodyBlocksForGoodLikeTheBuiltInStaticKind) {
  static const MotionKind plinth = registered_kind("test-plinth", BodyModel::Static);
  static const MotionKind hover = registered_kind("test-hover", BodyModel::Kinematic);
  for (const MotionKind kind : {MotionKind::Static, plinth}) {
    const Model m = compiled(plugged_gap(kind));
    ASSERT_FALSE(m.obstacles.front().fixed);
    auto sim = run(m);
    const SimState& s = sim->state();
    EXPECT_EQ(s.outcome, Outcome::NoPath) << kind.index;
    EXPECT_EQ(s.step, 0) << kind.index;
    EXPECT_EQ(s.events, 0) << kind.index;  // said at step 0, the planner not asked
    EXPECT_NE(s.outcome_reason.find("the goal (12, 1) can never be reached from the start (1, 1)"), std::string::npos)
        << kind.index << ": " << s.outcome_reason;
  }
  // A body that can move (here a kinematic one that happens to stand still) may leave the gap:
  // the planner is asked, finds no path now, and the robot waits for one.
  const Model m = compiled(plugged_gap(hover));
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_TRUE(s.outcome_reason.empty()) << s.outcome_reason;
  EXPECT_GE(s.events, 1);
  EXPECT_EQ(s.step, 20);
  EXPECT_EQ(s.last_status, PlanStatus::NoPath);
}

TEST(Simulation, DiagonalGapIsNoPassageWithoutCornerCutting) {
  // A goal pocket whose only opening is a diagonal between two wall cells: closed for the
  // planners (no corner cutting), so closed for the early check too.
  MoversSceneDef d;
  d.movers = 0;
  d.width = 8;
  d.height = 8;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.start = Cell{0, 0};
  spec.robot.goal = Cell{7, 7};
  block(spec, Cell{6, 7});
  block(spec, Cell{7, 6});
  const Model m = compiled(spec);
  auto sim = run(m);
  EXPECT_EQ(sim->state().outcome, Outcome::NoPath);
  EXPECT_EQ(sim->state().step, 0);
}

TEST(Simulation, AStaticObstacleThatStaysForeverClosesTheGoalToo) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  add_door(spec, 8, 1, 5);
  spec.obstacles.back().schedule.clear();
  ScheduleSpec appear;  // a schedule that neither removes nor moves it
  appear.step = 3;
  appear.action = ScheduleAction::Appear;
  spec.obstacles.back().schedule.push_back(appear);
  const Model m = compiled(spec);
  ASSERT_FALSE(m.obstacles.back().fixed);
  auto sim = run(m);
  EXPECT_EQ(sim->state().outcome, Outcome::NoPath);
  EXPECT_EQ(sim->state().step, 0);
}

TEST(Simulation, GoalThatOpensLaterIsReachedAndTheWaitIsOneEvent) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 100;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  add_door(spec, 8, 1, 10);
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  ASSERT_EQ(sim->events().size(), 2u);
  EXPECT_EQ(sim->events()[0].result.status, PlanStatus::NoPath);
  // Steps 1-9: nothing changed, the proven answer stands; step 10 the door goes.
  EXPECT_EQ(sim->events()[1].trigger, Trigger::Blocked);
  EXPECT_EQ(sim->events()[1].step, 10);
  EXPECT_EQ(s.replans, 1);
  EXPECT_EQ(s.wait_steps, 10);  // steps 1-10: no path to drive
  EXPECT_EQ(s.wait_steps_no_path, 10);
  EXPECT_EQ(s.wait_steps_occupied, 0);
  EXPECT_EQ(s.step, 10 + 11);  // then 11 cells at one per step
}

TEST(Simulation, MovingObstaclesNeverMakeAGoalUnreachableForGood) {
  // A box parks in the only gap for good (waypoints, once): the early check must not call it
  // unreachable (a mover may leave), and the robot waits with one event per lattice change.
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 200;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  for (int y = 0; y < spec.height; ++y) {
    if (y != 1) block(spec, Cell{8, y});
  }
  ObstacleSpec plug = crossing_mover(8.5, 2.0, "plug");
  plug.waypoints.points_m = {Vec2(8.5, 1.5)};  // parked in the gap from the start
  plug.waypoints.mode = WaypointMode::Once;
  plug.pose.position_m = plug.waypoints.points_m.front();
  spec.obstacles.push_back(plug);
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::NoPath);
  EXPECT_EQ(s.step, 200);
  EXPECT_TRUE(s.outcome_reason.empty());
  // Far fewer events than steps: once the plug sits still, nothing changes.
  EXPECT_LE(s.events, 40);
  EXPECT_GE(s.wait_steps_no_path, 150);
}

// Answers Infeasible (a randomised planner that found no collision-free path) for its first
// `infeasible_calls` calls, then as A*.
class InfeasibleFirst final : public Planner {
 public:
  InfeasibleFirst(const Model& m, int infeasible_calls)
      : inner_(make_planner("astar", m.spec.planner, m.spec.seed)), left_(infeasible_calls) {}
  std::string_view name() const override { return "infeasible-first"; }
  PlanResult solve(const PlanRequest& r) override {
    if (left_ > 0) {
      --left_;
      PlanResult res;
      res.status = PlanStatus::Infeasible;
      return res;
    }
    return inner_->solve(r);
  }

 private:
  std::unique_ptr<Planner> inner_;
  int left_;
};

TEST(Simulation, InfeasibleAnswersAreAskedAgainEveryStep) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 12;
  d.height = 4;
  const Model m = compiled(movers_scene(d));
  Simulation sim(m, std::make_unique<InfeasibleFirst>(m, 7));
  sim.run();
  const SimState& s = sim.state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_EQ(s.events, 8);  // the initial plan and 6 blocked ones infeasible, the 8th a path
  EXPECT_EQ(s.replans, 7);
  EXPECT_EQ(s.wait_steps, 7);
  EXPECT_EQ(s.wait_steps_infeasible, 7);
  EXPECT_EQ(s.wait_steps_no_path, 0);
  EXPECT_EQ(s.step, 7 + 9);
}

// Always returns the straight row from the start to the goal, claiming it exact, whatever lies on
// it: so the robot meets an occupied next cell and must hold.
class StraightRow final : public Planner {
 public:
  std::string_view name() const override { return "straight-row"; }
  PlanResult solve(const PlanRequest& r) override {
    PlanResult res;
    res.status = PlanStatus::Exact;
    for (int x = r.start.x; x <= r.goal.x; ++x) res.path.push_back(Cell{x, r.start.y});
    return res;
  }
};

TEST(Simulation, AnOccupiedNextCellIsAWaitStep) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 300;
  ScenarioSpec spec = movers_scene(d);
  // A box on the row that slowly leaves it: in cell (6, 1) for the first 20 steps or so.
  ObstacleSpec leaving = crossing_mover(6.5, 0.5, "leaving");
  leaving.waypoints.points_m = {Vec2(6.5, 1.5), Vec2(6.5, 6.5)};
  leaving.waypoints.mode = WaypointMode::Once;
  leaving.pose.position_m = leaving.waypoints.points_m.front();
  spec.obstacles.push_back(leaving);
  const Model m = compiled(spec);
  Simulation sim(m, std::make_unique<StraightRow>());
  sim.run();
  const SimState& s = sim.state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_GE(s.wait_steps_occupied, 10);
  EXPECT_EQ(s.wait_steps, s.wait_steps_occupied);
  EXPECT_GE(s.danger_signals, 1);
  // Without waiting the robot would arrive after 13 steps.
  EXPECT_EQ(s.step, 13 + s.wait_steps);
}

TEST(Simulation, CollisionsAreCountedOncePerContactAndByWhoMoved) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 120;
  ScenarioSpec spec = movers_scene(d);
  // The goal behind a door that opens after the run: the robot waits at its start while a box
  // sweeps over it, so every contact is the box's doing.
  spec.robot.goal = Cell{12, 1};
  add_door(spec, 8, 1, 1000);
  spec.obstacles.push_back(crossing_mover(1.5, 2.0, "sweeper"));
  const Model m = compiled(spec);
  auto sim = run(m);
  const SimState& s = sim->state();
  EXPECT_EQ(s.step, 120);
  // 120 steps at 2 m/s over a 6 m leg: about 4 passes over the robot.
  EXPECT_GE(s.collisions.size(), 2u);
  EXPECT_LE(s.collisions.size(), 6u);
  EXPECT_EQ(s.collisions_total, static_cast<long>(s.collisions.size()));
  EXPECT_EQ(s.collisions_obstacle, s.collisions_total);
  EXPECT_EQ(s.collisions_robot, 0);
  for (std::size_t i = 0; i < s.collisions.size(); ++i) {
    EXPECT_EQ(s.collisions[i].id, "sweeper");
    EXPECT_EQ(s.collisions[i].kind, CollisionKind::Obstacle);
    if (i > 0) {
      EXPECT_GT(s.collisions[i].step, s.collisions[i - 1].step + 1);
    }
  }
}

// The planners see the robot's configuration space: a robot wider than its cell no longer drives
// the straight row right past the post (which used to be the robot's collision), it keeps its
// radius from the post's cells and reaches the goal without touching it.
TEST(Simulation, ARobotWiderThanItsCellKeepsItsRadiusFromAPostBesideItsRow) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.radius_m = 0.8;  // wider than its cell: it brushes what stands in the next row
  ObstacleSpec post;
  post.id = "post";
  post.motion = MotionKind::Static;
  post.shape.kind = ShapeKind::Box;
  post.shape.half_width_m = 0.4;
  post.shape.half_height_m = 0.4;
  post.pose.position_m = Vec2(8.5, 2.5);
  spec.obstacles.push_back(post);
  spec.cost.weights.clearance = 0.0;  // the straight row is the optimum: right past the post
  const Model with_post = compiled(spec);
  auto sim = run(with_post);
  const SimState& s = sim->state();
  EXPECT_EQ(s.outcome, Outcome::Reached);
  EXPECT_EQ(s.collisions_total, 0);
  // Its trail keeps 0.8 m from the post's cell (8, 2), the square [8, 9] x [2, 3].
  for (const Vec2& p : s.trail_m) {
    const double dx = std::max({8.0 - p.x(), 0.0, p.x() - 9.0}), dy = std::max({2.0 - p.y(), 0.0, p.y() - 3.0});
    EXPECT_GE(std::hypot(dx, dy), 0.8 - 1e-9) << p.x() << ", " << p.y();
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
    auto sim = run(m, {&entries});
    EXPECT_NE(sim->state().outcome, Outcome::Running);
    EXPECT_LE(sim->state().step, 300);
    EXPECT_EQ(entries.violations, 0) << "seed " << seed;
    if (sim->state().outcome == Outcome::Reached) ++reached;
  }
  // A single 8-cell crawler in an open 20 x 12 room almost never blocks the robot for good.
  EXPECT_GE(reached, seeds * 9 / 10);
}

// Watches for reversals after replans: at an event between two centres with the cell ahead free
// (in the lattice the robot knows), the robot's next move must not point back (> 90 degrees)
// from the direction it was driving.
class ReversalChecker final : public SimObserver {
 public:
  void on_event(const Simulation& sim, const PlanEvent& ev) override {
    const SimState& s = sim.state();
    watching_ = false;  // a later event answers for the moves after it
    if (ev.trigger == Trigger::Initial) return;
    const Vec2 from = s.lattice.centre(s.robot_cell);
    const Vec2 u = s.robot_m - from;
    if (u.norm() < 1e-9) return;
    ++mid_cell_events;
    const Cell ahead{s.robot_cell.x + (u.x() > 1e-9 ? 1 : (u.x() < -1e-9 ? -1 : 0)),
                     s.robot_cell.y + (u.y() > 1e-9 ? 1 : (u.y() < -1e-9 ? -1 : 0))};
    if (s.lattice.occupied(ahead)) return;
    EXPECT_EQ(ev.start, ahead) << "event " << ev.index << " at step " << ev.step;
    watching_ = true;
    at_ = s.robot_m;
    dir_ = u;
  }
  void on_step(const Simulation& sim) override {
    const Vec2 p = sim.state().robot_m;
    if (!watching_ || (p - at_).norm() < 1e-12) return;
    if ((p - at_).dot(dir_) < 0) ++reversals;
    watching_ = false;
  }
  int mid_cell_events = 0;
  int reversals = 0;

 private:
  bool watching_ = false;
  Vec2 at_ = Vec2::Zero(), dir_ = Vec2::Zero();
};

TEST(Simulation, ReplansBetweenCentresGoOnIntoTheCellAhead) {
  int mid_cell_events = 0;
  for (int seed = 1; seed <= 30; ++seed) {
    MoversSceneDef d;
    d.movers = 0;
    d.width = 20;
    d.height = 12;
    d.max_steps = 600;
    d.seed = static_cast<std::uint64_t>(seed);
    d.robot_speed_mps = 3.0;  // 0.3 cells per step: most replans happen between centres
    ScenarioSpec spec = movers_scene(d);
    spec.robot.start = Cell{0, 0};
    spec.robot.goal = Cell{19, 11};
    ObstacleSpec o;
    o.id = "crawler";
    o.motion = MotionKind::Crawler;
    o.crawler.cells = {{9, 6}, {9, 5}, {10, 5}, {11, 5}, {12, 5}, {12, 6}, {12, 7}, {11, 7}};
    o.crawler.move_probability = 0.5;
    spec.obstacles.push_back(o);
    spec.obstacles.push_back(crossing_mover(5.5, 1.5, "crossing"));
    spec.obstacles.back().waypoints.points_m = {Vec2(1.0, 5.5), Vec2(18.0, 5.5)};
    const Model m = compiled(spec);
    ReversalChecker checker;
    EntryChecker entries;
    auto sim = run(m, {&checker, &entries});
    EXPECT_EQ(checker.reversals, 0) << "seed " << seed;
    EXPECT_EQ(entries.violations, 0) << "seed " << seed;
    mid_cell_events += checker.mid_cell_events;
  }
  EXPECT_GE(mid_cell_events, 20);  // the property was exercised
}

TEST(Simulation, LongRunsKeepABoundedTrailAndNoEventHistoryWhenAsked) {
  MoversSceneDef d;
  d.movers = 0;
  d.width = 16;
  d.height = 8;
  d.max_steps = 50'000;
  ScenarioSpec spec = movers_scene(d);
  spec.robot.goal = Cell{12, 1};
  add_door(spec, 8, 1, 100'000);                      // closed for the whole run
  spec.obstacles.push_back(crossing_mover(4.5, 2.0));  // keeps changing the lattice
  const Model m = compiled(spec);
  Simulation sim(m, make_scenario_planner(m));
  sim.keep_events(false);
  sim.run();
  const SimState& s = sim.state();
  EXPECT_EQ(s.step, 50'000);
  EXPECT_TRUE(sim.events().empty());
  ASSERT_NE(sim.last_event(), nullptr);
  EXPECT_EQ(sim.last_event()->index, s.events - 1);
  EXPECT_LE(s.trail_m.size(), kTrailMaxPoints);
  EXPECT_GE(s.trail_m.size(), kTrailMaxPoints / 2);
  EXPECT_EQ(s.trail_m.front(), s.lattice.centre(spec.robot.start));
  EXPECT_EQ(s.wait_steps, 50'000);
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
  // The driven path's F so far (the frame's "executed F so far"), not the plan's.
  EXPECT_GT(snap.executed.total, 0.0);
  EXPECT_DOUBLE_EQ(snap.executed.total, sim.state().executed.total);
  EXPECT_NE(snap.executed.total, snap.cost.total);
  ASSERT_FALSE(snap.path.empty());
  EXPECT_EQ(snap.path.front(), sim.state().robot_cell);
  EXPECT_EQ(snap.path.back(), spec.robot.goal);
  EXPECT_EQ(snap.planner, "astar");
}

// Writes what it sees into a log shared with other observers: "<name> event <index> step <step>"
// and "<name> step <step>", so the order across observers is on record too.
class LoggingObserver final : public SimObserver {
 public:
  LoggingObserver(std::string name, std::vector<std::string>& log) : name_(std::move(name)), log_(log) {}
  void on_event(const Simulation&, const PlanEvent& e) override {
    log_.push_back(name_ + " event " + std::to_string(e.index) + " step " + std::to_string(e.step));
  }
  void on_step(const Simulation& sim) override { log_.push_back(name_ + " step " + std::to_string(sim.state().step)); }

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

TEST(Simulation, EveryObserverSeesEveryEventAndStepInTheOrderTheyWereAdded) {
  ScenarioSpec spec = empty_scene();
  spec.obstacles.push_back(crossing_mover(20.5, 3.0, "c1"));  // replans, so there are several events
  const Model m = compiled(spec);
  std::vector<std::string> log;
  LoggingObserver first("first", log), second("second", log);
  Simulation sim(m, make_scenario_planner(m));
  sim.add_observer(&first);
  sim.add_observer(&second);
  sim.add_observer(&first);  // already there: still called once per callback
  sim.add_observer(nullptr);
  sim.run();
  const SimState& s = sim.state();
  ASSERT_EQ(s.outcome, Outcome::Reached);
  ASSERT_GE(sim.events().size(), 2u);
  // What one observer alone sees: step 0 .. the last step, each event before the step it happened in.
  std::vector<std::string> expected;
  std::size_t next_event = 0;
  for (long step = 0; step <= s.step; ++step) {
    for (; next_event < sim.events().size() && sim.events()[next_event].step == step; ++next_event) {
      const PlanEvent& e = sim.events()[next_event];
      expected.push_back("event " + std::to_string(e.index) + " step " + std::to_string(e.step));
    }
    expected.push_back("step " + std::to_string(step));
  }
  EXPECT_EQ(next_event, sim.events().size());
  // Both saw all of it, each callback first by `first`, then by `second`.
  ASSERT_EQ(log.size(), 2 * expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(log[2 * i], "first " + expected[i]) << i;
    EXPECT_EQ(log[2 * i + 1], "second " + expected[i]) << i;
  }
}

TEST(Simulation, ARemovedObserverSeesNothingMoreAndTheOthersKeepTheirOrder) {
  const Model m = compiled(empty_scene());
  std::vector<std::string> log;
  LoggingObserver a("a", log), b("b", log), c("c", log);
  Simulation sim(m, make_scenario_planner(m));
  sim.add_observer(&a);
  sim.add_observer(&b);
  sim.add_observer(&c);
  sim.start();  // the initial plan and step 0
  sim.remove_observer(&b);
  sim.step();
  const std::vector<std::string> want = {"a event 0 step 0", "b event 0 step 0", "c event 0 step 0", "a step 0",
                                         "b step 0",         "c step 0",         "a step 1",         "c step 1"};
  EXPECT_EQ(log, want);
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
  auto sim = run(m, {&obs});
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
