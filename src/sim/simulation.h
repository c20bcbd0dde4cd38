// The fixed-step simulation loop (after MuJoCo's mj_step(m, d)): a const Model, a mutable
// SimState, and Simulation::step() that advances one dt_s. It runs paper Step 0 (the initial
// plan and the danger check) and the on-line experiments: obstacles move, the lattice is
// re-rasterised, danger signals (Definitions 2-3) trigger a replan, the robot follows the
// memory cell P^M from cell centre to cell centre.
//
// Choices the paper leaves open:
// - The danger check covers the memory cell from the first cell the robot has not reached yet
//   to the goal: the robot's own cell may be overlapped (PlanRequest allows an occupied start),
//   and replanning would not move the robot out of it.
// - Where a replan starts (no reversing): at a cell centre, the robot's cell. Between two centres,
//   the cell the robot is driving into when that cell is free (the robot goes on to its centre and
//   follows the new path from there, so it never turns back mid-cell); only when that cell is
//   occupied (the robot cannot go on) does the replan start from the cell it came from, and the
//   robot backs up to that centre.
// - A wait step is a step in which the robot does not move at all: its next cell is occupied
//   (reason `occupied`), or it has no path to drive: the last plan proved there is none
//   (`no_path`) or a planner found none in its budget (`infeasible`: Infeasible or Timeout).
// - Collisions are split by who moved into whom: `robot` (the robot drove into the obstacle: had
//   it stood still this step there would be no contact; the static map is always this kind) and
//   `obstacle` (the obstacle ran into the robot: the contact would have happened with the robot
//   standing still, e.g. while it waits). A contact present at step 0 is `obstacle`.
// - Unreachable goals: before the initial plan the start and goal are checked for a connection
//   through cells that can never be blocked for good (everything but the static map, fixed
//   obstacles and obstacles present at step 0 whose kind's body model cannot move, body_can_move()
//   in scenario/obstacle_kind.h, and that no schedule removes or moves). When
//   there is none the run ends at step 0 with outcome no_path and SimState::outcome_reason says
//   why; the planner is not asked. While the robot is blocked, a proven NoPath answer is not asked
//   again until the known lattice (or the robot's start) changes: the waiting steps make no event.
//   Infeasible and Timeout answers (randomised planners, budgets) are asked again every step.
// - A body whose state becomes non-finite (e.g. two dynamic bodies with friction 1e20 colliding)
//   ends the run with outcome `error` and the reason in outcome_reason; it is never rasterised.
// - With robot.sensor_range_m > 0 the robot perceives a moving obstacle's cell only when the
//   cell centre is within range of the robot's centre; the static map is always known. The
//   perceived lattice drives the danger check, the planner and the "next cell occupied" stop;
//   the executed cost is scored on the true lattice.
//
// Deferred rasterisation. A body that moved is rasterised in its step only when the box of cells
// it may cover now, or the box of the cells it was last rasterised on, reaches a cell the loop can
// read before its next plan: the remaining memory cell with the robot's, heading and last two
// executed cells, widened by the footprint's reach and one more cell (the clearance term reads a
// cell's 8 neighbours). The others are marked dirty and rasterised, in obstacle order, before
// anything reads the whole lattice: a plan, drive(), state(), snapshot(), danger_now() and
// request_now() finish them first, so no caller can see a cell out of date. While the robot is
// blocked (it plans or compares the whole lattice every step) and with a sensor range (the
// perceived lattice is rebuilt from every body's cells) every moved body is rasterised at once.
// The lattice's flip history then lists a deferred body's net change at the flush, not each
// step's, in obstacle order: the same occupancy, fewer and differently ordered flips.
//
// Memory: a SimState holds counters, the current memory cell, one lattice (two with a sensor
// range; the step-0 reachability test adds one byte a cell while it runs) and a trail of at
// most kTrailMaxPoints positions; events are handed to the observer and forgotten unless
// keep_events(true) (the default, for tests and small embeddings; run_and_write turns it off).
// Per event the planner wall time is kept (8 bytes), for the summary's median and p95.
#pragma once

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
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
/// Error: the physics produced a non-finite body state; SimState::outcome_reason names it.
/// PlannerError: the planner threw PlannerError (planner/factory.h), e.g. a Python planner raised;
/// the run ended there and SimState::error holds the text.
/// Infeasible: max_steps ran out while the robot held on the planner's infeasible answers (a
/// path existed, the last plan found none that it could drive), told apart from Timeout (it was
/// driving) and NoPath (no path existed).
enum class Outcome { Running, Reached, Timeout, NoPath, Interrupted, Error, PlannerError, Infeasible };
std::string_view to_string(Outcome o);

