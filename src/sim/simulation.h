// The fixed-step simulation loop (after MuJoCo's mj_step(m, d)): a const Model, a mutable
// SimState, and Simulation::step() that advances one dt_s. It runs paper Step 0 (the initial
// plan and the danger check) and the on-line experiments: obstacles move, the lattice is
// re-rasterised, danger signals (Definitions 2-3) trigger a replan, the robot follows the
// memory cell P^M from cell centre to cell centre.
//
// Choices the paper leaves open:
// - The danger check covers the memory cell from the cell after the robot's current one to the
//   goal: the robot's own cell may be overlapped (PlanRequest allows an occupied start), and
//   replanning would not move the robot out of it.
// - With robot.sensor_range_m > 0 the robot perceives a moving obstacle's cell only when the
//   cell centre is within range of the robot's centre; the static map is always known. The
//   perceived lattice drives the danger check, the planner and the "next cell occupied" stop;
//   the executed cost is scored on the true lattice.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/cell.h"
#include "cost/cost.h"
#include "lattice/lattice.h"
#include "model/model.h"
#include "physics/world.h"
#include "planner/planner.h"
#include "sim/snapshot.h"

namespace dmiasim {

/// Interrupted: SIGINT/SIGTERM (core/interrupt.h) arrived; the run stopped after a whole step.
/// PlannerError: the planner threw PlannerError (planner/factory.h), e.g. a Python planner raised;
/// the run ended there and SimState::error holds the text.
enum class Outcome { Running, Reached, Timeout, NoPath, Interrupted, PlannerError };
std::string_view to_string(Outcome o);

enum class Trigger { Initial, Danger, Blocked };
std::string_view to_string(Trigger t);

/// One planning event (one line of events.jsonl).
struct PlanEvent {
  int index = 0;  ///< 0-based, in order
  long step = 0;
  double time_s = 0.0;
  Trigger trigger = Trigger::Initial;
  DangerInfo danger;  ///< empty for initial and blocked events (radius still set)
  std::string planner;
  Cell start;
  Path old_path;      ///< the remaining memory cell before the event
  PlanResult result;  ///< wall_ms filled in
};

/// The robot starting to overlap an obstacle (-1: the static map).
struct Collision {
  long step = 0;
  int obstacle = -1;
  std::string id;  ///< the obstacle's id, "map" for -1
};

/// Everything a step changes.
struct SimState {
  long step = 0;
  double time_s = 0.0;
  Outcome outcome = Outcome::Running;

  Lattice lattice;    ///< true occupancy: static map + moving bodies
  Lattice perceived;  ///< what the robot knows (== lattice when sensor_range_m is 0)
  std::vector<std::vector<int>> body_cells;  ///< per obstacle: the lattice cells it overlaps now

  Path memory;            ///< P^M, the memory cell (empty while no path is known)
  std::size_t path_index = 0;  ///< memory[path_index] is the robot's current cell
  bool returning = false;      ///< moving back to memory[path_index]'s centre after a replan
  Vec2 robot_m = Vec2::Zero();
  Cell robot_cell;
  bool last_plan_ok = false;

  std::vector<Cell> entered;  ///< executed cells (start first, consecutive duplicates removed)
  int last_dir = kNoDir;
  CostBreakdown executed;     ///< F of `entered`, accumulated per entry

  std::set<int> overlapping;  ///< obstacles overlapping the robot after the last step
  std::vector<Collision> collisions;
  long danger_signals = 0;
  long replans = 0;  ///< planning events after the initial one
  std::vector<double> plan_wall_ms;
  std::vector<Vec2> trail_m;
  std::string error;  ///< outcome planner_error: what the planner threw
};

/// Sees every planning event and every step as they happen (the output writers).
class SimObserver {
 public:
  virtual ~SimObserver() = default;
  /// After the plan of `event` was adopted (state.memory is the new path).
  virtual void on_event(const class Simulation& sim, const PlanEvent& event) = 0;
  /// After step state.step completed (also once for step 0, after the initial plan).
  virtual void on_step(const class Simulation& sim) = 0;
};

class Simulation {
 public:
  /// `model` must outlive the simulation. `planner` must not be null.
  Simulation(const Model& model, std::unique_ptr<Planner> planner);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void set_observer(SimObserver* observer) { observer_ = observer; }

  /// Step 0: the initial plan (trigger "initial"). Called once, before step().
  void start();
  /// Advances one step k = state.step + 1. Returns false once the run is over (outcome set).
  bool step();
  /// start() then step() until the run ends or max_steps. Between steps it polls
  /// interrupt_requested() and, once a signal arrived, ends with Outcome::Interrupted.
  /// A PlannerError thrown by the planner ends the run with Outcome::PlannerError (see fail()).
  void run();
  /// Ends a running simulation with Outcome::Interrupted (no-op once it is over).
  void interrupt();
  /// Ends a running simulation with Outcome::PlannerError and `message` in state().error (no-op
  /// once it is over). The step during which the planner failed is counted; its event is not.
  void fail(std::string message);

  const Model& model() const { return model_; }
  const SimState& state() const { return state_; }
  const Planner& planner() const { return *planner_; }
  const std::vector<PlanEvent>& events() const { return events_; }
  const PhysicsWorld& world() const { return *world_; }
  bool done() const { return state_.outcome != Outcome::Running; }

  /// A picture of the current moment for the renderer; `event` marks a planning event.
  Snapshot snapshot(const PlanEvent* event = nullptr) const;

 private:
  /// The lattice the robot knows: the perceived one with a sensor range, else the true one.
  const Lattice& known() const;
  void rasterise(bool all);
  void refresh_perceived();
  bool perceivable(int cell_index) const;
  void plan(Trigger trigger, DangerInfo danger);
  DangerInfo detect_danger() const;
  Vec2 advance_robot(std::vector<Cell>& newly_entered);
  void score_entries(const std::vector<Cell>& newly_entered);
  void check_collisions();
  Termination termination() const;

  const Model& model_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<PhysicsWorld> world_;
  SimState state_;
  std::vector<PlanEvent> events_;
  SimObserver* observer_ = nullptr;
  std::vector<int> scratch_cells_;
};

/// The planner the scenario asks for (planner.algorithm); null for an unknown name.
std::unique_ptr<Planner> make_scenario_planner(const Model& model);

}  // namespace dmiasim