enum class Trigger { Initial, Danger, Blocked };
std::string_view to_string(Trigger t);

/// Why the robot did not move in a step (None: it moved, or the run is over).
enum class WaitReason { None, Occupied, NoPath, Infeasible };
/// "none", "occupied", "no_path", "infeasible": trajectory.csv's `wait` column.
std::string_view to_string(WaitReason w);

/// One planning event (one line of events.jsonl).
struct PlanEvent {
  int index = 0;  ///< 0-based, in order
  long step = 0;
  double time_s = 0.0;
  Trigger trigger = Trigger::Initial;
  DangerInfo danger;  ///< empty for initial and blocked events (radius still set)
  std::string planner;
  Cell start;
  Path old_path;      ///< the remaining memory cell before the event, from `start`
  /// old_path is the last event's infeasible best (held, never driven), not a driven path.
  bool memory_infeasible = false;
  PlanResult result;  ///< wall_ms filled in
};

/// Who moved into whom (see the header comment).
enum class CollisionKind { Robot, Obstacle };
/// "robot", "obstacle".
std::string_view to_string(CollisionKind k);

/// The robot starting to overlap an obstacle (-1: the static map).
struct Collision {
  long step = 0;
  int obstacle = -1;
  std::string id;  ///< the obstacle's id, "map" for -1
  CollisionKind kind = CollisionKind::Robot;
};

/// The robot's path so far for drawing, in bounded memory: a position per step until
/// kTrailMaxPoints, then every second point is dropped and the stride doubles (so a long run keeps
/// its whole shape at a coarser spacing).
inline constexpr std::size_t kTrailMaxPoints = 8192;
/// Collisions listed one by one (summary.json's collisions.list); all are counted.
inline constexpr std::size_t kMaxListedCollisions = 1000;

/// Everything a step changes but the lattices: what Simulation::progress() hands a caller that
/// reads no cell (the trajectory writer, once a step) without finishing the deferred
/// rasterisation.
struct SimProgress {
  long step = 0;
  double time_s = 0.0;
  Outcome outcome = Outcome::Running;
  /// Why the run ended early: no_path at step 0 (start and goal never connect), or error.
  std::string outcome_reason;

  Path memory;            ///< P^M, the memory cell (empty while no path is known)
  /// The last event's best answer when it was infeasible (from that event's start): never driven,
  /// it is the next event's memory cell (request.memory_infeasible) and is drawn apart. Cleared
  /// when a path is adopted.
  Path held;
  /// memory[path_index] is the first cell of the remaining memory cell: the robot's cell, or
  /// (approaching) the cell it drives to the centre of first.
  std::size_t path_index = 0;
  bool approaching = false;    ///< memory[path_index]'s centre is not reached yet
  Vec2 robot_m = Vec2::Zero();
  Cell robot_cell;             ///< the last cell centre the robot reached
  /// The cell the robot is driving into when it is between two centres (== robot_cell at a centre).
  Cell heading;
  bool last_plan_ok = false;
  PlanStatus last_status = PlanStatus::NoPath;  ///< of the last plan

  long cells_entered = 1;     ///< executed cells (the start, then each newly entered cell)
  std::vector<Cell> entered_this_step;  ///< cells whose centre was reached in the last step
  Cell last_entered, before_last_entered;  ///< the executed path's last two cells (scoring)
  int last_dir = kNoDir;
  CostBreakdown executed;     ///< F of the executed cells, accumulated per entry

  WaitReason waiting = WaitReason::None;  ///< of the last step
  long wait_steps = 0;         ///< steps in which the robot did not move (all reasons)
  long wait_streak = 0;        ///< consecutive wait steps up to the last one (0: it moved)
  long wait_steps_occupied = 0;
  long wait_steps_no_path = 0;
  long wait_steps_infeasible = 0;

  std::set<int> overlapping;  ///< obstacles overlapping the robot after the last step
  std::vector<Collision> collisions;  ///< the first kMaxListedCollisions
  long collisions_total = 0;
  long collisions_robot = 0;     ///< the robot drove into an obstacle or the map
  long collisions_obstacle = 0;  ///< an obstacle ran into the robot
  long danger_signals = 0;
  long replans = 0;  ///< planning events after the initial one
  long events = 0;   ///< planning events (the initial one included)
  std::vector<double> plan_wall_ms;
  /// Every fallback, infeasible event and affinity evaluation is counted (events.jsonl
  /// has them per event; these are the run's totals, kept because events are not).
  long fallbacks = 0;          ///< events whose path came from a clonal planner's exact fallback
  long infeasible_events = 0;  ///< events answered with PlanStatus::Infeasible
  long evaluations = 0;        ///< affinity evaluations over all events
  long local_searches = 0;     ///< PlanResult::local_searches over all events
  long walk_steps = 0;         ///< PlanResult::walk_steps over all events
  long reachability_checks = 0;  ///< PlanResult::reachability_checks over all events
  long exact_searches = 0;     ///< PlanResult::exact_searches over all events (fallbacks, seeds)
  std::vector<long> plan_evaluations;  ///< per event (8 bytes each, like plan_wall_ms)
  std::vector<Vec2> trail_m;  ///< bounded, see kTrailMaxPoints
  long trail_stride = 1;      ///< steps between the points of trail_m
  std::string error;  ///< outcome planner_error: what the planner threw
};

/// Everything a step changes (Simulation::state(): the lattices rasterised up to now).
struct SimState : SimProgress {
  Lattice lattice;    ///< true occupancy: static map + moving bodies
  Lattice perceived;  ///< what the robot knows (== lattice when sensor_range_m is 0)
  std::vector<std::vector<int>> body_cells;  ///< per obstacle: the lattice cells it overlaps now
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

  /// Adds an observer after those already added; each sees every event and step, in the order
  /// they were added. Null or one already added: ignored. The observer must outlive its use.
  void add_observer(SimObserver* observer);
  /// Removes an observer added before (the others keep their order); one not added: ignored.
  void remove_observer(SimObserver* observer);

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
  /// The whole state, its lattices and body cells rasterised up to this moment (the deferred
  /// bodies are rasterised first; see "Deferred rasterisation").
  const SimState& state() const {
    flush();
    return state_;
  }
  /// The state without its lattices, as it is (nothing is rasterised): for a caller that reads no
  /// cell every step.
  const SimProgress& progress() const { return state_; }
  const Planner& planner() const { return *planner_; }
  /// Keep every planning event in events() (default true). Off, only the last one is kept
  /// (last_event()); the observer sees them all as they happen.
  void keep_events(bool keep) { keep_events_ = keep; }
  /// The planning events so far when keep_events(true), else empty.
  const std::vector<PlanEvent>& events() const { return events_; }
  /// The latest planning event (null before the first).
  const PlanEvent* last_event() const { return last_event_ ? &*last_event_ : nullptr; }
  const PhysicsWorld& world() const { return *world_; }
  bool done() const { return state_.outcome != Outcome::Running; }

  /// The danger check the loop runs after a step (Definitions 2-3), at this moment: the occupied
  /// cells of the remaining memory cell from where a replan would start, with R set. For callers
  /// that show the danger points between steps (the Python binding's observation).
  DangerInfo danger_now() const;
  /// What the loop would hand its planner if it planned now, apart from the lattice and the cost
  /// model: the start (the cell ahead when the robot is between two centres), the remaining memory
  /// cell from there (or the last event's infeasible answer it holds on), the danger points with R
  /// (R = 0 for a planner that does not read it), the planner's termination and the step. The
  /// loop's own planning events are built from this, so a caller that asks for "the request now"
  /// (the Python binding) gets exactly what the planner would get.
  struct RequestParts {
    Cell start;
    Path memory;
    bool memory_infeasible = false;
    DangerInfo danger;
    Termination termination;
    long step = 0;
  };
  RequestParts request_now() const {
    flush();
    return request_parts(danger_now());
  }
  /// Drives the robot along `path` from now on, as if a planner had answered it, without a
  /// planning event: for callers that steer the robot one move at a time (the Python action
  /// mode). Precondition: the run is going, the robot stands at the centre of path.front() ==
  /// state().robot_cell.
  void drive(Path path);

  /// A picture of the current moment for the renderer; `event` marks a planning event.
  Snapshot snapshot(const PlanEvent* event = nullptr) const;

 private:
  /// The lattice the robot knows: the perceived one with a sensor range, else the true one.
  const Lattice& known() const;
  /// Rasterises the moving bodies: all of them (start()), or those that moved, at once or
  /// deferred (see "Deferred rasterisation").
  void rasterise(bool all);
  /// Brings body i's cells and the lattice to its pose now; clears its dirty flag.
  void rasterise_body(int i) const;
  /// Rasterises every deferred body, in obstacle order. Const: it completes the lattice that
  /// state() shows, which the step that moved the bodies left unfinished.
  void flush() const {
    if (dirty_count_ != 0) flush_dirty();
  }
  void flush_dirty() const;
  /// The cells the loop can read until its next plan, as per-row column ranges (watch_lo_, watch_hi_).
  void build_watch();
  /// True when `box` shares a row with the watched cells and overlaps its range there.
  bool watched(const CellBox& box) const;
  void refresh_perceived();
  bool perceivable(int cell_index) const;
  void plan(Trigger trigger, DangerInfo danger);
  /// The outcome of a run whose max_steps ran out: Timeout while driving, Infeasible while holding
  /// on an infeasible answer, NoPath while holding for lack of any path.
  Outcome timeout_outcome() const;
  /// Where a replan would start now (see the header comment) and the remaining memory cell
  /// from there.
  Cell replan_start() const;
  RequestParts request_parts(DangerInfo danger) const;
  Path remaining_from(Cell start) const;
  DangerInfo detect_danger(const Path& remaining) const;
  /// False when no cell the remaining memory cell can hold is occupied (then there is no danger
  /// point, and the remaining memory cell need not be built).
  bool memory_may_be_occupied() const;
  /// True when the last plan proved NoPath and neither the known lattice nor the start changed.
  bool blocked_unchanged(Cell start) const;
  /// False (outcome_reason set) when start and goal can never be connected.
  bool goal_reachable_for_good();
  Vec2 advance_robot(std::vector<Cell>& newly_entered);
  void score_entries(const std::vector<Cell>& newly_entered);
  void check_collisions(const Vec2& before_m, bool robot_moved);
  void add_trail_point(const Vec2& p_m);
  Termination termination() const;

  // Tests read the lattice as the loop keeps it, deferred bodies and all.
  friend struct SimulationInternals;

  const Model& model_;
  std::unique_ptr<Planner> planner_;
  bool reads_danger_radius_ = true;  ///< the planner's registry entry: pass R in its requests
  int danger_radius_ = 0;            ///< R in cells, from the scenario's planner sections (the registry)
  std::unique_ptr<PhysicsWorld> world_;
  // Mutable, like the buffers of the deferred rasterisation below: state() and the other const
  // readers finish rasterising the bodies a step deferred before handing the lattice out.
  mutable SimState state_;
  std::vector<PlanEvent> events_;
  std::optional<PlanEvent> last_event_;
  bool keep_events_ = true;
  // The known occupancy when the last plan proved NoPath, and its revision and start.
  std::vector<std::uint8_t> nopath_occupancy_;
  std::uint64_t nopath_revision_ = 0;
  Cell nopath_start_;
  std::vector<SimObserver*> observers_;
  mutable std::vector<int> scratch_cells_;
  /// A body's row spans, the first kInline of them in place: the loop compares every moving body's
  /// spans each step, and spans behind a pointer per body cost a cache miss each.
  struct SpanList {
    static constexpr std::size_t kInline = 6;
    std::size_t size = 0;
    std::array<CellSpan, kInline> head{};
    std::vector<CellSpan> rest;  ///< the spans after the first kInline
    bool equals(const std::vector<CellSpan>& spans) const {  // in the header: called per moved body per step
      if (spans.size() != size) return false;
      const std::size_t in_place = std::min(size, kInline);
      for (std::size_t k = 0; k < in_place; ++k) {
        if (!(head[k] == spans[k])) return false;
      }
      return std::equal(rest.begin(), rest.end(), spans.begin() + static_cast<std::ptrdiff_t>(in_place));
    }
    void assign(const std::vector<CellSpan>& spans);
  };
  /// Per obstacle: the row spans (PhysicsWorld::spans) whose cells are state_.body_cells.
  mutable std::vector<SpanList> body_spans_;
  mutable std::vector<CellSpan> scratch_spans_;
  /// Per obstacle: the box round state_.body_cells (empty when it has none).
  mutable std::vector<CellBox> kept_box_;
  /// Per obstacle: 1 when it moved since it was last rasterised (its cells are out of date).
  mutable std::vector<std::uint8_t> dirty_;
  mutable int dirty_count_ = 0;
  /// The watched cells (build_watch()): in row y, the columns watch_lo_[y] .. watch_hi_[y]
  /// (none when lo > hi), rows watch_y0_ .. watch_y1_. Rebuilt after each plan and drive().
  std::vector<int> watch_lo_, watch_hi_;
  int watch_y0_ = 0, watch_y1_ = -1;
  bool watch_valid_ = false;
  /// How far, in cells, a cell's occupancy and clearance reach: the footprint disc's extent + 1.
  int watch_margin_ = 1;
  /// Per obstacle: its state in the world (PhysicsWorld::body(), valid while world_ lives), read
  /// by the loop without a call per body per step.
  std::vector<const BodyState*> body_states_;
  /// Per obstacle: 1 when it is fixed (part of the static map, never rasterised by the loop);
  /// kept here, beside the loop, rather than read from the model's large ObstacleModel per step.
  std::vector<std::uint8_t> fixed_;
};

/// The planner the scenario asks for (planner.algorithm); null for an unknown name.
std::unique_ptr<Planner> make_scenario_planner(const Model& model);

}  // namespace dmiasim
